// The contact-point impact model on a frictionless off-centre T-bone: free
// bodies (motors off, frictionless floor and contact), the striker hitting
// 5 cm behind the struck body's centre, so both spin. The tracks are the
// simulator's (100 Hz, with 1 mm and 0.1 degree of noise, headings
// included). Newton's restitution at the contact point, rotation included,
// comes back within 0.02 of the simulator's and the normal within 2 degrees,
// where the line of centres (no rotation) is far off.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/random.h"
#include "core/trajectory.h"
#include "estimation/reconstruction.h"
#include "sim/simulation.h"

namespace crashlab::estimation {
namespace {

core::Scenario OffCentreTBone(double restitution) {
  core::Scenario sc;
  sc.name = "off-centre-frictionless";
  sc.duration_s = 2.0;
  sc.floor_friction = 0.0;
  sc.collision_restitution = restitution;
  sc.collision_friction = 0.0;
  for (int k = 0; k < 2; ++k) {
    core::VehicleSpec v;
    v.name = k == 0 ? "struck" : "striker";
    v.controller.kind = core::ControllerKind::kNone;
    v.controller.pwm = 0;
    sc.vehicles.push_back(v);
  }
  sc.vehicles[0].mass_kg = 0.6;
  sc.vehicles[0].start = {0.0, 0.0, 0.0, 0.05, false};  // drifting east
  sc.vehicles[1].mass_kg = 0.8;
  sc.vehicles[1].start = {-0.05, -0.4, M_PI / 2, 0.4, false};  // north, 5 cm behind
  return sc;
}

TEST(ContactPoint, FrictionlessOffCentreImpactRecoversRestitutionAndNormal) {
  for (double e : {0.2, 0.5, 0.8}) {
    const core::Scenario sc = OffCentreTBone(e);
    const sim::SimResult r = sim::Simulate(sc);
    ASSERT_GE(r.collisions.size(), 1u);
    const core::ContactEvent& truth = r.collisions.front();
    core::Rng rng(7, core::RandomStream::kMonteCarlo, 3);
    std::vector<core::TrajectorySample> noisy = r.trajectory;
    for (auto& s : noisy) {
      s.x_m += 0.001 * rng.Normal();
      s.y_m += 0.001 * rng.Normal();
      s.heading_rad += 0.1 * M_PI / 180 * rng.Normal();
    }
    const core::TracksFile tracks =
        core::ParseTracksCsv(core::TrajectoryCsv({"struck", "striker"}, noisy), "synthetic.csv");
    const Reconstruction rec = Reconstruct(tracks, sc.vehicles, "scenario");
    ASSERT_TRUE(rec.impact && rec.impact->contact_point);
    const ContactPointImpact& cp = *rec.impact->contact_point;
    const double normal_err =
        std::acos(std::clamp(cp.normal[0] * truth.normal[0] + cp.normal[1] * truth.normal[1], -1.0,
                             1.0)) *
        180 / M_PI;
    const double centres_err = std::acos(std::clamp(rec.impact->normal[0] * truth.normal[0] +
                                                        rec.impact->normal[1] * truth.normal[1],
                                                    -1.0, 1.0)) *
                               180 / M_PI;
    std::printf(
        "[ contact point ] e %.1f: restitution at the contact point %.4f +- %.4f (simulator's "
        "%.4f), along the line of centres %.4f; normal %.2f deg off (line of centres %.1f deg); "
        "energy lost %.5f +- %.5f J (simulator's %.5f)\n",
        e, cp.restitution.value, cp.restitution.sigma.value_or(NAN), truth.restitution,
        rec.impact->restitution.value, normal_err, centres_err, cp.energy_lost_j.value,
        cp.energy_lost_j.sigma.value_or(NAN), truth.energy_lost_j);
    EXPECT_NEAR(cp.restitution.value, truth.restitution, 0.02) << "e " << e;
    EXPECT_LT(normal_err, 2.0) << "e " << e;
    ASSERT_TRUE(cp.restitution.sigma);
    EXPECT_LT(std::abs(cp.restitution.value - truth.restitution),
              3 * *cp.restitution.sigma + 0.005);
    EXPECT_NEAR(cp.energy_lost_j.value, truth.energy_lost_j,
                std::max(0.05 * truth.energy_lost_j, 3 * cp.energy_lost_j.sigma.value_or(0)));
  }
}

}  // namespace
}  // namespace crashlab::estimation
