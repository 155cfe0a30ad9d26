// The robot's Arduino program: sensors in, motor PWM out, in integer arithmetic
// exactly as the board computes it.
#pragma once

#include <array>

#include "core/error.h"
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

// v clamped to [0, hi], as the board clamps readings and commands.
template <typename T>
T ClampMeanPwm(const T& v, double hi) {
  return v < 0.0 ? T(0.0) : (v > hi ? T(hi) : v);
}

// MeanPwm of the `custom` sketch with its gains and bias as T, for a fit that
// frees them: program = {g00, g01, g10, g11, b0, b1}.
template <typename T, typename P>
std::array<T, 2> MeanCustomPwm(const P* program, const T& sensor_left, const T& sensor_right) {
  const T sl = ClampMeanPwm(sensor_left, 1023.0), sr = ClampMeanPwm(sensor_right, 1023.0);
  const T l = program[0] * sl + program[1] * sr + program[4] - 0.5;
  const T r = program[2] * sl + program[3] * sr + program[5] - 0.5;
  return {ClampMeanPwm(l, 255.0), ClampMeanPwm(r, 255.0)};
}

// The same program on real-valued readings, as the mean of what the board
// computes: the ADC's rounding is unbiased, map()'s and the custom sketch's
// truncation of a positive value toward zero take 0.5 off on average (love and
// explorer: 255 - floor(255 s / 1023), so +0.5). Readings are clamped to
// 0..1023 and the result to 0..255 as on the board. A template so that the
// Braitenberg motion model (estimation/) can differentiate it; T = double or
// a ceres::Jet. Returns {left, right}.
template <typename T>
std::array<T, 2> MeanPwm(const core::ControllerSpec& spec, const T& sensor_left,
                         const T& sensor_right) {
  using core::ControllerKind;
  const T sl = ClampMeanPwm(sensor_left, 1023.0), sr = ClampMeanPwm(sensor_right, 1023.0);
  auto inhibit = [](const T& s) { return ClampMeanPwm(T(255.5 - s * (255.0 / 1023.0)), 255.0); };
  auto excite = [](const T& s) { return ClampMeanPwm(T(s * (255.0 / 1023.0) - 0.5), 255.0); };
  switch (spec.kind) {
    case ControllerKind::kLove:
      return {inhibit(sl), inhibit(sr)};
    case ControllerKind::kExplorer:
      return {inhibit(sr), inhibit(sl)};
    case ControllerKind::kFear:
      return {excite(sl), excite(sr)};
    case ControllerKind::kAggression:
      return {excite(sr), excite(sl)};
    case ControllerKind::kNone: {
      const double pwm = spec.pwm < 0 ? 0.0 : (spec.pwm > 255 ? 255.0 : spec.pwm);
      return {T(pwm), T(pwm)};
    }
    case ControllerKind::kCustom: {
      const auto& g = spec.gains;
      const double program[6] = {g[0][0], g[0][1], g[1][0], g[1][1], spec.bias[0], spec.bias[1]};
      return MeanCustomPwm(program, sensor_left, sensor_right);
    }
  }
  CRASHLAB_CHECK(false, "unknown controller kind");
  return {T(0.0), T(0.0)};
}

}  // namespace crashlab::sim
