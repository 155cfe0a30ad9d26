#include "sim/light_sensor.h"

#include <algorithm>
#include <cmath>

namespace crashlab::sim {

int Adc(double counts, double noise_counts) {
  const double v = std::round(counts + noise_counts);
  return static_cast<int>(std::clamp(v, 0.0, 1023.0));
}

std::vector<std::pair<int, double>> AdcDistribution(double counts, double noise_sigma_counts) {
  if (!(noise_sigma_counts > 0.0)) return {{Adc(counts, 0.0), 1.0}};
  // P(reading <= k) = P(counts + noise < k + 0.5), the ends clamped.
  auto below = [&](double edge) {
    return 0.5 * std::erfc(-(edge - counts) / (noise_sigma_counts * std::sqrt(2.0)));
  };
  const double reach = 8.0 * noise_sigma_counts;
  const int lo = static_cast<int>(std::clamp(std::floor(counts - reach), 0.0, 1023.0));
  const int hi = static_cast<int>(std::clamp(std::ceil(counts + reach), 0.0, 1023.0));
  std::vector<std::pair<int, double>> out;
  for (int k = lo; k <= hi; ++k) {
    const double p = (k == 1023 ? 1.0 : below(k + 0.5)) - (k == 0 ? 0.0 : below(k - 0.5));
    if (p > 1e-12) out.emplace_back(k, p);
  }
  return out;
}

}  // namespace crashlab::sim
