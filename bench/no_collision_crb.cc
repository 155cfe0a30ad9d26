// Is the fit without a collision efficient? A Monte Carlo of straight
// constant-velocity tracks (issue #24 item 4): per trial two vehicles, each
// at a random speed (0.1-1 m/s) and heading, far apart so that they never
// come near each other, tracked at 30 fps for 1 s with 2 mm of Gaussian
// noise per axis. Each trial's tracks go through estimation::Reconstruct
// with the default options, as `crashlab fit` has them (pipeline/fit.cc,
// a vehicles-only file: no world); per vehicle its reported start speed and
// heading (MotionState `initial`, at the first observation) are compared
// with the truth.
//
// The Cramer-Rao bound: the line x(t) = x0 + vx (t - t_r), y(t) = y0 + vy
// (t - t_r) with iid N(0, sigma^2) noise per axis has the Fisher matrix
// F = sum_i J_i^T J_i / sigma^2 in (x0, y0, vx, vy), J_i = [I, (t_i - t_r) I];
// the bound on the speed |v| is u^T C_v u and on the heading w^T C_v w / |v|^2
// (u = v / |v|, w = u turned 90 deg, C_v the velocity block of F^-1). t_r is
// the time the fit reports them at (its first observation); for a straight
// line the velocity block does not depend on it (sigma^2 / sum (t_i - mean t)^2
// per axis), but the computation keeps it explicit. The bound holds for any
// unbiased estimator, whether the noise sigma is known or not (the Fisher
// matrix is block-diagonal in the line and sigma).
//
// Printed per quantity: the RMSE, the RMS of the per-fit bounds, their
// quotient, and the ratio: the RMS of error / bound, each fit against its own
// bound (the speed's is the same for every track; the heading's is 10x
// larger at 0.1 m/s than at 1 m/s, so the quotient of the pooled heading RMSE
// rests on the slowest tracks: about a quarter of the fits' worth, and one
// false acceleration on a 0.1 m/s track moves it by ~0.05); the coverage of
// the 95 % intervals; the motion models chosen, with the ratio per model;
// beside it the plain least-squares line over the whole track, which is
// efficient (its ratio is 1 up to the Monte Carlo's scatter). Every table
// twice: with crashlab fit's defaults, and with BIC alone choosing the model
// (MotionFitOptions::acceleration_false_alarm = 1, as before issue #24 item 4).
//
// Usage: no_collision_crb [--trials N] [--seed S] [--max-ratio R]
//                         [--acceleration-false-alarm P]
// Deterministic for the same arguments (each trial its own random stream).
// --max-ratio R: exit 1 when the defaults' ratio (speed or heading) exceeds R
// (the small version in ctest). --acceleration-false-alarm P: the first
// table with that option instead of the default.
#include <Eigen/Dense>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/random.h"
#include "core/scenario.h"
#include "core/units.h"
#include "estimation/reconstruction.h"

namespace {

using crashlab::core::RandomStream;
using crashlab::core::Rng;
using crashlab::core::WrapAngle;
using crashlab::estimation::Estimate;
using crashlab::estimation::MotionModel;

constexpr double kFps = 30.0;
constexpr int kFrames = 31;  // t = 0, 1/30, ..., 1 s
constexpr double kNoiseM = 0.002;
constexpr int kModels = 3;  // MotionModel's values

double Uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.Uniform(); }

struct Truth {
  double x0_m, y0_m, speed_mps, heading_rad;
};

// The Cramer-Rao bounds (1 sigma) of speed and heading at t_r.
std::array<double, 2> CramerRao(const std::vector<double>& t_s, double t_r, const Truth& truth) {
  Eigen::Matrix4d fisher = Eigen::Matrix4d::Zero();
  for (double t : t_s) {
    Eigen::Matrix<double, 2, 4> j = Eigen::Matrix<double, 2, 4>::Zero();
    j.block<2, 2>(0, 0).setIdentity();
    j.block<2, 2>(0, 2) = (t - t_r) * Eigen::Matrix2d::Identity();
    fisher += j.transpose() * j / (kNoiseM * kNoiseM);
  }
  const Eigen::Matrix2d cv = fisher.inverse().block<2, 2>(2, 2);
  const Eigen::Vector2d u(std::cos(truth.heading_rad), std::sin(truth.heading_rad));
  const Eigen::Vector2d w(-u.y(), u.x());
  return {std::sqrt(u.dot(cv * u)), std::sqrt(w.dot(cv * w)) / truth.speed_mps};
}

// Sums of one estimator's errors over fits, per quantity (speed, heading).
struct Tally {
  int fits = 0;
  std::array<double, 2> sq_error{}, sq_bound{}, sq_normalized{};
  std::array<int, 2> covered{}, intervals{};

  void Add(const std::array<double, 2>& error, const std::array<double, 2>& bound) {
    ++fits;
    for (int q = 0; q < 2; ++q) {
      sq_error[q] += error[q] * error[q];
      sq_bound[q] += bound[q] * bound[q];
      sq_normalized[q] += std::pow(error[q] / bound[q], 2);
    }
  }
  double Rmse(int q) const { return std::sqrt(sq_error[q] / fits); }
  double Bound(int q) const { return std::sqrt(sq_bound[q] / fits); }
  double Ratio(int q) const { return Rmse(q) / Bound(q); }
  double Normalized(int q) const { return std::sqrt(sq_normalized[q] / fits); }
};

bool Covers(const Estimate& e, double truth, bool angle) {
  if (!e.sigma) return false;
  const double off = angle ? WrapAngle(truth - e.value) : truth - e.value;
  return off >= e.lower - e.value && off <= e.upper - e.value;
}

// The plain least-squares line's speed and heading (the baseline).
std::array<double, 2> LineFit(const crashlab::core::VehicleTrack& track) {
  double mt = 0, mx = 0, my = 0;
  const double n = static_cast<double>(track.points.size());
  for (const auto& p : track.points) mt += p.t_s / n, mx += p.x_m / n, my += p.y_m / n;
  double stt = 0, stx = 0, sty = 0;
  for (const auto& p : track.points) {
    stt += (p.t_s - mt) * (p.t_s - mt);
    stx += (p.t_s - mt) * (p.x_m - mx);
    sty += (p.t_s - mt) * (p.y_m - my);
  }
  return {std::hypot(stx / stt, sty / stt), std::atan2(sty, stx)};
}

double MotionFitOptionsDefault() {
  return crashlab::estimation::MotionFitOptions{}.acceleration_false_alarm;
}

struct Totals {
  Tally fit, baseline;
  std::array<Tally, kModels> by_model;
  double seconds = 0.0;
};

// A fitted configuration: its options, and its sums over the trials.
struct Config {
  const char* name;
  crashlab::estimation::ReconstructionOptions options;
  Totals totals;
};

// One trial: two vehicles' tracks, fitted together as `crashlab fit` does,
// by every configuration.
void RunTrial(std::uint64_t seed, int trial, std::vector<Config>* configs) {
  Rng rng(seed, RandomStream::kMonteCarlo, static_cast<std::uint64_t>(trial));
  crashlab::core::TracksFile tracks;
  tracks.source = "no_collision_crb trial " + std::to_string(trial);
  std::vector<crashlab::core::VehicleSpec> specs(2);
  std::array<Truth, 2> truth;
  std::vector<double> times;
  for (int k = 0; k < kFrames; ++k) times.push_back(k / kFps);
  for (int v = 0; v < 2; ++v) {
    specs[static_cast<std::size_t>(v)].name = v == 0 ? "red" : "blue";
    // 5 m apart: at most 1 m of travel each, so never within contact reach.
    truth[v] = {5.0 * v + Uniform(rng, -0.5, 0.5), Uniform(rng, -0.5, 0.5), Uniform(rng, 0.1, 1.0),
                Uniform(rng, -crashlab::core::kPi, crashlab::core::kPi)};
    crashlab::core::VehicleTrack track;
    track.name = specs[static_cast<std::size_t>(v)].name;
    for (double t : times) {
      const double x = truth[v].x0_m + truth[v].speed_mps * std::cos(truth[v].heading_rad) * t;
      const double y = truth[v].y0_m + truth[v].speed_mps * std::sin(truth[v].heading_rad) * t;
      track.points.push_back({t, x + kNoiseM * rng.Normal(), y + kNoiseM * rng.Normal()});
      track.heading_rad.push_back(NAN);
      track.heading_is_axis.push_back(false);
    }
    tracks.vehicles.push_back(track);
  }
  for (Config& config : *configs) {
    Totals* totals = &config.totals;
    const auto start = std::chrono::steady_clock::now();
    const auto rec =
        crashlab::estimation::Reconstruct(tracks, specs, "no_collision_crb", config.options);
    totals->seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (rec.impact) {
      std::fprintf(stderr, "trial %d: an impact was reported between tracks 5 m apart\n", trial);
      std::exit(1);
    }
    for (int v = 0; v < 2; ++v) {
      const auto& r = rec.vehicles[static_cast<std::size_t>(v)];
      const auto bound = CramerRao(times, r.initial.t_s, truth[v]);
      const std::array<double, 2> error = {
          r.initial.speed_mps.value - truth[v].speed_mps,
          WrapAngle(r.initial.heading_rad.value - truth[v].heading_rad)};
      totals->fit.Add(error, bound);
      totals->by_model[static_cast<int>(r.initial_fit.selected)].Add(error, bound);
      const bool covered[2] = {Covers(r.initial.speed_mps, truth[v].speed_mps, false),
                               Covers(r.initial.heading_rad, truth[v].heading_rad, true)};
      for (int q = 0; q < 2; ++q) {
        totals->fit.covered[q] += covered[q] ? 1 : 0;
        totals->fit.intervals[q] += 1;
      }
      const auto line = LineFit(tracks.vehicles[static_cast<std::size_t>(v)]);
      totals->baseline.Add(
          {line[0] - truth[v].speed_mps, WrapAngle(line[1] - truth[v].heading_rad)}, bound);
    }
  }
}

void PrintRow(const char* quantity, const char* unit, double scale, const Tally& fit,
              const Tally& baseline, int q) {
  std::printf("| %s | %.4g %s | %.4g %s | %.3f | **%.3f** | %.3f (%d/%d) | %.3f |\n", quantity,
              fit.Rmse(q) * scale, unit, fit.Bound(q) * scale, unit, fit.Ratio(q),
              fit.Normalized(q), double(fit.covered[q]) / fit.intervals[q], fit.covered[q],
              fit.intervals[q], baseline.Normalized(q));
}

void PrintTables(const Config& config) {
  const Tally& fit = config.totals.fit;
  std::printf("\n%s: %.2f ms per Reconstruct\n", config.name,
              1e3 * config.totals.seconds / (fit.fits / 2));
  std::printf(
      "| start | RMSE | Cramer-Rao bound (RMS) | RMSE / bound | ratio: RMS of error / bound | "
      "95 %% coverage | least-squares line's ratio |\n|---|---|---|---|---|---|---|\n");
  PrintRow("speed", "m/s", 1.0, fit, config.totals.baseline, 0);
  PrintRow("heading", "deg", crashlab::core::kDegPerRad, fit, config.totals.baseline, 1);
  std::printf("\n| model chosen | fits | share | speed ratio | heading ratio |\n");
  std::printf("|---|---|---|---|---|\n");
  for (int m = 0; m < kModels; ++m) {
    const Tally& t = config.totals.by_model[m];
    const char* name = crashlab::estimation::MotionModelName(static_cast<MotionModel>(m));
    if (t.fits == 0) {
      std::printf("| %s | 0 | 0.000 | - | - |\n", name);
    } else {
      std::printf("| %s | %d | %.3f | %.3f | %.3f |\n", name, t.fits, double(t.fits) / fit.fits,
                  t.Normalized(0), t.Normalized(1));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 300;
  std::uint64_t seed = 1;
  double max_ratio = -1.0;
  std::vector<Config> configs(2);
  configs[0].name = "crashlab fit's defaults";
  configs[1].name = "baseline, BIC alone (fit.acceleration_false_alarm = 1)";
  configs[1].options.fit.acceleration_false_alarm = 1.0;
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "no_collision_crb: %s needs a value\n", flag.c_str());
      return 2;
    }
    if (flag == "--trials")
      trials = std::atoi(argv[i + 1]);
    else if (flag == "--seed")
      seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (flag == "--max-ratio")
      max_ratio = std::atof(argv[i + 1]);
    else if (flag == "--acceleration-false-alarm")
      configs[0].options.fit.acceleration_false_alarm = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "no_collision_crb: unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  if (trials < 1) {
    std::fprintf(stderr, "no_collision_crb: --trials must be at least 1\n");
    return 2;
  }
  for (int trial = 0; trial < trials; ++trial) RunTrial(seed, trial, &configs);

  std::printf(
      "Straight constant-velocity tracks, no collision: %d trials x 2 vehicles, seed %llu, "
      "%.0f fps, %d frames (%.3f s), %.1f mm noise; start speed and heading at the first "
      "observation\n",
      trials, static_cast<unsigned long long>(seed), kFps, kFrames, (kFrames - 1) / kFps,
      kNoiseM * 1e3);
  if (configs[0].options.fit.acceleration_false_alarm != MotionFitOptionsDefault()) {
    std::printf("(--acceleration-false-alarm %.3g instead of the default)\n",
                configs[0].options.fit.acceleration_false_alarm);
  }
  for (const Config& config : configs) PrintTables(config);
  const Tally& fit = configs[0].totals.fit;
  if (max_ratio > 0.0) {
    bool ok = true;
    for (int q = 0; q < 2; ++q) {
      if (!(fit.Normalized(q) <= max_ratio)) {
        std::printf("FAIL: %s ratio %.3f above %.3f\n", q == 0 ? "speed" : "heading",
                    fit.Normalized(q), max_ratio);
        ok = false;
      }
    }
    if (!ok) return 1;
    std::printf("\nPASS: the defaults' ratios are at most %.3g\n", max_ratio);
  }
  return 0;
}
