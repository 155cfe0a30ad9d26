#include "sim/staging.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/drivetrain.h"

namespace crashlab::sim {

double SteadySpeedAtPwm(const core::VehicleSpec& vehicle, int pwm, double floor_friction) {
  if (pwm <= 0) return 0.0;
  const double volts = vehicle.motor.supply_v * std::min(pwm, 255) / 255.0;
  const double wheel = SteadyWheelSpeed(vehicle, volts, floor_friction);
  return CruisingGroundSpeed(vehicle, wheel, floor_friction);
}

int PwmForSpeed(const core::VehicleSpec& vehicle, double speed_mps, double floor_friction) {
  // Monotone in the PWM: the nearest of the 255 steps.
  int best = 255;
  double best_error = std::abs(SteadySpeedAtPwm(vehicle, 255, floor_friction) - speed_mps);
  for (int p = 1; p < 255; ++p) {
    const double error = std::abs(SteadySpeedAtPwm(vehicle, p, floor_friction) - speed_mps);
    if (error < best_error) {
      best = p;
      best_error = error;
    }
  }
  return best;
}

std::vector<StagingNote> ResolveStaging(core::Scenario* scenario) {
  std::vector<StagingNote> notes;
  char text[320];
  for (core::VehicleSpec& v : scenario->vehicles) {
    const double mu = scenario->floor_friction;
    const double top = SteadySpeedAtPwm(v, 255, mu);
    const double speed = v.start.speed_mps;
    core::ControllerSpec& c = v.controller;
    if (c.kind == core::ControllerKind::kNone && c.pwm_auto) {
      c.pwm = PwmForSpeed(v, speed, mu);
      c.pwm_auto = false;
      std::snprintf(text, sizeof text, "pwm: auto holds %.3f m/s at PWM %d (%.3f m/s asked)",
                    SteadySpeedAtPwm(v, c.pwm, mu), c.pwm, speed);
      notes.push_back({v.name, text, false});
    }
    if (v.start.cruising || speed <= 0.0) continue;
    if (speed > 1.02 * top) {
      std::snprintf(text, sizeof text,
                    "starts at %.3f m/s, faster than its motors hold (%.3f m/s at PWM 255): it "
                    "slows down from the start",
                    speed, top);
      notes.push_back({v.name, text, true});
    } else if (c.kind == core::ControllerKind::kNone && c.pwm > 0) {
      const double held = SteadySpeedAtPwm(v, c.pwm, mu);
      if (std::abs(speed - held) > std::max(0.01, 0.05 * held)) {
        std::snprintf(text, sizeof text,
                      "starts at %.3f m/s, but PWM %d holds %.3f m/s: it %s in its first tenths "
                      "of a second (pwm: auto solves the PWM for a speed)",
                      speed, c.pwm, held, speed > held ? "slows down" : "speeds up");
        notes.push_back({v.name, text, true});
      }
    }
  }
  return notes;
}

}  // namespace crashlab::sim
