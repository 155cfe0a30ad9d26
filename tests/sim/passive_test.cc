// Passive bodies (a vehicles-only file's pucks and carts) against closed
// forms: a puck sliding to rest under Coulomb friction, and two discs that
// part along their line of centres, as billiard balls do (a box would push
// its target along its face's normal instead).
#include <gtest/gtest.h>

#include <cmath>

#include "core/scenario.h"
#include "sim/drivetrain.h"
#include "sim/simulation.h"
#include "sim_fixtures.h"

namespace crashlab::sim {
namespace {

core::VehicleSpec Puck(const char* name, double x, double y, double speed) {
  core::VehicleSpec v = testing::Vehicle(name, x, y, 0.0, speed);
  v.body = core::BodyKind::kPuck;
  v.mass_kg = 0.05;
  v.length_m = v.width_m = 0.1;
  v.height_m = 0.02;
  return v;
}

TEST(PassiveBody, APuckSlidesToRestAtTheClosedFormDistance) {
  // v^2 / (2 mu g): 1 m/s at mu = 0.1 stops in 0.5097 m after 1.019 s. The
  // friction is regularised below 0.01 m/s (as the tyres'): the last
  // millimetres creep, well within 0.5 %.
  core::Scenario sc = testing::Scene(2.0);
  sc.floor_friction = 0.1;
  sc.vehicles = {Puck("p", 0.0, 0.0, 1.0)};
  const SimResult r = Simulate(sc);
  const double expected = 1.0 / (2.0 * 0.1 * kGravityMps2);
  EXPECT_NEAR(r.trajectory.back().x_m, expected, 0.005 * expected);
  EXPECT_NEAR(r.trajectory.back().y_m, 0.0, 1e-9);
  // Halfway in time it has covered three quarters of the distance.
  const double t_stop = 1.0 / (0.1 * kGravityMps2);
  for (const core::TrajectorySample& s : r.trajectory) {
    if (std::abs(s.t_s - 0.5 * t_stop) < 0.005) EXPECT_NEAR(s.x_m, 0.75 * expected, 0.01);
  }
}

TEST(PassiveBody, OffCentreDiscsPartAlongTheLineOfCentres) {
  // Equal discs of radius R, the target at rest and offset b = R from the
  // striker's line, frictionless rims, e = 1: the line of centres at contact
  // is 30 deg off the striker's path (sin = b / 2R); the target leaves along
  // it at v cos 30, the striker at right angles to it at v sin 30.
  core::Scenario sc = testing::Scene(0.6);
  sc.floor_friction = 0.0;
  sc.collision_restitution = 1.0;
  sc.collision_friction = 0.0;
  sc.vehicles = {Puck("striker", 0.0, 0.0, 1.0), Puck("target", 0.2, 0.05, 0.0)};
  const SimResult r = Simulate(sc);
  ASSERT_EQ(r.collisions.size(), 1u);
  const core::TrajectorySample& striker = r.trajectory[r.trajectory.size() - 2];
  const core::TrajectorySample& target = r.trajectory.back();
  EXPECT_NEAR(std::atan2(target.vy_mps, target.vx_mps) * 180 / M_PI, 30.0, 0.5);
  EXPECT_NEAR(std::hypot(target.vx_mps, target.vy_mps), std::cos(M_PI / 6), 0.01);
  EXPECT_NEAR(std::atan2(striker.vy_mps, striker.vx_mps) * 180 / M_PI, -60.0, 0.5);
  EXPECT_NEAR(std::hypot(striker.vx_mps, striker.vy_mps), 0.5, 0.01);
  // The same target as a square box of the disc's size goes straight on
  // along the face's normal.
  sc.vehicles[1].body = core::BodyKind::kCart;
  const SimResult box = Simulate(sc);
  ASSERT_EQ(box.collisions.size(), 1u);
  EXPECT_NEAR(box.trajectory.back().vy_mps, 0.0, 0.02);
}

}  // namespace
}  // namespace crashlab::sim
