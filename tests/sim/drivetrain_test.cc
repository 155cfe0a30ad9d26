#include "sim/drivetrain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/random.h"
#include "sim/light_sensor.h"

namespace crashlab::sim {
namespace {

TEST(Motor, StallCurrentAndTorqueAreOhmsLaw) {
  core::MotorSpec m;
  MotorState s;
  double torque = 0.0;
  for (int i = 0; i < 1000; ++i) torque = StepMotor(m, 255, 0.0, 1e-3, &s);
  EXPECT_NEAR(s.current_a, m.supply_v / m.resistance_ohm, 1e-12);
  EXPECT_NEAR(torque, m.torque_nm_per_a * m.supply_v / m.resistance_ohm, 1e-12);
}

TEST(Motor, CurrentRisesWithTheElectricalTimeConstant) {
  core::MotorSpec m;
  MotorState s;
  const double tau = m.inductance_h / m.resistance_ohm;
  const double dt = tau / 50.0;
  for (int i = 0; i < 50; ++i) StepMotor(m, 255, 0.0, dt, &s);
  // One time constant: 1 - 1/e of the final current (exact integration).
  EXPECT_NEAR(s.current_a / (m.supply_v / m.resistance_ohm), 1.0 - std::exp(-1.0), 1e-12);
}

TEST(Motor, BackEmfCancelsTheSupplyAtNoLoadSpeed) {
  core::MotorSpec m;
  m.viscous_nm_s_per_rad = 0.0;
  MotorState s;
  const double w = NoLoadWheelSpeed(m, 128);
  EXPECT_NEAR(w, m.supply_v * 128 / 255 / m.back_emf_v_s_per_rad, 1e-12);
  for (int i = 0; i < 100; ++i) StepMotor(m, 128, w, 1e-3, &s);
  EXPECT_NEAR(s.current_a, 0.0, 1e-12);
}

TEST(Motor, PwmZeroCoasts) {
  core::MotorSpec m;
  m.viscous_nm_s_per_rad = 0.0;
  MotorState s;
  // Spinning wheel, bridge disabled: no current, no braking torque.
  double torque = 1.0;
  for (int i = 0; i < 100; ++i) torque = StepMotor(m, 0, 10.0, 1e-3, &s);
  EXPECT_NEAR(torque, 0.0, 1e-12);
}

TEST(Friction, SaturatesAtMuN) {
  EXPECT_DOUBLE_EQ(FrictionStiffness(2.0, 1.0) * 1.0, 2.0);
  EXPECT_DOUBLE_EQ(FrictionStiffness(2.0, 0.5) * 0.5, 2.0);
  // Below the regularisation speed the force is linear in slip.
  const double k = FrictionStiffness(2.0, 0.001);
  EXPECT_DOUBLE_EQ(k, 2.0 / kSlipRegularisationMps);
}

TEST(LightSensor, InverseSquareAndAngularResponse) {
  core::SensorSpec s;
  s.response_exponent = 2.0;
  const double p[3] = {0, 0, 0.05};
  const double axis[3] = {1, 0, 0};
  core::Light near{0.1, 0.0, 0.05, 1.0}, far{0.2, 0.0, 0.05, 1.0};
  const double a = LightContribution(s, p, axis, near), b = LightContribution(s, p, axis, far);
  EXPECT_NEAR(a, s.gain_counts_m2 / 0.01, 1e-9);
  EXPECT_NEAR(a / b, 4.0, 1e-12);
  // 60 degrees off axis: cos^2 = 1/4.
  core::Light off{0.1 * std::cos(M_PI / 3), 0.1 * std::sin(M_PI / 3), 0.05, 1.0};
  EXPECT_NEAR(LightContribution(s, p, axis, off) / a, 0.25, 1e-12);
  // Behind the sensor: nothing.
  core::Light behind{-0.1, 0.0, 0.05, 1.0};
  EXPECT_EQ(LightContribution(s, p, axis, behind), 0.0);
}

TEST(LightSensor, CalibrationTableIsInterpolated) {
  core::SensorSpec s;
  s.calibration = {{0.05, 1000}, {0.10, 250}, {0.20, 62.5}};  // ideal inverse square
  const double p[3] = {0, 0, 0.05};
  const double axis[3] = {1, 0, 0};
  core::Light l{0.0707, 0.0, 0.05, 1.0};
  const double expected = 1000.0 * (0.05 * 0.05) / (0.0707 * 0.0707);
  EXPECT_NEAR(LightContribution(s, p, axis, l), expected, 1e-6);
}

TEST(Adc, QuantisesAndClamps) {
  EXPECT_EQ(Adc(511.4, 0.0), 511);
  EXPECT_EQ(Adc(511.6, 0.0), 512);
  EXPECT_EQ(Adc(5000.0, 0.0), 1023);
  EXPECT_EQ(Adc(1.0, -3.0), 0);
}

// The distribution of the noisy ADC's readings against a million draws of
// Adc itself: mid-range (where the mean reading is the light's counts) and
// in the dark (where clamping at 0 lifts the mean above the light's 0).
TEST(Adc, DistributionMatchesTheNoisyAdc) {
  core::Rng rng(7, core::RandomStream::kMonteCarlo);
  for (const double counts : {500.3, 0.0, 1.4}) {
    const auto dist = AdcDistribution(counts, 2.0);
    double total = 0.0, mean = 0.0;
    for (const auto& [k, p] : dist) {
      total += p;
      mean += p * k;
    }
    const int draws = 1000000;
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < draws; ++i) {
      const double r = Adc(counts, 2.0 * rng.Normal());
      sum += r;
      sum2 += r * r;
    }
    const double mc = sum / draws, se = std::sqrt((sum2 / draws - mc * mc) / draws);
    std::printf("counts %.1f, noise 2: mean reading %.5f (1e6 draws: %.5f +- %.5f)\n", counts, mean,
                mc, se);
    EXPECT_NEAR(total, 1.0, 1e-11);
    EXPECT_NEAR(mean, mc, 4.0 * se);
  }
  const std::size_t support = AdcDistribution(500.3, 2.0).size();  // +-7 sigma or so
  EXPECT_GE(support, 25u);
  EXPECT_LE(support, 35u);
  const auto exact = AdcDistribution(511.6, 0.0);
  ASSERT_EQ(exact.size(), 1u);
  EXPECT_EQ(exact[0].first, 512);
  EXPECT_EQ(exact[0].second, 1.0);
}

}  // namespace
}  // namespace crashlab::sim
