// Simulation in the loop: recover the vehicles' initial poses, headings and
// speeds from their tracks alone (30 fps, 2 mm noise), through the impact.
#include "estimation/sim_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/random.h"
#include "sim/simulation.h"

namespace crashlab::estimation {
namespace {

// Tracks as a camera would give them: 30 fps, 2 mm Gaussian noise per axis.
std::vector<VehicleTrack> SyntheticTracks(const core::Scenario& sc, double fps, double noise_m) {
  core::Scenario fine = sc;
  fine.output_rate_hz = fine.physics_rate_hz;
  const sim::SimResult r = sim::Simulate(fine);
  const std::size_t n = sc.vehicles.size();
  const long every = std::lround(fine.physics_rate_hz / fps);
  core::Rng rng(99, core::RandomStream::kMonteCarlo);
  std::vector<VehicleTrack> tracks(n);
  for (std::size_t v = 0; v < n; ++v) tracks[v].name = sc.vehicles[v].name;
  for (std::size_t row = 0; row < r.trajectory.size(); row += n * every) {
    for (std::size_t v = 0; v < n; ++v) {
      const auto& s = r.trajectory[row + v];
      TrackPoint p;
      p.t_s = s.t_s;
      p.x_m = s.x_m + noise_m * rng.Normal();
      p.y_m = s.y_m + noise_m * rng.Normal();
      tracks[v].points.push_back(p);
    }
  }
  return tracks;
}

void ExpectRecovers(const char* path, StartSpeedModel model) {
  core::Scenario truth = core::LoadScenario(path);
  // The truth's start speeds, as the simulator ran them.
  if (model == StartSpeedModel::kCruising) {
    for (auto& v : truth.vehicles) v.start.cruising = true;
  }
  {
    core::Scenario probe = truth;
    probe.duration_s = 0.002;
    const auto r = sim::Simulate(probe);
    for (std::size_t v = 0; v < truth.vehicles.size(); ++v) {
      truth.vehicles[v].start.speed_mps =
          std::hypot(r.trajectory[v].vx_mps, r.trajectory[v].vy_mps);
    }
  }
  const auto tracks = SyntheticTracks(truth, 30.0, 0.002);
  // The fitter is handed the scenario with its starts scrambled: it must find
  // them from the tracks.
  core::Scenario blind = truth;
  for (auto& v : blind.vehicles) v.start = {0.0, 0.0, 0.0, 0.0};
  SimFitOptions options;
  options.start_speed = model;
  const SimFitResult fit = FitBySimulation(blind, tracks, path, options);
  ASSERT_EQ(fit.vehicles.size(), truth.vehicles.size());
  for (std::size_t v = 0; v < truth.vehicles.size(); ++v) {
    const auto& t = truth.vehicles[v].start;
    const auto& f = fit.vehicles[v];
    const double speed_err = std::abs(f.speed_mps.value - t.speed_mps) / t.speed_mps;
    const double heading_err_deg =
        std::abs(std::remainder(f.heading_rad.value - t.heading_rad, 2 * M_PI)) * 180 / M_PI;
    std::printf(
        "%s %s: speed %.4f (true %.4f, err %.3f %%, sigma %.4f), heading %.3f deg "
        "(true %.3f, err %.3f deg)\n",
        path, f.name.c_str(), f.speed_mps.value, t.speed_mps, 100 * speed_err,
        f.speed_mps.sigma.value_or(-1), f.heading_rad.value * 180 / M_PI,
        t.heading_rad * 180 / M_PI, heading_err_deg);
    EXPECT_LT(heading_err_deg, 0.5) << f.name;
    ASSERT_TRUE(f.speed_mps.sigma.has_value());
    if (model == StartSpeedModel::kCruising) {
      // Cruising robots: every frame before the impact informs the speed.
      EXPECT_LT(speed_err, 0.01) << f.name;
      EXPECT_LT(std::abs(f.speed_mps.value - t.speed_mps), 4.0 * *f.speed_mps.sigma) << f.name;
    } else {
      // A free start speed is weakly observable: the motors take a robot to
      // its cruising speed within about 0.1 s (three frames), and only that
      // transient tells the start speed apart from a shift of the start
      // position. Measured: errors of 9-18 % with sigmas of 5-10 %. This bound
      // only catches a fit that has gone wrong altogether.
      EXPECT_LT(speed_err, 0.3) << f.name;
    }
  }
  std::printf("%s: rms residual %.2f mm over %d observations, %d simulations, best start %d\n",
              path, 1e3 * fit.rms_residual_m, fit.observations, fit.simulations, fit.best_start);
  EXPECT_LT(fit.rms_residual_m, 0.0025);  // the noise is 2 mm: the fit reaches it
}

TEST(SimFit, RecoversCruisingTBoneFromTracks) {
  ExpectRecovers("datasets/scenarios/t-bone.yaml", StartSpeedModel::kCruising);
}

TEST(SimFit, RecoversCruisingGlancingFromTracks) {
  ExpectRecovers("datasets/scenarios/glancing.yaml", StartSpeedModel::kCruising);
}

TEST(SimFit, FreeStartSpeedIsWeaklyDetermined) {
  ExpectRecovers("datasets/scenarios/t-bone.yaml", StartSpeedModel::kFree);
}

// The simulations of a Jacobian and the profile's solves run side by side:
// the same answer, to the byte, on one thread or two.
TEST(SimFit, OneThreadOrTwoGiveTheSameBytes) {
  core::Scenario sc = core::LoadScenario("datasets/scenarios/t-bone.yaml");
  for (auto& v : sc.vehicles) v.start.cruising = true;
  const auto tracks = SyntheticTracks(sc, 30.0, 0.002);
  SimFitOptions options;
  options.start_speed = StartSpeedModel::kCruising;
  options.fit_restitution = true;
  options.starts = 1;
  options.max_iterations = 5;
  options.jobs = 1;
  const std::string one = SimFitJson(FitBySimulation(sc, tracks, "t-bone", options));
  options.jobs = 2;
  const std::string two = SimFitJson(FitBySimulation(sc, tracks, "t-bone", options));
  EXPECT_EQ(one, two);
}

TEST(SimFit, DefaultOptionsAreValid) { EXPECT_NO_THROW(SimFitOptions{}.Check()); }

// Non-finite options are an InputError naming the field, before any work
// (an exposure of NaN once passed the range check and aborted deep inside on
// an internal check).
TEST(SimFit, NonFiniteOptionsAreAnInputError) {
  const core::Scenario sc = core::LoadScenario("datasets/scenarios/t-bone.yaml");
  const auto tracks = SyntheticTracks(sc, 30.0, 0.002);
  auto expect_bad = [&](const SimFitOptions& o, const std::string& field) {
    try {
      FitBySimulation(sc, tracks, "tracks.csv", o);
      ADD_FAILURE() << "no InputError for " << field;
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  SimFitOptions o;
  o.exposure_s = NAN;
  expect_bad(o, "exposure_s");
  o = {};
  o.initial_window_s = INFINITY;
  expect_bad(o, "initial_window_s");
  o = {};
  o.position_sigma_m = 1e-200;
  expect_bad(o, "position_sigma_m");
  o = {};
  o.noise_floor_m = NAN;
  expect_bad(o, "noise_floor_m");
  o = {};
  o.post_contact_window_s = INFINITY;
  expect_bad(o, "post_contact_window_s");
  o = {};
  o.relative_step = NAN;
  expect_bad(o, "relative_step");
  o = {};
  o.jobs = -1;
  expect_bad(o, "jobs");
}

TEST(SimFit, UnknownVehicleIsAnInputError) {
  const core::Scenario sc = core::LoadScenario("datasets/scenarios/t-bone.yaml");
  auto tracks = SyntheticTracks(sc, 30.0, 0.002);
  tracks[0].name = "green";
  EXPECT_THROW(FitBySimulation(sc, tracks, "tracks.csv"), core::InputError);
}

}  // namespace
}  // namespace crashlab::estimation
