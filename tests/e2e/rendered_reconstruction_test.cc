// Reconstruction from rendered footage, end to end: each bundled scenario is
// simulated, rendered (1280x720, 30 fps, blur, noise, H.264, straight down),
// tracked (ArUco tags 1 and 2), and reconstructed; compared with the
// simulator's truth:
//   - initial speed within 1 % and heading within 0.5 deg (the fit of the
//     tracks' opening window, robots cruising), and within 6 of their sigmas
//     (measured: speeds 0.003-0.20 %, 0.2-4.0 sigma; headings 0.000-0.029
//     deg, 0.0-4.5 sigma; rms over the 14 robots 1.7 and 1.5 sigma);
//   - impact time within one frame;
//   - restitution by simulation in the loop (restitution free, the footage's
//     exposure modelled, the 0.3 s after the impact fitted), as the fitted
//     simulation's impact shows it, against the simulator's. The 0.05 target
//     is met where the footage holds the answer: measured (value [95 %
//     interval], truth; Cramer-Rao bound on the sigma) head-on 0.312 [0.230,
//     0.394] (0.300; 0.042), T-bone 0.323 [0.003, 0.528] (0.303; 0.105),
//     glancing 0.339 [0.284, 0.378] (0.325; 0.020), dark crossing 0.322
//     [0.203, 0.416] (0.300; 0.048). It is not in the rear-end, 0.479 [0,
//     0.751] (0.300; 0.139) at 30 fps and 0.176 [0, 1] (0.300; 0.436) at 120
//     fps, where red's motor catches blue again within 20 ms, nor in
//     love-lamp, 0.614 [0, 0.876] (0.299; 0.133), where both robots steer
//     into each other: all three "weakly determined", their profiles flat.
//     Asserted: the 95 % interval covers the truth; a value the fit calls
//     determined lies within 0.05 of the truth (the accuracy it then claims:
//     the grade a teacher marks against) and within 3 of its own sigmas; a
//     value it calls weakly determined claims no such accuracy (its 95 %
//     interval is wider than +-0.05), and its value is not asserted, since
//     the footage does not hold it (the profile shows that; the printed
//     numbers say how close each came).
// Under AddressSanitizer (several times slower) only the T-bone at 30 fps runs, unless
// CRASHLAB_RENDERED_ALL=1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <string>

#include "core/scenario.h"
#include "estimation/reconstruction.h"
#include "estimation/sim_fit.h"
#include "sim/simulation.h"
#include "video/render.h"
#include "video/tracker.h"

namespace crashlab {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

bool RunAll() {
  const char* all = std::getenv("CRASHLAB_RENDERED_ALL");
  return !kSanitized || (all != nullptr && std::string(all) == "1");
}

struct Footage {
  const char* scenario;
  double fps;
};

// The footages instantiated: all, or under sanitizers the T-bone at 30 fps
// only (so nothing is registered only to be skipped).
std::vector<Footage> Footages() {
  if (!RunAll()) return {Footage{"t-bone", 30}};
  return {Footage{"head-on", 30},      Footage{"t-bone", 30},     Footage{"rear-end", 30},
          Footage{"glancing", 30},     Footage{"love-lamp", 30},  Footage{"dark-crossing", 30},
          Footage{"rear-end", 120},    Footage{"off-centre", 30}, Footage{"rear-end-at-speed", 30},
          Footage{"parked-target", 30}};
}

void PrintTo(const Footage& f, std::ostream* os) { *os << f.scenario << " at " << f.fps << " fps"; }

// The restitution by simulation in the loop against the simulator's, and
// its profile and bounds (the assertions are described in the header).
void CheckRestitution(const std::string& label, const std::string& name,
                      const estimation::SimFitResult& sf, const core::ContactEvent& impact,
                      const estimation::Reconstruction& rec, const core::Scenario& sc) {
  ASSERT_TRUE(sf.restitution.has_value());
  ASSERT_TRUE(sf.impact_restitution.has_value());
  const estimation::Estimate& e = *sf.impact_restitution;
  bool weak = false;
  for (const auto& w : sf.warnings) weak = weak || w.find("weakly determined") != std::string::npos;
  std::printf(
      "%s: restitution at the impact %.3f +- %.3f, 95 %% [%.3f, %.3f]%s by simulation in the "
      "loop (simulator's %.3f; parameter %.3f for the scenario's %.3f); rms residual %.3f mm "
      "(%d observations; whole tracks %.3f mm); kinematic fit %.3f\n",
      label.c_str(), e.value, e.sigma.value_or(-1), e.lower, e.upper,
      weak ? " (weakly determined)" : "", impact.restitution, sf.restitution->value,
      sc.collision_restitution, 1e3 * sf.rms_residual_m, sf.observations,
      1e3 * sf.rms_residual_whole_m, rec.impact->restitution.value);
  const double e_err = std::abs(e.value - impact.restitution);
  const bool covered = impact.restitution >= e.lower && impact.restitution <= e.upper;
  std::printf(
      "%s: restitution %s the 0.05 target (error %.3f); the 95 %% interval %s the truth; "
      "Cramer-Rao bound on its sigma %.3f\n",
      label.c_str(), e_err < 0.05 ? "meets" : "MISSES", e_err, covered ? "covers" : "MISSES",
      sf.restitution_sigma_bound.value_or(-1));
  // The profile behind the interval: where the tracks fit as well (a rise
  // under 1) the footage cannot tell the restitution.
  std::string profile;
  double below_one_lo = 1.0, below_one_hi = 0.0;
  for (const auto& [value, rise] : sf.restitution_profile) {
    char buf[32];
    std::snprintf(buf, sizeof buf, " %.2f:%.2f", value, rise);
    profile += buf;
    if (rise < 1.0) {
      below_one_lo = std::min(below_one_lo, value);
      below_one_hi = std::max(below_one_hi, value);
    }
  }
  std::printf("%s: restitution profile (parameter: chi-square rise)%s; under 1 from %.2f to %.2f\n",
              label.c_str(), profile.c_str(), below_one_lo, below_one_hi);
  ASSERT_GE(sf.restitution_profile.size(), 3u);
  EXPECT_TRUE(std::is_sorted(sf.restitution_profile.begin(), sf.restitution_profile.end()));
  // The best fit is on the profile (a weakly determined value is the middle
  // of the profile's flat range instead, and says so).
  EXPECT_TRUE(std::any_of(sf.restitution_profile.begin(), sf.restitution_profile.end(),
                          [&](const auto& p) { return p.second == 0.0; }));
  ASSERT_TRUE(sf.restitution_sigma_bound.has_value());
  EXPECT_GE(sf.restitution->value, 0.0);
  EXPECT_LE(sf.restitution->value, 1.0);
  EXPECT_LE(e.lower, e.value);
  EXPECT_GE(e.upper, e.value);
  // The error bar is honest: the truth lies within the 95 % interval,
  // whether the fit calls the value weakly determined or not.
  const double bound = *sf.restitution_sigma_bound;
  const double width_sigma = 0.5 * (e.upper - e.lower) / 1.959964;
  std::printf("%s: restitution interval's sigma %.3f = %.2f x the Cramer-Rao bound %.3f\n",
              label.c_str(), width_sigma, width_sigma / bound, bound);
  EXPECT_TRUE(covered) << name;
  // The flag is checked against what it promises, not against the bound it
  // is computed from. Not flagged: the fit claims the 0.05 a teacher grades
  // against, so it must meet it, and its error must be within 3 of its own
  // sigmas (a 3-sigma miss happens 0.3 % of the time). Flagged: the value
  // is not asserted (the footage does not hold it: the profile is flat
  // over more than the 0.05), but the interval must not claim the accuracy
  // the flag disowns: wider than +-0.05 at 95 %.
  if (!weak) {
    EXPECT_LT(e_err, 0.05) << name << ": determined, so within the 0.05 it claims";
    EXPECT_LT(e_err, 3.0 * width_sigma) << name << ": within 3 of its sigmas";
  } else {
    EXPECT_GT(0.5 * (e.upper - e.lower), 0.05)
        << name << ": flagged weakly determined, yet an interval as narrow as a determined one";
  }
  // A profile over a rough, non-quadratic cost is wider than the local
  // bound (measured 1.0-2.4 x), but not without limit.
  EXPECT_LE(width_sigma, 3.0 * bound) << name << ": an interval wider than the information allows";
}

// The impact as the fitted simulation has it against the simulator's pulse,
// a table row per quantity.
void CheckImpactTable(const std::string& label, const std::string& name,
                      const estimation::SimFitResult& sf, const core::ContactEvent& impact,
                      const core::Scenario& sc) {
  // The impact as the fitted simulation has it, against the simulator's
  // collision pulse: delta-v within max(3 %, 2 sigma), PDOF within max(3 deg,
  // 2 sigma), impulse within max(3 %, 2 sigma), energy lost within max(3 %,
  // 2 sigma) or 1 mJ.
  ASSERT_TRUE(sf.impact.has_value()) << name;
  const estimation::CollisionPulseEstimate& pulse = *sf.impact;
  int failures = 0;
  auto row = [&](const std::string& what, double truth_value, const estimation::Estimate& est,
                 double limit, double scale, const char* unit) {
    const double err = std::abs(est.value - truth_value);
    const bool ok = err <= limit;
    failures += ok ? 0 : 1;
    std::printf(
        "[ impact table ] %-14s %-22s true %9.4f  fit %9.4f +- %-8.4f  error %8.4f  limit %8.4f %s "
        " %s\n",
        label.c_str(), what.c_str(), truth_value * scale, est.value * scale,
        est.sigma.value_or(NAN) * scale, err * scale, limit * scale, unit, ok ? "ok" : "MISSES");
  };
  auto sigma = [](const estimation::Estimate& e) { return e.sigma.value_or(0.0); };
  for (int k = 0; k < 2; ++k) {
    const std::string& vehicle = sc.vehicles[impact.vehicles[k]].name;
    int j = pulse.vehicles[0] == vehicle ? 0 : 1;
    ASSERT_EQ(pulse.vehicles[j], vehicle);
    row(vehicle + " delta-v", impact.delta_v_mps[k], pulse.delta_v_mps[j],
        std::max(0.03 * impact.delta_v_mps[k], 2.0 * sigma(pulse.delta_v_mps[j])), 1.0, "m/s");
    estimation::Estimate pdof = pulse.pdof_rad[j];
    pdof.value = impact.pdof_rad[k] + std::remainder(pdof.value - impact.pdof_rad[k], 2 * M_PI);
    row(vehicle + " PDOF", impact.pdof_rad[k], pdof, std::max(3.0 * M_PI / 180, 2.0 * sigma(pdof)),
        180 / M_PI, "deg");
  }
  row("impulse", impact.impulse_ns, pulse.impulse_ns,
      std::max(0.03 * impact.impulse_ns, 2.0 * sigma(pulse.impulse_ns)), 1.0, "N s");
  row("energy lost", impact.energy_lost_j, pulse.energy_lost_j,
      std::max({0.03 * impact.energy_lost_j, 2.0 * sigma(pulse.energy_lost_j), 1e-3}), 1.0, "J");
  EXPECT_EQ(failures, 0) << name;
}

class RenderedReconstruction : public ::testing::TestWithParam<Footage> {};

TEST_P(RenderedReconstruction, RecoversStartsImpactAndRestitution) {
  const std::string name = GetParam().scenario;
  const std::string label =
      name + " at " + std::to_string(static_cast<int>(GetParam().fps)) + " fps";
  core::Scenario sc = core::LoadScenario("datasets/scenarios/" + name + ".yaml");
  for (std::size_t v = 0; v < sc.vehicles.size(); ++v) {
    sc.vehicles[v].marker = {static_cast<int>(v) + 1, ""};
  }
  // Simulate every step, render, track.
  core::Scenario fine = sc;
  fine.output_rate_hz = fine.physics_rate_hz;
  const sim::SimResult truth = sim::Simulate(fine);
  ASSERT_FALSE(truth.collisions.empty());
  const core::ContactEvent& impact = truth.collisions.front();
  const video::Camera camera =
      video::CameraForScene(core::CameraSpec{}, sc.vehicles, truth.trajectory);
  video::RenderOptions render;
  render.seed = sc.seed;
  render.fps = GetParam().fps;
  const auto dir = std::filesystem::path(::testing::TempDir()) /
                   ("rr_" + name + "_" + std::to_string(static_cast<int>(render.fps)));
  std::filesystem::create_directories(dir);
  video::RenderFootage(sc, truth.trajectory, camera, render, dir / "footage.mp4");
  std::vector<video::VehicleToTrack> vehicles;
  std::vector<double> heights;
  for (const auto& v : sc.vehicles) {
    video::VehicleToTrack t;
    t.name = v.name;
    t.aruco_id = v.marker.aruco_id;
    vehicles.push_back(t);
    heights.push_back(v.height_m);
  }
  video::TrackerOptions options;
  options.mode = video::TrackMode::kAruco;
  video::TrackResult tracked = video::TrackVideo((dir / "footage.mp4").string(), vehicles, options);
  video::MapTracksToFloor(camera, options.min_speed_for_heading_mps, tracked, heights);
  std::vector<std::string> names;
  for (const auto& v : sc.vehicles) names.push_back(v.name);
  const core::TracksFile tracks =
      core::ParseTracksCsv(video::TracksCsv(names, tracked), name + "/tracks.csv");

  // Kinematic reconstruction.
  const estimation::Reconstruction rec =
      estimation::Reconstruct(tracks, sc.vehicles, name, {}, &sc);
  const double frame_s = 1.0 / render.fps;
  std::printf("%s: impact at %.4f s (true %.4f s, %.2f frames off)\n", label.c_str(),
              rec.impact->t_s, impact.t_s, std::abs(rec.impact->t_s - impact.t_s) / frame_s);
  EXPECT_LT(std::abs(rec.impact->t_s - impact.t_s), frame_s) << name;
  for (const auto& rv : rec.vehicles) {
    std::size_t v = 0;
    while (sc.vehicles[v].name != rv.name) ++v;
    // Truth at the first tracked frame (t = 0): the simulator's first sample.
    const auto& s0 = truth.trajectory[v];
    const double speed = std::hypot(s0.vx_mps, s0.vy_mps);
    const double heading = std::atan2(s0.vy_mps, s0.vx_mps);
    if (speed < 1e-3) {
      // Parked: at rest to within a millimetre per second, the heading
      // undefined or uncertain, not invented.
      std::printf("%s %s: parked, fitted speed %.5f +- %.5f m/s\n", label.c_str(), rv.name.c_str(),
                  rv.initial.speed_mps.value, rv.initial.speed_mps.sigma.value_or(-1));
      EXPECT_LT(rv.initial.speed_mps.value, 1e-3) << name << " " << rv.name;
      continue;
    }
    const double speed_err = std::abs(rv.initial.speed_mps.value - speed) / speed;
    const double heading_err =
        std::abs(std::remainder(rv.initial.heading_rad.value - heading, 2 * M_PI)) * 180 / M_PI;
    std::printf(
        "%s %s: initial speed (%s) %.5f +- %.5f m/s (true %.5f, %.3f %%, %.1f sigma), heading "
        "%.3f +- %.3f deg (true %.3f, %.3f deg off, %.1f sigma)\n",
        label.c_str(), rv.name.c_str(), estimation::MotionModelName(rv.initial_fit.selected),
        rv.initial.speed_mps.value, rv.initial.speed_mps.sigma.value_or(-1), speed, 100 * speed_err,
        speed_err * speed / rv.initial.speed_mps.sigma.value_or(NAN),
        rv.initial.heading_rad.value * 180 / M_PI,
        rv.initial.heading_rad.sigma.value_or(NAN) * 180 / M_PI, heading * 180 / M_PI, heading_err,
        heading_err * M_PI / 180 / rv.initial.heading_rad.sigma.value_or(NAN));
    EXPECT_LT(speed_err, 0.01) << name << " " << rv.name;
    EXPECT_LT(heading_err, 0.5) << name << " " << rv.name;
    ASSERT_TRUE(rv.initial.speed_mps.sigma && rv.initial.heading_rad.sigma);
    EXPECT_LT(speed_err * speed, 6.0 * *rv.initial.speed_mps.sigma) << name << " " << rv.name;
    EXPECT_LT(heading_err * M_PI / 180, 6.0 * *rv.initial.heading_rad.sigma)
        << name << " " << rv.name;
  }

  // Simulation in the loop for the restitution.
  estimation::SimFitOptions fit;
  fit.start_speed = estimation::StartSpeedModel::kCruising;
  fit.fit_restitution = true;
  fit.exposure_s = render.exposure_s;
  core::Scenario blind = sc;
  blind.collision_restitution = 0.5;  // a guess, not the truth (0.3)
  const estimation::SimFitResult sf =
      estimation::FitBySimulation(blind, tracks.vehicles, name + "/tracks.csv", fit);
  CheckRestitution(label, name, sf, impact, rec, sc);
  CheckImpactTable(label, name, sf, impact, sc);
}

INSTANTIATE_TEST_SUITE_P(Bundled, RenderedReconstruction, ::testing::ValuesIn(Footages()),
                         [](const auto& param_info) {
                           std::string n = param_info.param.scenario;
                           for (char& c : n) c = c == '-' ? '_' : c;
                           return n + "_" + std::to_string(static_cast<int>(param_info.param.fps)) +
                                  "fps";
                         });

}  // namespace
}  // namespace crashlab
