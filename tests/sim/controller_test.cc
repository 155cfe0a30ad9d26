#include "sim/controller.h"

#include <gtest/gtest.h>

#include <cmath>

namespace crashlab::sim {
namespace {

// Arduino's map() computed independently: exact rational arithmetic, then the
// truncation toward zero that C integer division performs.
long ReferenceMap(long x, long in_min, long in_max, long out_min, long out_max) {
  const long num = (x - in_min) * (out_max - out_min);
  const long den = in_max - in_min;
  const long quotient = static_cast<long>(std::trunc(static_cast<double>(num) / den));
  return quotient + out_min;
}

TEST(ArduinoMap, MatchesArduinoOverTheWholeAdcRange) {
  for (long x = 0; x <= 1023; ++x) {
    ASSERT_EQ(ArduinoMap(x, 0, 1023, 255, 0), ReferenceMap(x, 0, 1023, 255, 0)) << x;
    ASSERT_EQ(ArduinoMap(x, 0, 1023, 0, 255), ReferenceMap(x, 0, 1023, 0, 255)) << x;
  }
}

TEST(ArduinoMap, KnownValues) {
  // Worked by hand: (512 * -255) / 1023 = -127.6 -> -127 (toward zero), + 255.
  EXPECT_EQ(ArduinoMap(512, 0, 1023, 255, 0), 128);
  EXPECT_EQ(ArduinoMap(0, 0, 1023, 255, 0), 255);
  EXPECT_EQ(ArduinoMap(1023, 0, 1023, 255, 0), 0);
  EXPECT_EQ(ArduinoMap(1, 0, 1023, 255, 0), 255);  // -0.249 -> 0
  EXPECT_EQ(ArduinoMap(5, 0, 1023, 255, 0), 254);  // -1.246 -> -1
  EXPECT_EQ(ArduinoMap(1022, 0, 1023, 0, 255), 254);
  // Outside the input range map() extrapolates; analogWrite clamps.
  EXPECT_EQ(ArduinoMap(2046, 0, 1023, 0, 255), 510);
  EXPECT_EQ(ClampPwm(510), 255);
  EXPECT_EQ(ClampPwm(-3), 0);
}

TEST(Controller, WiringOfEachVehicle) {
  core::ControllerSpec spec;
  // Light on the left: left sensor bright.
  const int bright = 800, dark = 100;
  spec.kind = core::ControllerKind::kLove;  // uncrossed inhibitory: left motor slows
  MotorCommand c = ControllerStep(spec, bright, dark);
  EXPECT_LT(c.left, c.right);
  spec.kind = core::ControllerKind::kExplorer;  // crossed inhibitory: right motor slows
  c = ControllerStep(spec, bright, dark);
  EXPECT_GT(c.left, c.right);
  spec.kind = core::ControllerKind::kFear;  // uncrossed excitatory: left motor speeds up
  c = ControllerStep(spec, bright, dark);
  EXPECT_GT(c.left, c.right);
  spec.kind = core::ControllerKind::kAggression;  // crossed excitatory: right speeds up
  c = ControllerStep(spec, bright, dark);
  EXPECT_LT(c.left, c.right);
}

TEST(Controller, LoveRunsFullSpeedInTheDark) {
  core::ControllerSpec spec;
  const MotorCommand c = ControllerStep(spec, 0, 0);
  EXPECT_EQ(c.left, 255);
  EXPECT_EQ(c.right, 255);
}

TEST(Controller, NoneAndCustom) {
  core::ControllerSpec spec;
  spec.kind = core::ControllerKind::kNone;
  spec.pwm = 0;
  EXPECT_EQ(ControllerStep(spec, 500, 500).left, 0);
  spec.kind = core::ControllerKind::kCustom;
  spec.gains = {{{0.5, 0.0}, {0.0, -0.25}}};
  spec.bias = {10.0, 300.0};
  const MotorCommand c = ControllerStep(spec, 101, 400);
  EXPECT_EQ(c.left, 60);    // 50.5 + 10 = 60.5 -> 60
  EXPECT_EQ(c.right, 200);  // -100 + 300
  const MotorCommand sat = ControllerStep(spec, 1023, 0);
  EXPECT_EQ(sat.left, 255);  // 521.5 clamped
}

}  // namespace
}  // namespace crashlab::sim
