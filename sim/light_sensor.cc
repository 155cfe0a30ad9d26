#include "sim/light_sensor.h"

#include <algorithm>
#include <cmath>

namespace crashlab::sim {

int Adc(double counts, double noise_counts) {
  const double v = std::round(counts + noise_counts);
  return static_cast<int>(std::clamp(v, 0.0, 1023.0));
}

}  // namespace crashlab::sim
