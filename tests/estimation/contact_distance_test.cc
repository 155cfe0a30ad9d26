// Where the kinematic windows' paths bend, and how far apart the centres
// were then (estimation/contact_distance.h): exact on straight lines that
// meet at a known contact, and on simulated pucks (discs on a frictionless
// floor, 1 mm of tracking noise) the sum of their radii within twice its
// sigma, whatever the stated sizes: the distance comes from the tracks alone.
#include "estimation/contact_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/random.h"
#include "core/trajectory.h"
#include "estimation/reconstruction.h"
#include "sim/simulation.h"

namespace crashlab::estimation {
namespace {

// The state at t_ref of a centre at `at` (x, y) at the contact t_c moving
// at (vx, vy), with sigmas.
MotionState StateOf(double t_ref, double t_c, double x, double y, double vx, double vy) {
  MotionState s;
  s.t_s = t_ref;
  s.x_m = core::MakeEstimate(x + vx * (t_ref - t_c), 0.0005, 1.96);
  s.y_m = core::MakeEstimate(y + vy * (t_ref - t_c), 0.0005, 1.96);
  s.vx_mps = core::MakeEstimate(vx, 0.01, 1.96);
  s.vy_mps = core::MakeEstimate(vy, 0.01, 1.96);
  return s;
}

TEST(ContactDistance, StraightLinesMeetingAtTheContact) {
  const double t_ref = 0.50, t_c = 0.49;
  const auto c = ContactDistanceOf(StateOf(t_ref, t_c, -0.03, 0.04, 1.0, 0.0),
                                   StateOf(t_ref, t_c, -0.03, 0.04, 0.2, 0.3),
                                   StateOf(t_ref, t_c, 0.03, -0.04, -1.0, 0.0),
                                   StateOf(t_ref, t_c, 0.03, -0.04, -0.2, -0.3), 1.96);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->t_s, t_c, 1e-12);
  EXPECT_NEAR(c->distance_m.value, 0.1, 1e-12);
  ASSERT_TRUE(c->distance_m.sigma);
  EXPECT_GT(*c->distance_m.sigma, 0.0);
  EXPECT_LT(*c->distance_m.sigma, 0.005);
  // No bend, no contact to find.
  EXPECT_FALSE(ContactDistanceOf(StateOf(t_ref, t_c, 0, 0, 1, 0), StateOf(t_ref, t_c, 0, 0, 1, 0),
                                 StateOf(t_ref, t_c, 1, 0, -1, 0), StateOf(t_ref, t_c, 1, 0, -1, 0),
                                 1.96));
}

core::Scenario Pucks(double offset_m) {
  core::Scenario sc;
  sc.name = "pucks";
  sc.duration_s = 1.2;
  sc.floor_friction = 0.0;
  sc.collision_restitution = 0.6;
  const double diameters[2] = {0.09, 0.11};
  for (int k = 0; k < 2; ++k) {
    core::VehicleSpec v;
    v.name = k == 0 ? "a" : "b";
    v.body = core::BodyKind::kPuck;
    v.length_m = v.width_m = diameters[k];
    v.height_m = 0.02;
    v.mass_kg = k == 0 ? 0.05 : 0.07;
    sc.vehicles.push_back(v);
  }
  sc.vehicles[0].start = {-0.4, offset_m, 0.0, 0.6, false};
  sc.vehicles[1].start = {0.3, 0.0, M_PI, 0.4, false};
  return sc;
}

TEST(ContactDistance, SimulatedPucksMeetAtTheSumOfTheirRadii) {
  for (double offset : {0.0, 0.03, 0.06}) {
    const core::Scenario sc = Pucks(offset);
    const sim::SimResult r = sim::Simulate(sc);
    ASSERT_GE(r.collisions.size(), 1u) << offset;
    core::Rng rng(11, core::RandomStream::kMonteCarlo, 5);
    std::vector<core::TrajectorySample> noisy;
    for (const core::TrajectorySample& s : r.trajectory) {
      // 50 frames a second.
      if (std::abs(std::remainder(s.t_s, 0.02)) > 1e-6) continue;
      core::TrajectorySample n = s;
      n.x_m += 0.001 * rng.Normal();
      n.y_m += 0.001 * rng.Normal();
      noisy.push_back(n);
    }
    const core::TracksFile tracks =
        core::ParseTracksCsv(core::TrajectoryCsv({"a", "b"}, noisy), "synthetic.csv");
    // The stated sizes 20 % too large: they take no part.
    std::vector<core::VehicleSpec> stated = sc.vehicles;
    for (core::VehicleSpec& v : stated) v.length_m = v.width_m = 1.2 * v.length_m;
    const Reconstruction rec = Reconstruct(tracks, stated, "scenario");
    ASSERT_TRUE(rec.impact && rec.impact->contact_distance) << offset;
    const ContactDistance& c = *rec.impact->contact_distance;
    const double truth = 0.5 * (0.09 + 0.11);
    std::printf(
        "[ contact distance ] offset %.2f m: %.4f +- %.4f m at t=%.4f s (radii's sum %.4f, "
        "the simulator's contact at t=%.4f s)\n",
        offset, c.distance_m.value, c.distance_m.sigma.value_or(NAN), c.t_s, truth,
        r.collisions.front().t_s);
    ASSERT_TRUE(c.distance_m.sigma);
    EXPECT_LT(std::abs(c.distance_m.value - truth), std::max(2.0 * *c.distance_m.sigma, 0.002))
        << offset;
    EXPECT_LT(*c.distance_m.sigma, 0.003) << offset;
  }
}

}  // namespace
}  // namespace crashlab::estimation
