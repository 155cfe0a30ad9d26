#include "sim/light_sensor.h"

#include <algorithm>
#include <cmath>

namespace crashlab::sim {
namespace {

// On-axis reading at distance d from a calibration table: linear interpolation
// in (1/d^2, reading), which is exact for an ideal inverse-square sensor;
// beyond the table's ends the nearest segment is extended, clamped at 0.
double CalibratedOnAxis(const std::vector<core::CalibrationPoint>& table, double d) {
  const double u = 1.0 / (d * d);
  std::size_t hi = 1;
  while (hi + 1 < table.size() && table[hi].distance_m < d) ++hi;
  const auto& a = table[hi - 1];
  const auto& b = table[hi];
  const double ua = 1.0 / (a.distance_m * a.distance_m);
  const double ub = 1.0 / (b.distance_m * b.distance_m);
  const double t = (u - ua) / (ub - ua);
  return std::max(0.0, a.reading + t * (b.reading - a.reading));
}

}  // namespace

double LightContribution(const core::SensorSpec& spec, const double p[3], const double axis[3],
                         const core::Light& light) {
  const double dx = light.x_m - p[0], dy = light.y_m - p[1], dz = light.z_m - p[2];
  const double d2 = std::max(dx * dx + dy * dy + dz * dz, 1e-6);
  const double d = std::sqrt(d2);
  const double cos_theta = (dx * axis[0] + dy * axis[1] + dz * axis[2]) / d;
  if (cos_theta <= 0.0) return 0.0;
  const double response = spec.response_exponent == 2.0
                              ? cos_theta * cos_theta
                              : std::pow(cos_theta, spec.response_exponent);
  const double on_axis = spec.calibration.empty()
                             ? spec.gain_counts_m2 * light.intensity / d2
                             : light.intensity * CalibratedOnAxis(spec.calibration, d);
  return on_axis * response;
}

int Adc(double counts, double noise_counts) {
  const double v = std::round(counts + noise_counts);
  return static_cast<int>(std::clamp(v, 0.0, 1023.0));
}

}  // namespace crashlab::sim
