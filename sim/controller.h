// The robot's Arduino program: sensors in, motor PWM out, in integer arithmetic
// exactly as the board computes it.
#pragma once

#include "core/scenario.h"

namespace crashlab::sim {

// Arduino's map(): (x - in_min) * (out_max - out_min) / (in_max - in_min) + out_min
// in `long` arithmetic, the division truncating toward zero as C++ does.
// Precondition: in_max != in_min.
long ArduinoMap(long x, long in_min, long in_max, long out_min, long out_max);

// analogWrite() takes 0..255; larger or negative commands are clamped.
int ClampPwm(long pwm);

struct MotorCommand {
  int left = 0;  // PWM 0-255
  int right = 0;
};

// One pass of loop(): readings (0-1023) from the left and right sensors to PWM.
//   love       (3a): uncrossed, inhibitory  left = map(sL, 0, 1023, 255, 0)
//   explorer   (3b): crossed,   inhibitory  left = map(sR, 0, 1023, 255, 0)
//   fear       (2a): uncrossed, excitatory  left = map(sL, 0, 1023, 0, 255)
//   aggression (2b): crossed,   excitatory  left = map(sR, 0, 1023, 0, 255)
//   none:      both = pwm
//   custom:    left = int(g00*sL + g01*sR + b0), right = int(g10*sL + g11*sR + b1)
// Every result is clamped to 0..255.
MotorCommand ControllerStep(const core::ControllerSpec& spec, int sensor_left, int sensor_right);

}  // namespace crashlab::sim
