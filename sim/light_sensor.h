// The light sensors: point lights, inverse-square fall-off, angular response,
// the Arduino's 10-bit ADC. See core::SensorSpec for the model's parameters.
#pragma once

#include "core/scenario.h"

namespace crashlab::sim {

// Noise-free reading (in ADC counts, not yet quantised or clamped) that one
// light contributes to a sensor at `sensor_xyz` whose axis points along the
// unit vector `axis_xyz` (world frame). Zero if the light is behind the sensor.
double LightContribution(const core::SensorSpec& spec, const double sensor_xyz[3],
                         const double axis_xyz[3], const core::Light& light);

// The ADC: adds noise (in counts), rounds to the nearest count, clamps to 0..1023.
int Adc(double counts, double noise_counts);

}  // namespace crashlab::sim
