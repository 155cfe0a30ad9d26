// The vehicle on its own: straight driving, and the Braitenberg behaviours.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/simulation.h"
#include "sim_fixtures.h"

namespace crashlab::sim {
namespace {

using core::ControllerKind;
using testing::Bearing;
using testing::Scene;
using testing::Vehicle;

const core::TrajectorySample& At(const SimResult& r, double t) {
  for (const auto& s : r.trajectory) {
    if (s.t_s >= t - 1e-9) return s;
  }
  return r.trajectory.back();
}

double Speed(const core::TrajectorySample& s) { return std::hypot(s.vx_mps, s.vy_mps); }

TEST(Vehicle, NoneDrivesAStraightLineAtTheClosedFormSpeed) {
  core::Scenario sc = Scene(4.0);
  sc.vehicles.push_back(Vehicle("v", 0, 0, 30, 0.1, ControllerKind::kNone, 200));
  const SimResult r = Simulate(sc);
  // Steady state per wheel: k_t (V - k_e w)/R - b w = r (c_rr N_w + c_caster N_c / 2).
  const core::VehicleSpec& v = sc.vehicles[0];
  const double weight = v.mass_kg * 9.81;
  const double axle_load = weight * v.caster.x_m / (v.caster.x_m - v.wheels.axle_x_m);
  const double resist = v.wheels.rolling_resistance * axle_load / 2 +
                        v.caster.rolling_resistance * (weight - axle_load) / 2;
  const auto& m = v.motor;
  const double voltage = m.supply_v * 200 / 255.0;
  const double w =
      (m.torque_nm_per_a * voltage / m.resistance_ohm - v.wheels.radius_m * resist) /
      (m.torque_nm_per_a * m.back_emf_v_s_per_rad / m.resistance_ohm + m.viscous_nm_s_per_rad);
  // Each tyre pulls `resist` at small slip, where its force is mu N_w slip / 0.01 m/s.
  const double slip = resist * 0.01 / (sc.floor_friction * axle_load / 2);
  const double expected = w * v.wheels.radius_m - slip;
  std::printf("steady speed %.6f m/s, closed form %.6f m/s (tyre slip %.3f mm/s)\n",
              Speed(At(r, 4.0)), expected, 1e3 * slip);
  // 1e-5: the implicit wheel update's first-order lag at 1 kHz.
  EXPECT_NEAR(Speed(At(r, 2.0)), expected, 1e-5 * expected);
  EXPECT_NEAR(Speed(At(r, 4.0)), expected, 1e-5 * expected);
  // Straight: heading unchanged, the path stays on its line.
  for (const auto& s : r.trajectory) {
    ASSERT_NEAR(s.heading_rad, M_PI / 6, 1e-9) << s.t_s;
    const double off_line = -std::sin(M_PI / 6) * s.x_m + std::cos(M_PI / 6) * s.y_m;
    ASSERT_NEAR(off_line, 0.0, 1e-9) << s.t_s;
  }
}

TEST(Vehicle, ACruisingStartHasNoTransient) {
  core::Scenario sc = Scene(1.0);
  sc.vehicles.push_back(Vehicle("v", 0, 0, 0, 0.0, ControllerKind::kNone, 150));
  sc.vehicles[0].start.cruising = true;
  const SimResult r = Simulate(sc);
  const double v0 = Speed(r.trajectory.front());
  EXPECT_GT(v0, 0.2);
  // The tyres start slipping as much as the cruise needs (sim::CruisingSlip):
  // without that the speed would settle ~0.35 mm/s lower in the first 50 ms.
  double worst = 0.0;
  for (const auto& s : r.trajectory) worst = std::max(worst, std::abs(Speed(s) - v0));
  std::printf("cruising start at %.6f m/s: largest deviation %.2e m/s\n", v0, worst);
  EXPECT_LT(worst, 2e-6 * v0);
}

// A light lover in the dark reads 0-5 counts of ADC noise, which its map()
// turns into PWM 255 or 254. Cruising, it starts at the mean of that (not at
// its first draw's command, which could be a count low) and so holds its
// speed: on average to 2e-5, and within 3e-4 of the dither of a count now and
// then, where starting at PWM 254 would put it 4e-3 off.
TEST(Vehicle, ACruisingStartInTheDarkIsTheMeanOfTheNoisyProgram) {
  core::Scenario sc = Scene(1.0);
  sc.vehicles.push_back(Vehicle("v", 0, 0, 0, 0.0, ControllerKind::kLove));
  sc.vehicles[0].start.cruising = true;
  ASSERT_GT(sc.vehicles[0].sensors.noise_counts, 0.0);
  const SimResult r = Simulate(sc);
  const double v0 = Speed(r.trajectory.front());
  double mean = 0.0, worst = 0.0;
  for (const auto& s : r.trajectory) {
    mean += Speed(s) / r.trajectory.size();
    worst = std::max(worst, std::abs(Speed(s) - v0));
  }
  std::printf("love in the dark: start %.6f m/s, mean over 1 s %.6f, largest deviation %.2e\n", v0,
              mean, worst);
  EXPECT_NEAR(mean, v0, 2e-5 * v0);
  EXPECT_LT(worst, 3e-4 * v0);
}

TEST(Vehicle, LoveTurnsTowardALampAndSlowsNearIt) {
  core::Scenario sc = Scene(8.0);
  sc.lights.push_back({0.6, 0.35, 0.05, 1.0});
  sc.vehicles.push_back(Vehicle("v", 0, 0, 0, 0.3, ControllerKind::kLove));
  const SimResult r = Simulate(sc);
  const auto& s0 = r.trajectory.front();
  const auto& s1 = At(r, 0.5);
  const double b0 = Bearing(s0.x_m, s0.y_m, s0.heading_rad, 0.6, 0.35);
  const double b1 = Bearing(s1.x_m, s1.y_m, s1.heading_rad, 0.6, 0.35);
  EXPECT_GT(s1.heading_rad, s0.heading_rad + 0.05);  // turned left, toward the lamp
  EXPECT_LT(std::abs(b1), std::abs(b0));
  const auto& end = r.trajectory.back();
  const double d0 = std::hypot(0.6, 0.35), d1 = std::hypot(end.x_m - 0.6, end.y_m - 0.35);
  EXPECT_LT(d1, 0.5 * d0);  // it came close (it stops where both sensors saturate, ~0.3 m)
  EXPECT_LT(std::abs(Bearing(end.x_m, end.y_m, end.heading_rad, 0.6, 0.35)), 5 * M_PI / 180);
  EXPECT_LT(Speed(end), 0.05 * Speed(At(r, 0.2)));  // and it has all but stopped, facing it
}

TEST(Vehicle, FearTurnsAwayFromALamp) {
  core::Scenario sc = Scene(1.5);
  sc.lights.push_back({0.4, 0.15, 0.05, 2.0});
  sc.vehicles.push_back(Vehicle("v", 0, 0, 0, 0.2, ControllerKind::kFear));
  const SimResult r = Simulate(sc);
  const auto& s0 = r.trajectory.front();
  const auto& s1 = At(r, 0.6);
  EXPECT_LT(s1.heading_rad, s0.heading_rad - 0.05);  // turned right, away
  EXPECT_GT(std::abs(Bearing(s1.x_m, s1.y_m, s1.heading_rad, 0.4, 0.15)),
            std::abs(Bearing(s0.x_m, s0.y_m, s0.heading_rad, 0.4, 0.15)));
}

TEST(Vehicle, AggressionTurnsTowardALamp) {
  core::Scenario sc = Scene(1.5);
  sc.lights.push_back({0.4, 0.15, 0.05, 2.0});
  sc.vehicles.push_back(Vehicle("v", 0, 0, 0, 0.2, ControllerKind::kAggression));
  const SimResult r = Simulate(sc);
  const auto& s0 = r.trajectory.front();
  const auto& s1 = At(r, 0.6);
  EXPECT_GT(s1.heading_rad, s0.heading_rad + 0.05);  // turned left, toward
  EXPECT_LT(std::abs(Bearing(s1.x_m, s1.y_m, s1.heading_rad, 0.4, 0.15)),
            std::abs(Bearing(s0.x_m, s0.y_m, s0.heading_rad, 0.4, 0.15)));
}

TEST(Vehicle, TheOtherVehicleShadowsTheLamp) {
  // A parked vehicle between the sensor and the lamp: the reading drops to the noise floor.
  core::Scenario lit = Scene(0.05);
  lit.lights.push_back({0.6, 0.0, 0.05, 1.0});
  lit.vehicles.push_back(Vehicle("v", 0, 0, 0, 0.0, ControllerKind::kLove));
  core::Scenario shadowed = lit;
  shadowed.vehicles.push_back(Vehicle("blocker", 0.35, 0.0, 90, 0.0));
  const auto bright = Simulate(lit).trajectory.front();
  const auto dark = Simulate(shadowed).trajectory.front();
  EXPECT_GT(bright.sensor_left, 100);
  EXPECT_LT(dark.sensor_left, 10);
}

TEST(Vehicle, RerunIsBitIdentical) {
  core::Scenario sc = Scene(2.0);
  sc.lights.push_back({0.5, 0.3, 0.05, 1.0});
  sc.vehicles.push_back(Vehicle("a", 0, 0, 0, 0.3, ControllerKind::kLove));
  sc.vehicles.push_back(Vehicle("b", 0.6, -0.3, 120, 0.2, ControllerKind::kLove));
  const SimResult r1 = Simulate(sc), r2 = Simulate(sc);
  ASSERT_EQ(r1.trajectory.size(), r2.trajectory.size());
  for (std::size_t i = 0; i < r1.trajectory.size(); ++i) {
    ASSERT_EQ(r1.trajectory[i].x_m, r2.trajectory[i].x_m);
    ASSERT_EQ(r1.trajectory[i].sensor_left, r2.trajectory[i].sensor_left);
  }
  // A different seed changes the sensor noise.
  sc.seed = 2;
  const SimResult r3 = Simulate(sc);
  int differ = 0;
  for (std::size_t i = 0; i < r1.trajectory.size(); ++i) {
    differ += r1.trajectory[i].sensor_left != r3.trajectory[i].sensor_left;
  }
  EXPECT_GT(differ, 0);
}

}  // namespace
}  // namespace crashlab::sim
