// Identifying the robot's program on rendered footage, and designing the
// experiment that does it fastest. Run from the project root.
//
// confusion: each named controller x lamp placements x seeds, the robot of
//   datasets/scenarios/lamp-robot-teacher.yaml rendered (crashlab render's defaults:
//   720p, 30 fps, noise, blur), tracked (colour cap) and identified with
//   every standard hypothesis. Prints the confusion matrix, the share ranked
//   right, the largest weight a wrong first place got, and the time of
//   tracking + identification against the clip's length. Then three custom
//   controllers: their fitted gains and bias against the truth.
// design: trials of a random true controller; runs of 10 s (simulated,
//   tracked at 30 fps with 0.5 mm noise, identified) until the truth's
//   weight, the runs' evidence combined, reaches 0.99; the lamp placed at
//   random in the arena, or by crashlab experiment among the hypotheses
//   still standing. Prints the runs needed, median over the trials.
//
// Usage: identify_bench [--seeds N] [--lamps N] [--duration S] [--custom 0|1]
//                       [--trials N] [--min-correct F]
//   with F > 0, exit 1 when fewer than F of the confusion runs are ranked
//   right, a wrong first place has a weight above 0.9, or the designed
//   experiment needs more runs than the random lamp (the suite runs a small
//   one).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bench/flags.h"
#include "core/output_dir.h"
#include "core/random.h"
#include "estimation/experiment.h"
#include "estimation/identify.h"
#include "pipeline/render.h"
#include "pipeline/track.h"
#include "sim/simulation.h"

namespace {
namespace fs = std::filesystem;
using crashlab::core::ControllerKind;
using crashlab::core::Scenario;
using crashlab::estimation::Identification;

const ControllerKind kNamed[] = {ControllerKind::kLove, ControllerKind::kFear,
                                 ControllerKind::kAggression, ControllerKind::kExplorer};
const double kLamps[][2] = {{0.25, 0.35}, {0.3, -0.5}, {-0.2, 0.4}, {0.6, 0.1}};

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

struct RenderedRun {
  Identification id;
  double identify_s = 0.0;  // tracking and identification
};

// Renders `sc`, tracks it and identifies its robot.
RenderedRun RenderTrackIdentify(const Scenario& sc, const fs::path& dir) {
  crashlab::core::OutputDir out(dir);
  crashlab::video::RenderOptions render;
  render.seed = sc.seed;
  crashlab::pipeline::RenderScene(sc, render, "lamp-robot", out, "", {});
  const auto start = std::chrono::steady_clock::now();
  crashlab::core::VehiclesFile vehicles{"lamp-robot.yaml", sc, sc.vehicles, std::nullopt};
  crashlab::pipeline::TrackOptions track;
  track.video = out.Path("footage.mp4").string();
  track.camera = out.Path("camera.yaml").string();
  track.vehicles = "lamp-robot.yaml";
  track.out = dir.string();
  const crashlab::pipeline::TrackOutput tracked =
      crashlab::pipeline::TrackClip(track, vehicles, out, {});
  RenderedRun run;
  run.id =
      crashlab::estimation::IdentifyController(sc, tracked.tracks.vehicles.front(), "tracks.csv",
                                               crashlab::estimation::StandardHypotheses());
  run.identify_s = Seconds(start);
  return run;
}

Scenario LampRobot(double duration) {
  Scenario sc = crashlab::core::LoadScenario("datasets/scenarios/lamp-robot-teacher.yaml");
  sc.duration_s = duration;
  return sc;
}

struct Confusion {
  int runs = 0, right = 0;
  double worst_wrong_weight = 0.0;
  std::vector<double> time_ratio;
};

Confusion RunConfusion(int seeds, int lamps, double duration, const fs::path& tmp) {
  std::map<std::string, std::map<std::string, int>> matrix;
  Confusion c;
  for (ControllerKind kind : kNamed) {
    for (int l = 0; l < lamps; ++l) {
      for (int s = 0; s < seeds; ++s) {
        Scenario sc = LampRobot(duration);
        sc.vehicles.front().controller.kind = kind;
        sc.lights.front().x_m = kLamps[l % 4][0];
        sc.lights.front().y_m = kLamps[l % 4][1];
        sc.seed = 100 + static_cast<unsigned long long>(s);
        const RenderedRun run = RenderTrackIdentify(sc, tmp / "run");
        const std::string truth = crashlab::core::ControllerName(kind);
        const auto& best = run.id.best();
        ++matrix[truth][best.hypothesis.label];
        ++c.runs;
        if (best.hypothesis.label == truth) {
          ++c.right;
        } else {
          c.worst_wrong_weight = std::max(c.worst_wrong_weight, best.weight);
        }
        c.time_ratio.push_back(run.identify_s / duration);
        std::printf(
            "  %-10s lamp %d seed %d: %-10s weight %.3f (rms %.2f mm; %.1f s to track "
            "and identify)\n",
            truth.c_str(), l, s, best.hypothesis.label.c_str(), best.weight,
            1e3 * best.rms_residual_m, run.identify_s);
        std::fflush(stdout);
      }
    }
  }
  const char* labels[] = {"love", "fear", "aggression", "explorer", "none", "custom"};
  std::printf(
      "\nconfusion matrix (%d rendered runs, %.0f s at 30 fps): rows true, columns ranked "
      "first\n%-11s",
      c.runs, duration, "");
  for (const char* l : labels) std::printf("%11s", l);
  std::printf("\n");
  for (ControllerKind kind : kNamed) {
    const std::string truth = crashlab::core::ControllerName(kind);
    std::printf("%-11s", truth.c_str());
    for (const char* l : labels) std::printf("%11d", matrix[truth][l]);
    std::printf("\n");
  }
  std::sort(c.time_ratio.begin(), c.time_ratio.end());
  std::printf("ranked right: %d of %d (%.1f %%); largest weight of a wrong first place: %.3f\n",
              c.right, c.runs, 100.0 * c.right / c.runs, c.worst_wrong_weight);
  std::printf("tracking + identification: median %.2fx, worst %.2fx the clip's duration\n",
              c.time_ratio[c.time_ratio.size() / 2], c.time_ratio.back());
  return c;
}

// Three custom programs rendered: the fitted gains and bias against them.
void RunCustom(double duration, const fs::path& tmp) {
  const double programs[3][6] = {{-0.20, 0.05, 0.0, -0.28, 250, 240},
                                 {0.10, 0.22, 0.25, 0.05, 60, 60},
                                 {0.0, -0.15, -0.30, 0.0, 230, 255}};
  const char* names[] = {"g_left_from_left",   "g_left_from_right", "g_right_from_left",
                         "g_right_from_right", "bias_left",         "bias_right"};
  std::printf(
      "\ncustom programs, rendered and fitted (value +- sigma, truth, within 5 %% or "
      "its 95 %% interval)\n");
  for (int p = 0; p < 3; ++p) {
    Scenario sc = LampRobot(duration);
    auto& c = sc.vehicles.front().controller;
    c.kind = ControllerKind::kCustom;
    c.gains = {{{programs[p][0], programs[p][1]}, {programs[p][2], programs[p][3]}}};
    c.bias = {programs[p][4], programs[p][5]};
    sc.seed = 200 + static_cast<unsigned long long>(p);
    const RenderedRun run = RenderTrackIdentify(sc, tmp / "run");
    for (const auto& f : run.id.ranking) {
      if (f.hypothesis.label != "custom") continue;
      std::printf("  program %d (ranked %s first, custom weight %.3f):\n", p + 1,
                  run.id.best().hypothesis.label.c_str(), f.weight);
      for (int k = 0; k < 6; ++k) {
        const auto& e = f.values[3 + static_cast<std::size_t>(k)].second;
        const double truth = programs[p][k];
        const bool within = std::abs(e.value - truth) <= 0.05 * std::abs(truth) ||
                            (e.sigma && e.lower <= truth && truth <= e.upper);
        std::printf("    %-19s %9.4f +- %-8.4f true %9.4f  %s\n", names[k], e.value,
                    e.sigma.value_or(NAN), truth, within ? "ok" : "MISSED");
      }
    }
  }
}

// The evidence of several runs combined: the sum of each hypothesis' BIC.
double TruthWeight(const std::map<std::string, double>& bic, const std::string& truth) {
  double best = 1e300, total = 0.0;
  for (const auto& [label, b] : bic) best = std::min(best, b);
  for (const auto& [label, b] : bic) total += std::exp(-0.5 * (b - best));
  return std::exp(-0.5 * (bic.at(truth) - best)) / total;
}

// Returns {random, designed} medians.
std::array<int, 2> RunDesign(int trials) {
  const std::vector<crashlab::estimation::ControllerHypothesis> all = [] {
    std::vector<crashlab::estimation::ControllerHypothesis> h;
    for (ControllerKind k : kNamed) {
      crashlab::core::ControllerSpec c;
      c.kind = k;
      h.push_back({crashlab::core::ControllerName(k), c, false, false});
    }
    return h;
  }();
  std::vector<int> runs_needed[2];
  for (int trial = 0; trial < trials; ++trial) {
    crashlab::core::Rng rng(7, crashlab::core::RandomStream::kMonteCarlo,
                            static_cast<std::uint64_t>(trial));
    const ControllerKind truth_kind = kNamed[trial % 4];
    const std::string truth = crashlab::core::ControllerName(truth_kind);
    for (int designed = 0; designed < 2; ++designed) {
      std::map<std::string, double> bic;
      for (const auto& h : all) bic[h.label] = 0.0;
      int runs = 0;
      while (runs < 10 && (runs == 0 || TruthWeight(bic, truth) < 0.99)) {
        Scenario sc = LampRobot(10.0);
        sc.vehicles.front().controller.kind = truth_kind;
        sc.seed = 1000 + static_cast<unsigned long long>(trial * 20 + runs);
        // Random: anywhere within 2 m of the start.
        sc.lights.front().x_m = sc.vehicles.front().start.x_m + 4.0 * (rng.Uniform() - 0.5);
        sc.lights.front().y_m = sc.vehicles.front().start.y_m + 4.0 * (rng.Uniform() - 0.5);
        if (designed == 1) {
          std::vector<crashlab::estimation::ControllerHypothesis> standing;
          double best = 1e300;
          for (const auto& [label, b] : bic) best = std::min(best, b);
          for (const auto& h : all) {
            if (bic[h.label] - best < 2.0 * std::log(100.0)) standing.push_back(h);
          }
          if (standing.size() >= 2) {
            crashlab::estimation::ExperimentOptions eo;
            eo.grid_m = 0.3;
            sc = crashlab::estimation::DesignExperiment(sc, "robot", standing, eo).scenario;
          }
        }
        Scenario fine = sc;
        fine.output_rate_hz = fine.physics_rate_hz;
        const auto r = crashlab::sim::Simulate(fine);
        crashlab::core::VehicleTrack track;
        track.name = "robot";
        for (std::size_t row = 0; row < r.trajectory.size(); row += 33) {
          crashlab::core::TrackPoint p;
          p.t_s = r.trajectory[row].t_s;
          p.x_m = r.trajectory[row].x_m + 0.0005 * rng.Normal();
          p.y_m = r.trajectory[row].y_m + 0.0005 * rng.Normal();
          track.points.push_back(p);
        }
        const Identification id = crashlab::estimation::IdentifyController(sc, track, "sim", all);
        for (const auto& f : id.ranking) bic[f.hypothesis.label] += f.bic;
        ++runs;
      }
      runs_needed[designed].push_back(runs);
      std::printf("  trial %2d (%s), %s lamp: %d run(s)\n", trial, truth.c_str(),
                  designed ? "designed" : "random", runs);
      std::fflush(stdout);
    }
  }
  for (auto& v : runs_needed) std::sort(v.begin(), v.end());
  std::printf(
      "\nruns to a weight >= 0.99 on the truth, median over %d trials: random lamp %d, "
      "designed %d (means %.2f and %.2f)\n",
      trials, runs_needed[0][runs_needed[0].size() / 2], runs_needed[1][runs_needed[1].size() / 2],
      [&] {
        double s = 0;
        for (int x : runs_needed[0]) s += x;
        return s / trials;
      }(),
      [&] {
        double s = 0;
        for (int x : runs_needed[1]) s += x;
        return s / trials;
      }());
  return {runs_needed[0][runs_needed[0].size() / 2], runs_needed[1][runs_needed[1].size() / 2]};
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 5, lamps = 3, trials = 20, custom = 1;
  double duration = 10.0, min_correct = 0.0;
  crashlab::bench::ParseFlags(
      argc, argv,
      "Usage: identify_bench [--seeds N] [--lamps N] [--duration S] [--custom 0|1]\n"
      "                      [--trials N] [--min-correct F]\n"
      "The identification confusion matrix over rendered runs, the custom map's test, and\n"
      "the designed experiment against a random lamp; with F > 0, exit 1 when fewer than F\n"
      "of the runs are ranked right.\n",
      [&](const std::string& flag, const std::string& value) {
        const double v = std::atof(value.c_str());
        if (flag == "--seeds")
          seeds = static_cast<int>(v);
        else if (flag == "--lamps")
          lamps = static_cast<int>(v);
        else if (flag == "--duration")
          duration = v;
        else if (flag == "--trials")
          trials = static_cast<int>(v);
        else if (flag == "--custom")
          custom = static_cast<int>(v);
        else if (flag == "--min-correct")
          min_correct = v;
        else
          return false;
        return true;
      });
  const fs::path tmp =
      fs::temp_directory_path() / ("crashlab_identify_bench_" + std::to_string(std::rand()));
  int status = 0;
  if (seeds > 0 && lamps > 0) {
    const Confusion c = RunConfusion(seeds, lamps, duration, tmp);
    if (c.right < min_correct * c.runs || c.worst_wrong_weight > 0.9) status = 1;
  }
  if (custom > 0) RunCustom(duration, tmp);
  if (trials > 0) {
    const std::array<int, 2> medians = RunDesign(trials);
    if (min_correct > 0.0 && medians[1] > medians[0]) status = 1;
  }
  fs::remove_all(tmp);
  return status;
}
