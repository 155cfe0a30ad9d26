// Scenarios built in code for the simulator tests.
#pragma once

#include <cmath>

#include "core/scenario.h"

namespace crashlab::sim::testing {

inline core::VehicleSpec Vehicle(const char* name, double x, double y, double heading_deg,
                                 double speed,
                                 core::ControllerKind kind = core::ControllerKind::kNone,
                                 int pwm = 0) {
  core::VehicleSpec v;
  v.name = name;
  v.controller.kind = kind;
  v.controller.pwm = pwm;
  v.start = {x, y, heading_deg * M_PI / 180.0, speed};
  return v;
}

inline core::Scenario Scene(double duration_s) {
  core::Scenario sc;
  sc.name = "test";
  sc.duration_s = duration_s;
  sc.seed = 1;
  return sc;
}

inline double Bearing(double from_x, double from_y, double heading, double to_x, double to_y) {
  return std::remainder(std::atan2(to_y - from_y, to_x - from_x) - heading, 2 * M_PI);
}

}  // namespace crashlab::sim::testing
