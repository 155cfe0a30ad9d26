// Unit conversions at the boundary: SI inside the code, human units (degrees)
// only in files and on the command line.
#pragma once

#include <cmath>

namespace crashlab::core {

inline constexpr double kRadPerDeg = M_PI / 180.0;
inline constexpr double kDegPerRad = 180.0 / M_PI;

constexpr double RadFromDeg(double deg) { return deg * kRadPerDeg; }
constexpr double DegFromRad(double rad) { return rad * kDegPerRad; }

}  // namespace crashlab::core
