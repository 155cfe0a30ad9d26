#include "sim/controller.h"

#include <algorithm>

#include "core/error.h"

namespace crashlab::sim {

long ArduinoMap(long x, long in_min, long in_max, long out_min, long out_max) {
  CRASHLAB_CHECK(in_max != in_min, "map() with an empty input range");
  return (x - in_min) * (out_max - out_min) / (in_max - in_min) + out_min;
}

int ClampPwm(long pwm) { return static_cast<int>(std::clamp(pwm, 0L, 255L)); }

MotorCommand ControllerStep(const core::ControllerSpec& spec, int sensor_left, int sensor_right) {
  using core::ControllerKind;
  auto inhibit = [](int s) { return ClampPwm(ArduinoMap(s, 0, 1023, 255, 0)); };
  auto excite = [](int s) { return ClampPwm(ArduinoMap(s, 0, 1023, 0, 255)); };
  switch (spec.kind) {
    case ControllerKind::kLove:
      return {inhibit(sensor_left), inhibit(sensor_right)};
    case ControllerKind::kExplorer:
      return {inhibit(sensor_right), inhibit(sensor_left)};
    case ControllerKind::kFear:
      return {excite(sensor_left), excite(sensor_right)};
    case ControllerKind::kAggression:
      return {excite(sensor_right), excite(sensor_left)};
    case ControllerKind::kNone:
      return {ClampPwm(spec.pwm), ClampPwm(spec.pwm)};
    case ControllerKind::kCustom: {
      // float arithmetic, then the implicit conversion to int that C performs
      // (truncation toward zero), as an Arduino sketch would write it.
      const auto& g = spec.gains;
      const double l = g[0][0] * sensor_left + g[0][1] * sensor_right + spec.bias[0];
      const double r = g[1][0] * sensor_left + g[1][1] * sensor_right + spec.bias[1];
      auto to_long = [](double v) { return static_cast<long>(std::clamp(v, -1e6, 1e6)); };
      return {ClampPwm(to_long(l)), ClampPwm(to_long(r))};
    }
  }
  CRASHLAB_CHECK(false, "unknown controller kind");
  return {};
}

}  // namespace crashlab::sim
