// Passive impacts on a frictionless floor with the motors off: momentum is
// conserved, the measured restitution is the scenario's, and kinetic energy
// never rises.
#include <gtest/gtest.h>

#include <cmath>

#include "core/scenario.h"
#include "sim/simulation.h"
#include "sim_fixtures.h"

namespace crashlab::sim {
namespace {

using testing::Scene;
using testing::Vehicle;

core::Scenario Passive(double restitution, double vehicle_friction) {
  core::Scenario sc = Scene(1.5);
  sc.floor_friction = 0.0;  // frictionless floor
  sc.collision_restitution = restitution;
  sc.collision_friction = vehicle_friction;
  return sc;
}

struct Totals {
  double px = 0, py = 0, ke_translation = 0;
};

Totals TotalsAt(const core::Scenario& sc, const SimResult& r, std::size_t row) {
  Totals t;
  for (std::size_t v = 0; v < sc.vehicles.size(); ++v) {
    const auto& s = r.trajectory[row + v];
    const double m = sc.vehicles[v].mass_kg;
    t.px += m * s.vx_mps;
    t.py += m * s.vy_mps;
    t.ke_translation += 0.5 * m * (s.vx_mps * s.vx_mps + s.vy_mps * s.vy_mps);
  }
  return t;
}

void ExpectMomentumConservedAndEnergyNeverRises(const core::Scenario& sc, const SimResult& r) {
  ASSERT_FALSE(r.collisions.empty());
  const auto& e = r.collisions.front();
  const double p0 = std::hypot(e.momentum_before_ns[0], e.momentum_before_ns[1]);
  const double dp = std::hypot(e.momentum_after_ns[0] - e.momentum_before_ns[0],
                               e.momentum_after_ns[1] - e.momentum_before_ns[1]);
  EXPECT_LT(dp, 0.01 * p0) << "momentum through the impact";
  EXPECT_GE(e.energy_lost_j, -1e-9) << "kinetic energy rose in the impact";
  // Over the whole run (start to end, every output sample), from the trajectory.
  const std::size_t n = sc.vehicles.size();
  const Totals first = TotalsAt(sc, r, 0);
  const Totals last = TotalsAt(sc, r, r.trajectory.size() - n);
  EXPECT_LT(std::hypot(last.px - first.px, last.py - first.py),
            0.01 * std::hypot(first.px, first.py));
  // Translational + rotational energy: rotation from omega and each box's inertia.
  auto energy = [&](std::size_t row) {
    double ke = 0;
    for (std::size_t v = 0; v < n; ++v) {
      const auto& s = r.trajectory[row + v];
      const auto& spec = sc.vehicles[v];
      const double inertia =
          spec.mass_kg * (spec.length_m * spec.length_m + spec.width_m * spec.width_m) / 12.0;
      ke += 0.5 * spec.mass_kg * (s.vx_mps * s.vx_mps + s.vy_mps * s.vy_mps) +
            0.5 * inertia * s.omega_radps * s.omega_radps;
    }
    return ke;
  };
  for (std::size_t row = n; row < r.trajectory.size(); row += n) {
    ASSERT_LE(energy(row), energy(row - n) * (1 + 1e-9)) << "t = " << r.trajectory[row].t_s;
  }
}

class HeadOn : public ::testing::TestWithParam<double> {};

TEST_P(HeadOn, UnequalMassesMatchTheClosedForm) {
  const double e = GetParam();
  core::Scenario sc = Passive(e, 0.4);
  sc.vehicles.push_back(Vehicle("heavy", -0.3, 0, 0, 0.4));
  sc.vehicles.push_back(Vehicle("light", 0.3, 0, 180, 0.3));
  sc.vehicles[0].mass_kg = 0.8;
  sc.vehicles[1].mass_kg = 0.5;
  const SimResult r = Simulate(sc);
  ASSERT_EQ(r.collisions.size(), 1u);
  const auto& c = r.collisions[0];
  EXPECT_NEAR(c.restitution, e, 0.05);
  // Newton's law of restitution, 1D: v1' = ((m1 - e m2) v1 + (1 + e) m2 v2) / (m1 + m2).
  const double m1 = 0.8, m2 = 0.5, v1 = 0.4, v2 = -0.3;
  const double v1_after = ((m1 - e * m2) * v1 + (1 + e) * m2 * v2) / (m1 + m2);
  const double v2_after = ((m2 - e * m1) * v2 + (1 + e) * m1 * v1) / (m1 + m2);
  EXPECT_NEAR(c.after[0].vx_mps, v1_after, 0.01 * std::abs(v1 - v2));
  EXPECT_NEAR(c.after[1].vx_mps, v2_after, 0.01 * std::abs(v1 - v2));
  const double ke_lost = 0.5 * m1 * m2 / (m1 + m2) * (1 - e * e) * (v1 - v2) * (v1 - v2);
  EXPECT_NEAR(c.energy_lost_j, ke_lost, 0.02 * 0.5 * m1 * m2 / (m1 + m2) * (v1 - v2) * (v1 - v2));
  EXPECT_NEAR(c.pdof_rad[0], 0.0, 1e-3);  // frontal for both
  EXPECT_NEAR(c.pdof_rad[1], 0.0, 1e-3);
  ExpectMomentumConservedAndEnergyNeverRises(sc, r);
}

INSTANTIATE_TEST_SUITE_P(Restitution, HeadOn, ::testing::Values(0.0, 0.3, 0.6, 1.0));

class Oblique : public ::testing::TestWithParam<double> {};

TEST_P(Oblique, UnequalMassesConserveMomentumAndKeepRestitution) {
  const double e = GetParam();
  core::Scenario sc = Passive(e, 0.4);
  sc.vehicles.push_back(Vehicle("heavy", -0.3, -0.02, 10, 0.4));
  sc.vehicles.push_back(Vehicle("light", 0.25, 0.15, 215, 0.3));
  sc.vehicles[0].mass_kg = 0.75;
  sc.vehicles[1].mass_kg = 0.45;
  const SimResult r = Simulate(sc);
  ASSERT_GE(r.collisions.size(), 1u);
  EXPECT_NEAR(r.collisions[0].restitution, e, 0.05);
  ExpectMomentumConservedAndEnergyNeverRises(sc, r);
}

INSTANTIATE_TEST_SUITE_P(Restitution, Oblique, ::testing::Values(0.0, 0.3, 0.6, 0.9));

TEST(Impact, ElasticObliqueImpactConservesEnergy) {
  // e = 1: frictionless contact conserves kinetic energy to rounding. With
  // friction between the vehicles, Newton's restitution (what Bullet applies at
  // each contact point) combined with Coulomb friction can return slightly more
  // energy than went in (Kane and Levinson's paradox): measured 0.2 % here.
  // Bound it so a regression shows.
  for (double friction : {0.0, 0.4}) {
    core::Scenario sc = Passive(1.0, friction);
    sc.vehicles.push_back(Vehicle("heavy", -0.3, -0.02, 10, 0.4));
    sc.vehicles.push_back(Vehicle("light", 0.25, 0.15, 215, 0.3));
    sc.vehicles[0].mass_kg = 0.75;
    sc.vehicles[1].mass_kg = 0.45;
    const SimResult r = Simulate(sc);
    ASSERT_GE(r.collisions.size(), 1u);
    const auto& c = r.collisions[0];
    const double ke = 0.5 * 0.75 * 0.16 + 0.5 * 0.45 * 0.09;
    EXPECT_NEAR(c.energy_lost_j, 0.0, (friction == 0.0 ? 1e-6 : 0.005) * ke)
        << "friction " << friction;
    EXPECT_NEAR(c.restitution, 1.0, 0.05);
  }
}

TEST(Impact, TBoneForceComesFromTheSide) {
  core::Scenario sc = Passive(0.3, 0.4);
  sc.vehicles.push_back(Vehicle("struck", 0, 0, 0, 0.0));
  sc.vehicles.push_back(Vehicle("striking", 0, -0.3, 90, 0.4));
  const SimResult r = Simulate(sc);
  ASSERT_EQ(r.collisions.size(), 1u);
  const auto& c = r.collisions[0];
  EXPECT_NEAR(c.pdof_rad[0], -M_PI / 2, 0.01);  // from the right side (south)
  EXPECT_NEAR(c.pdof_rad[1], 0.0, 0.01);        // frontal
  EXPECT_NEAR(c.normal[1], -1.0, 1e-6);         // from struck (north) toward striking
}

// The trajectory's velocity of `vehicle` at the first output sample at or
// after t.
core::PlanarVelocity TrajectoryVelocityAt(const core::Scenario& sc, const SimResult& r, int vehicle,
                                          double t) {
  for (const auto& s : r.trajectory) {
    if (s.vehicle == vehicle && s.t_s >= t - 1e-12) return {s.vx_mps, s.vy_mps, s.omega_radps};
  }
  ADD_FAILURE() << "no sample after t = " << t << " in " << sc.name;
  return {};
}

// On a frictionless floor nothing but the contact acts: the pulse's Δv (its
// impulse over the mass) is the velocity change the trajectory shows across
// the whole contact, within 1 %, strikes of a rotating body included. An
// off-centre T-bone spins the struck body into a second strike.
TEST(CollisionPulse, DeltaVIsTheTrajectoryVelocityChangeOnAFrictionlessFloor) {
  for (double offset : {0.0, 0.03, 0.06}) {
    for (double friction : {0.0, 0.4}) {
      core::Scenario sc = Passive(0.5, friction);
      sc.vehicles.push_back(Vehicle("struck", offset, 0, 0, 0.0));
      sc.vehicles.push_back(Vehicle("striking", 0, -0.3, 90, 0.4));
      const SimResult r = Simulate(sc);
      ASSERT_GE(r.collisions.size(), 1u);
      const auto& c = r.collisions[0];
      // The spinning struck body may come round for a second collision
      // (offset 6 cm: 0.3 s later); the first one's "after" comes before it.
      if (r.collisions.size() > 1) ASSERT_GT(r.collisions[1].t_s, c.contact_end_s + 0.02);
      EXPECT_NEAR(c.episode_impulse_ns, c.impulse_ns, 0.01 * c.impulse_ns)
          << "the pulse is the whole contact here";
      for (int k = 0; k < 2; ++k) {
        const core::PlanarVelocity after = TrajectoryVelocityAt(sc, r, k, c.contact_end_s);
        const double dvx = after.vx_mps - c.before[k].vx_mps;
        const double dvy = after.vy_mps - c.before[k].vy_mps;
        const double dv = std::hypot(dvx, dvy);
        EXPECT_NEAR(c.delta_v_mps[k], dv, 0.01 * dv)
            << "offset " << offset << " friction " << friction << " vehicle " << k;
        EXPECT_NEAR(c.after[k].vx_mps, after.vx_mps, 0.01 * dv);
        EXPECT_NEAR(c.after[k].vy_mps, after.vy_mps, 0.01 * dv);
        EXPECT_NEAR(c.after[k].omega_radps, after.omega_radps,
                    0.01 * std::max(1.0, std::abs(after.omega_radps)));
        EXPECT_LT(c.other_impulse_ns[k], 1e-9) << "nothing else acts on a frictionless floor";
      }
    }
  }
}

// A driven T-bone on a gripping floor: the motors keep pushing after the
// collision, so the episode's impulse is larger than the pulse's, and the
// drive and floor forces during the 7 ms pulse are small beside it (the
// bundled one: 5 % for the striker, 12 % for the struck robot, whose tyres
// resist being pushed sideways).
TEST(CollisionPulse, DrivenCrashSeparatesThePulseFromThePushing) {
  const core::Scenario sc = core::LoadScenario("datasets/scenarios/t-bone.yaml");
  const SimResult r = Simulate(sc);
  ASSERT_GE(r.collisions.size(), 1u);
  const auto& c = r.collisions[0];
  EXPECT_GT(c.impact_end_s, c.t_s);
  EXPECT_LT(c.impact_end_s, c.t_s + 0.1) << "a pulse is milliseconds, not the push";
  EXPECT_GE(c.episode_impulse_ns, c.impulse_ns);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(c.other_impulse_ns[k], 0.15 * c.impulse_ns) << "vehicle " << k;
    EXPECT_NEAR(c.delta_v_mps[k], c.impulse_ns / sc.vehicles[c.vehicles[k]].mass_kg, 1e-9);
  }
}

TEST(Impact, WallContactIsReported) {
  core::Scenario sc = Passive(0.5, 0.4);
  sc.wall_restitution = 0.5;
  sc.walls.push_back({0.3, -1, 0.3, 1});
  sc.vehicles.push_back(Vehicle("v", 0, 0, 0, 0.3));
  const SimResult r = Simulate(sc);
  ASSERT_EQ(r.wall_contacts.size(), 1u);
  EXPECT_NEAR(r.wall_contacts[0].restitution, 0.5, 0.05);
  EXPECT_NEAR(r.wall_contacts[0].after[0].vx_mps, -0.15, 0.01);
}

}  // namespace
}  // namespace crashlab::sim
