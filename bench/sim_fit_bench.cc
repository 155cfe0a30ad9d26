// Simulation in the loop on the demo clip (the bundled T-bone, rendered and
// tracked as `crashlab demo` does; 4 s at 30 fps, the restitution fitted):
// wall time, simulations and simulations per second of three set-ups in one
// run, interleaved:
//   before  Ceres' projected line search after each rejected step, one thread
//           (the fit as it was);
//   serial  no line search, one thread;
//   after   no line search, every core (the default).
// Each fit's restitution and impulse are printed beside the simulator's, so
// a faster set-up that answers differently shows. Target: after <= 5 s.
//
// Usage: sim_fit_bench [--repeats N]  (default 3; run from the project root)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/flags.h"
#include "core/tracks.h"
#include "estimation/sim_fit.h"
#include "pipeline/demo.h"

namespace {

struct Setup {
  const char* name;
  bool line_search;
  int jobs;
  std::vector<double> wall_s;
  int simulations = 0;
  double restitution = 0.0, impulse = 0.0;
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3;
  crashlab::bench::ParseFlags(
      argc, argv,
      "Usage: sim_fit_bench [--repeats N]   (default 3; run from the project root)\n"
      "Simulation in the loop on the demo clip: wall time and simulations per second of\n"
      "three set-ups, interleaved (before: line search, one thread; serial: none, one\n"
      "thread; after: none, every core). Target: after <= 5 s.\n",
      [&](const std::string& flag, const std::string& value) {
        if (flag != "--repeats") return false;
        repeats = std::max(1, std::atoi(value.c_str()));
        return true;
      });
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("crashlab_sim_fit_bench_" + std::to_string(std::rand()));
  crashlab::pipeline::DemoOptions demo;
  demo.out = dir.string();
  demo.simulation_fit = false;
  std::printf("rendering and tracking the demo clip into %s ...\n", demo.out.c_str());
  const crashlab::pipeline::DemoOutput staged = crashlab::pipeline::Demo(demo, {});
  const crashlab::core::TracksFile tracks = staged.tracked.tracks;
  const auto& truth = staged.scene.result.collisions.front();

  std::vector<Setup> setups = {
      {"before", true, 1, {}}, {"serial", false, 1, {}}, {"after", false, 0, {}}};
  for (int r = 0; r < repeats; ++r) {
    for (std::size_t k = 0; k < setups.size(); ++k) {
      Setup& s = setups[(k + r) % setups.size()];  // rotated: load drift hits all alike
      crashlab::estimation::SimFitOptions options;
      options.start_speed = crashlab::estimation::StartSpeedModel::kCruising;
      options.fit_restitution = true;
      options.exposure_s = 1.0 / 120.0;  // the demo footage's motion blur
      options.line_search = s.line_search;
      options.jobs = s.jobs;
      const auto t0 = std::chrono::steady_clock::now();
      const crashlab::estimation::SimFitResult fit = crashlab::estimation::FitBySimulation(
          staged.scenario, tracks.vehicles, tracks.source, options);
      s.wall_s.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      s.simulations = fit.simulations;
      s.restitution = fit.impact_restitution ? fit.impact_restitution->value : -1.0;
      s.impulse = fit.impact ? fit.impact->impulse_ns.value : -1.0;
      std::printf("  %-6s run %d: %.2f s\n", s.name, r + 1, s.wall_s.back());
    }
  }
  fs::remove_all(dir);

  std::printf("\nsimulation in the loop, demo clip (%d observations per vehicle), median of %d\n",
              static_cast<int>(tracks.vehicles.front().points.size()), repeats);
  std::printf("%-8s %8s %12s %10s %12s %10s\n", "setup", "wall [s]", "simulations", "sims/s",
              "restitution", "impulse");
  for (const Setup& s : setups) {
    const double wall = Median(s.wall_s);
    std::printf("%-8s %8.2f %12d %10.0f %12.3f %10.4f\n", s.name, wall, s.simulations,
                s.simulations / wall, s.restitution, s.impulse);
  }
  std::printf("%-8s %8s %12s %10s %12.3f %10.4f\n", "truth", "", "", "", truth.restitution,
              truth.impulse_ns);
  const double before = Median(setups[0].wall_s), after = Median(setups[2].wall_s);
  std::printf("\nbefore / after: %.2fx faster (after %.2f s; target <= 5 s)\n", before / after,
              after);
  return 0;
}
