// Speed just before the impact, two ways, against the simulator's truth:
// crashlab's fit of the pre-impact window, and the two-step central
// difference that Tracker reports, (x[i+1] - x[i-1]) / (t[i+1] - t[i-1]), at
// the last frame whose neighbours are both before the impact.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/random.h"
#include "estimation/reconstruction.h"
#include "sim/simulation.h"

namespace crashlab::estimation {
namespace {

struct Errors {
  double fit2 = 0, central2 = 0;
  int n = 0;
};

TEST(ImpactSpeed, FitBeatsTrackersCentralDifference) {
  const core::Scenario sc = core::LoadScenario("datasets/scenarios/head-on.yaml");
  core::Scenario fine = sc;
  fine.output_rate_hz = fine.physics_rate_hz;
  const sim::SimResult truth = sim::Simulate(fine);
  ASSERT_FALSE(truth.collisions.empty());
  const core::ContactEvent& impact = truth.collisions.front();
  const std::size_t n = sc.vehicles.size();
  const double fps = 30.0, noise = 0.002;
  const long every = std::lround(fine.physics_rate_hz / fps);

  std::vector<Errors> err(n);
  for (int trial = 0; trial < 40; ++trial) {
    core::Rng rng(1000 + trial, core::RandomStream::kMonteCarlo);
    TracksFile tracks;
    tracks.source = "synthetic";
    tracks.vehicles.resize(n);
    for (std::size_t v = 0; v < n; ++v) tracks.vehicles[v].name = sc.vehicles[v].name;
    for (std::size_t row = 0; row < truth.trajectory.size(); row += n * every) {
      for (std::size_t v = 0; v < n; ++v) {
        const auto& s = truth.trajectory[row + v];
        TrackPoint p;
        p.t_s = s.t_s;
        p.x_m = s.x_m + noise * rng.Normal();
        p.y_m = s.y_m + noise * rng.Normal();
        tracks.vehicles[v].points.push_back(p);
        tracks.vehicles[v].heading_rad.push_back(NAN);
      }
    }
    ReconstructionOptions options;
    options.fit.noise_sigma_m = noise;
    const Reconstruction rec = Reconstruct(tracks, sc.vehicles, "head-on.yaml", options);
    for (std::size_t v = 0; v < n; ++v) {
      const double true_speed = std::hypot(impact.before[v].vx_mps, impact.before[v].vy_mps);
      const VehicleReconstruction* r = nullptr;
      for (const auto& rv : rec.vehicles) {
        if (rv.name == sc.vehicles[v].name) r = &rv;
      }
      ASSERT_NE(r, nullptr);
      // Tracker: the last central difference that uses only pre-impact frames.
      const auto& pts = tracks.vehicles[v].points;
      std::size_t i = 1;
      while (i + 2 < pts.size() && pts[i + 2].t_s < impact.t_s) ++i;
      const double central =
          std::hypot(pts[i + 1].x_m - pts[i - 1].x_m, pts[i + 1].y_m - pts[i - 1].y_m) /
          (pts[i + 1].t_s - pts[i - 1].t_s);
      err[v].fit2 += std::pow(r->pre_impact.speed_mps.value - true_speed, 2);
      err[v].central2 += std::pow(central - true_speed, 2);
      ++err[v].n;
    }
  }
  for (std::size_t v = 0; v < n; ++v) {
    const double fit_rmse = std::sqrt(err[v].fit2 / err[v].n);
    const double central_rmse = std::sqrt(err[v].central2 / err[v].n);
    std::printf(
        "%s, speed just before the impact, RMSE over %d noisy tracks (30 fps, 2 mm): "
        "crashlab fit %.4f m/s, Tracker central difference %.4f m/s (ratio %.1f)\n",
        sc.vehicles[v].name.c_str(), err[v].n, fit_rmse, central_rmse, central_rmse / fit_rmse);
    // The central difference uses two points 1/15 s apart: its noise alone is
    // sqrt(2) * 2 mm / (1/15 s) = 0.042 m/s. A fit over 0.5 s does far better.
    EXPECT_LT(fit_rmse, 0.5 * central_rmse);
    // Measured 0.009-0.010 m/s; the constant-velocity bound over the 15-frame
    // window is 0.0036 m/s: the model choice (BIC picks constant acceleration on
    // some windows) and the one-frame uncertainty of the impact time cost the rest.
    EXPECT_LT(fit_rmse, 0.012);
  }
}

}  // namespace
}  // namespace crashlab::estimation
