// Unit conversions at the boundary: SI inside the code, human units (degrees)
// only in files and on the command line.
#pragma once

#include <cmath>

namespace crashlab::core {

inline constexpr double kPi = M_PI;
inline constexpr double kRadPerDeg = M_PI / 180.0;
inline constexpr double kDegPerRad = 180.0 / M_PI;

constexpr double RadFromDeg(double deg) { return deg * kRadPerDeg; }
constexpr double DegFromRad(double rad) { return rad * kDegPerRad; }

// `rad` wrapped into (-pi, pi].
inline double WrapAngle(double rad) {
  rad = std::remainder(rad, 2.0 * kPi);  // [-pi, pi]
  return rad <= -kPi ? rad + 2.0 * kPi : rad;
}

}  // namespace crashlab::core
