// The fitted simulation as the reconstruction's one answer
// (AdoptSimulationAnswer), and the starts it cannot know or cannot have
// (SimulationFit::CheckStarts, through FitBySimulation).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/random.h"
#include "estimation/sim_fit.h"
#include "sim/drivetrain.h"
#include "sim/simulation.h"

namespace crashlab::estimation {
namespace {

Estimate E(double value, double sigma) { return core::MakeEstimate(value, sigma, 1.96); }

// A reconstruction of two vehicles with an impact, and a fit whose pulse
// differs from its windows' states.
struct Case {
  Reconstruction rec;
  SimFitResult fit;
};

Case MakeCase() {
  Case c;
  c.rec.impact.emplace();
  for (const char* name : {"a", "b"}) {
    VehicleReconstruction v;
    v.name = name;
    v.mass_kg = 0.05;
    v.pre_impact.speed_mps = E(0.50, 0.01);
    v.pre_impact.x_m = E(0.1, 0.001);
    v.post_impact.speed_mps = E(0.20, 0.01);
    c.rec.vehicles.push_back(v);
    SimFitVehicle f;
    f.name = name;
    f.speed_mps = E(0.6, 0.02);
    f.heading_rad = E(0.0, 0.01);
    c.fit.vehicles.push_back(f);
  }
  CollisionPulseEstimate p;
  p.t_s = 1.25;
  p.vehicles = {"b", "a"};  // its own order
  p.speed_before_mps = {E(0.40, 0.004), E(0.55, 0.005)};
  p.heading_before_rad = {E(M_PI / 2, 0.01), E(0.0, 0.02)};
  p.speed_after_mps = {E(0.30, 0.004), E(0.25, 0.005)};
  p.heading_after_rad = {E(1.0, 0.01), E(-0.5, 0.02)};
  c.fit.impact = p;
  return c;
}

TEST(SimFitAnswer, TheSimulationsStatesAreTheAnswerTheWindowsStayBeside) {
  Case c = MakeCase();
  AdoptSimulationAnswer(c.fit, &c.rec);
  ASSERT_TRUE(c.rec.impact->pulse.has_value());
  const VehicleReconstruction& a = c.rec.vehicles[0];
  ASSERT_TRUE(a.simulated.has_value());
  // Matched by name, not by order.
  EXPECT_DOUBLE_EQ(a.PreImpact().speed_mps.value, 0.55);
  EXPECT_DOUBLE_EQ(a.PostImpact().speed_mps.value, 0.25);
  EXPECT_DOUBLE_EQ(a.PreImpact().t_s, 1.25);
  EXPECT_DOUBLE_EQ(c.rec.vehicles[1].PreImpact().speed_mps.value, 0.40);
  // The windows' states are kept.
  EXPECT_DOUBLE_EQ(a.pre_impact.speed_mps.value, 0.50);
  // Components with their sigmas: b moves along +y at 0.40 +- 0.004 m/s,
  // its direction +- 0.01 rad, so vx = 0 +- 0.004 m/s and vy +- 0.004.
  const MotionState& b = c.rec.vehicles[1].PreImpact();
  EXPECT_NEAR(b.vx_mps.value, 0.0, 1e-12);
  EXPECT_NEAR(b.vy_mps.value, 0.40, 1e-12);
  EXPECT_NEAR(*b.vx_mps.sigma, 0.004, 1e-9);
  EXPECT_NEAR(*b.vy_mps.sigma, 0.004, 1e-9);
  // The start, at the fit's t0, from the fitted starts.
  EXPECT_DOUBLE_EQ(a.Initial().speed_mps.value, 0.6);
  // And in reconstruction.json: the answer's states, the windows' as window_fit.
  const std::string json = ReconstructionJson(c.rec);
  EXPECT_NE(json.find("\"window_fit\""), std::string::npos);
  EXPECT_NE(json.find("\"model\": \"simulation in the loop\""), std::string::npos);
}

TEST(SimFitAnswer, AFailedFitIsNotTheAnswer) {
  Case c = MakeCase();
  c.fit.failure = "'a' starts at -3.82 m/s";
  AdoptSimulationAnswer(c.fit, &c.rec);
  EXPECT_FALSE(c.rec.impact->pulse.has_value());
  EXPECT_FALSE(c.rec.vehicles[0].simulated.has_value());
  EXPECT_DOUBLE_EQ(c.rec.vehicles[0].PreImpact().speed_mps.value, 0.50);
  EXPECT_EQ(ReconstructionJson(c.rec).find("window_fit"), std::string::npos);
}

// A robot that enters the picture 0.6 s after the clip starts (its track
// begins there; the T-bone, cruising robots, 30 fps, 2 mm noise): its start
// is reported where it is first seen, as the fitted simulation has it there,
// and the warning says so; a start speed beyond three times its top speed
// makes the fit a failure.
TEST(SimFitAnswer, AVehicleFirstSeenLateStartsWhereItIsSeen) {
  core::Scenario truth = core::LoadScenario("datasets/scenarios/t-bone.yaml");
  for (auto& v : truth.vehicles) v.start.cruising = true;
  core::Scenario fine = truth;
  fine.output_rate_hz = fine.physics_rate_hz;
  const sim::SimResult r = sim::Simulate(fine);
  const std::size_t n = truth.vehicles.size();
  const long every = std::lround(fine.physics_rate_hz / 30.0);
  core::Rng rng(99, core::RandomStream::kMonteCarlo);
  std::vector<VehicleTrack> tracks(n);
  for (std::size_t v = 0; v < n; ++v) tracks[v].name = truth.vehicles[v].name;
  const double enters_s = 0.6;
  double speed_seen = 0.0;
  for (std::size_t row = 0; row < r.trajectory.size(); row += n * every) {
    for (std::size_t v = 0; v < n; ++v) {
      const auto& s = r.trajectory[row + v];
      if (v == 1 && s.t_s < enters_s - 1e-9) continue;
      if (v == 1 && tracks[v].points.empty()) speed_seen = std::hypot(s.vx_mps, s.vy_mps);
      TrackPoint p;
      p.t_s = s.t_s;
      p.x_m = s.x_m + 0.002 * rng.Normal();
      p.y_m = s.y_m + 0.002 * rng.Normal();
      tracks[v].points.push_back(p);
    }
  }
  core::Scenario blind = truth;
  for (auto& v : blind.vehicles) v.start = {0.0, 0.0, 0.0, 0.0};
  SimFitOptions options;
  options.start_speed = StartSpeedModel::kFree;
  const SimFitResult fit = FitBySimulation(blind, tracks, "t-bone", options);
  const SimFitVehicle& late = fit.vehicles[1];
  ASSERT_TRUE(late.at_first_seen.has_value());
  EXPECT_FALSE(fit.vehicles[0].at_first_seen.has_value());
  const double seen = std::hypot(late.at_first_seen->vx_mps, late.at_first_seen->vy_mps);
  std::printf(
      "%s first seen at t=%.3f s: %.4f m/s in the fitted simulation (true %.4f); "
      "at t0 %.4f m/s; failure: '%s'\n",
      late.name.c_str(), late.at_first_seen->t_s, seen, speed_seen, late.speed_mps.value,
      fit.failure.c_str());
  EXPECT_NEAR(late.at_first_seen->t_s, tracks[1].points.front().t_s, 0.002);
  EXPECT_NEAR(seen, speed_seen, 0.05 * speed_seen);
  bool said = false;
  for (const std::string& w : fit.warnings) {
    said = said || w.find("its start is reported where it is first seen") != std::string::npos;
  }
  EXPECT_TRUE(said);
  // The rule, whichever way this fit falls.
  const core::VehicleSpec& spec = blind.vehicles[1];
  const double top = sim::NoLoadWheelSpeed(spec.motor, 255) * spec.wheels.radius_m;
  EXPECT_EQ(!fit.failure.empty(), std::abs(late.speed_mps.value) > 3.0 * top ||
                                      std::abs(fit.vehicles[0].speed_mps.value) > 3.0 * top);
}

}  // namespace
}  // namespace crashlab::estimation
