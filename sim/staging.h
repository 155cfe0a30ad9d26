// Staging a crash by speed: the PWM that holds a speed, and the start speeds
// a robot's motors will not hold.
//
// A teacher asks for "a rear-end at about 0.4 m/s"; the robot's speed is set
// by its motors, not by its start speed. `pwm: auto` (controller none) with a
// start `speed_mps` asks for the PWM whose steady straight-line speed that
// is; ResolveStaging solves it and says what else will not hold.
#pragma once

#include <string>
#include <vector>

#include "core/scenario.h"

namespace crashlab::sim {

// The steady straight-line ground speed [m/s] of `vehicle` with both motors
// at `pwm` (0-255) on a floor of friction `floor_friction`: motor torque
// balances rolling resistance, the tyres slipping as cruising needs
// (drivetrain.h: SteadyWheelSpeed, CruisingGroundSpeed). 0 at PWM 0.
double SteadySpeedAtPwm(const core::VehicleSpec& vehicle, int pwm, double floor_friction);

// The PWM 1-255 whose steady speed is nearest `speed_mps` (> 0); 255 when
// even that is slower. The speeds of neighbouring PWMs differ by about
// 1/255 of the top speed (1.7 mm/s for the bundled robot).
int PwmForSpeed(const core::VehicleSpec& vehicle, double speed_mps, double floor_friction);

struct StagingNote {
  std::string vehicle;
  std::string text;      // one sentence, plain words
  bool warning = false;  // false: what `pwm: auto` chose
};

// Solves every `pwm: auto` of `scenario` (sets controller.pwm, clears
// controller.pwm_auto) and returns a note for each, and a warning for every
// start speed the motors will not hold: faster than the top speed at PWM
// 255 (any controller), or, for a constant PWM, more than 5 % (and 1 cm/s)
// from the speed that PWM holds. PWM 0 (coasting) is never warned about.
std::vector<StagingNote> ResolveStaging(core::Scenario* scenario);

}  // namespace crashlab::sim
