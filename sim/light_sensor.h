// The light sensors: point lights, inverse-square fall-off, angular response,
// the Arduino's 10-bit ADC. See core::SensorSpec for the model's parameters.
//
// LightContribution is a template so that estimation/ can differentiate the
// same model automatically (T = double in the simulator, a ceres::Jet in the
// Braitenberg motion model); comparisons and branches use T's value.
#pragma once

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "core/scenario.h"

namespace crashlab::sim {

namespace internal {

// On-axis reading at distance d from a calibration table: linear interpolation
// in (1/d^2, reading), which is exact for an ideal inverse-square sensor;
// beyond the table's ends the nearest segment is extended, clamped at 0.
template <typename T>
T CalibratedOnAxis(const std::vector<core::CalibrationPoint>& table, const T& d) {
  const T u = 1.0 / (d * d);
  std::size_t hi = 1;
  while (hi + 1 < table.size() && table[hi].distance_m < d) ++hi;
  const auto& a = table[hi - 1];
  const auto& b = table[hi];
  const double ua = 1.0 / (a.distance_m * a.distance_m);
  const double ub = 1.0 / (b.distance_m * b.distance_m);
  const T t = (u - ua) / (ub - ua);
  const T reading = a.reading + t * (b.reading - a.reading);
  return reading < 0.0 ? T(0.0) : reading;
}

}  // namespace internal

// Noise-free reading (in ADC counts, not yet quantised or clamped) that one
// light contributes to a sensor at `sensor_xyz` whose axis points along the
// unit vector `axis_xyz` (world frame). Zero if the light is behind the sensor.
template <typename T>
T LightContribution(const core::SensorSpec& spec, const T sensor_xyz[3], const T axis_xyz[3],
                    const core::Light& light) {
  using std::pow;
  using std::sqrt;
  const T dx = light.x_m - sensor_xyz[0], dy = light.y_m - sensor_xyz[1],
          dz = light.z_m - sensor_xyz[2];
  const T d2_raw = dx * dx + dy * dy + dz * dz;
  const T d2 = d2_raw < 1e-6 ? T(1e-6) : d2_raw;
  const T d = sqrt(d2);
  const T cos_theta = (dx * axis_xyz[0] + dy * axis_xyz[1] + dz * axis_xyz[2]) / d;
  if (cos_theta <= 0.0) return T(0.0);
  const T response = spec.response_exponent == 2.0 ? cos_theta * cos_theta
                                                   : pow(cos_theta, spec.response_exponent);
  const T on_axis = spec.calibration.empty()
                        ? T(spec.gain_counts_m2 * light.intensity) / d2
                        : light.intensity * internal::CalibratedOnAxis(spec.calibration, d);
  return on_axis * response;
}

// The ADC: adds noise (in counts), rounds to the nearest count, clamps to 0..1023.
int Adc(double counts, double noise_counts);

// What Adc(counts, noise) reads when the noise is Gaussian with sigma
// `noise_sigma_counts` (0: no noise): each possible reading with its
// probability (those above 1e-12; they sum to 1 within 1e-11).
std::vector<std::pair<int, double>> AdcDistribution(double counts, double noise_sigma_counts);

}  // namespace crashlab::sim
