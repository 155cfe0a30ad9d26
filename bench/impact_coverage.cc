// Are the impact answer's error bars honest? A Monte Carlo of random crashes,
// half passive (air-table pucks, discs on a frictionless floor: free bodies)
// and half driven (robots at a random PWM on a gripping floor): random speeds,
// approach angles, offsets, masses and restitutions. Each is simulated, its
// tracks sampled at 30 fps with 2 mm of Gaussian noise, and fitted by
// simulation in the loop (restitution free, starts guessed from the tracks,
// a restitution guess of 0.5); then, per quantity, the fraction of 95 %
// intervals that cover the simulator's truth: Δv and PDOF per vehicle
// against the collision pulse of events.json, the restitution, and the
// start speeds. Honest intervals cover 95 % of the time.
//
// Every crash drawn is accounted for: one whose simulation has no collision
// (the two miss each other) is still fitted, its start speeds' intervals
// count, and a fit that reports an impact there is a false detection,
// counted as a miss; one whose collision comes too early or too late to fit
// either side is counted and printed, not silently dropped.
//
// Beside each simulation fit, the kinematic windows on the same tracks (as
// `crashlab fit` without simulation in the loop): their delta-v and
// restitution intervals' coverage, and each fit's worst delta-v error.
//
// Usage: impact_coverage [--crashes N] [--first K] [--seed S] [--jobs J]
//                        [--kinds both|passive] [--min-coverage F]
//                        [--max-coverage F] [--sigma-scale S]
// Deterministic for the same arguments (each crash has its own random
// stream). --min-coverage / --max-coverage: exit 1 when the pooled coverage
// is outside [min, max] (the small version in ctest: too narrow intervals
// fail, and so do too wide ones). --sigma-scale S is a test of the test only:
// every interval's half-widths are multiplied by S about its value before it
// is checked, as if the estimator's sigmas were S times what it reports (0.5
// and 3 must make the ctest band fail; docs/reconstruction.md has the runs).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bench/flags.h"
#include "core/error.h"
#include "core/random.h"
#include "core/scenario.h"
#include "core/units.h"
#include "estimation/reconstruction.h"
#include "estimation/sim_fit.h"
#include "sim/simulation.h"

namespace {

using crashlab::core::RandomStream;
using crashlab::core::Rng;
using crashlab::core::Scenario;
using crashlab::core::VehicleSpec;
using crashlab::estimation::Estimate;

constexpr double kCollisionAtS = 1.0;  // both would reach the meeting point then
constexpr double kNoiseM = 0.002;
constexpr double kFps = 30.0;

// --kinds passive: every crash drawn passive (the clean impacts of free
// bodies); both (the default): every other one driven.
bool g_all_passive = false;

struct Crash {
  bool driven = false;
  Scenario scenario;
  std::string description;
};

double Uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.Uniform(); }

// The speed a robot cruises at under its program (a short simulation of it
// alone).
double CruiseSpeed(const Scenario& base, const VehicleSpec& v) {
  Scenario alone = base;
  alone.vehicles = {v};
  alone.duration_s = 0.01;
  const auto r = crashlab::sim::Simulate(alone);
  return std::hypot(r.trajectory[0].vx_mps, r.trajectory[0].vy_mps);
}

// One random crash; `attempt` draws another where the first would start the
// vehicles touching (small approach angles put both near the meeting point).
Crash MakeCrash(std::uint64_t seed, int index, int attempt) {
  Rng rng(seed, RandomStream::kMonteCarlo,
          1000 + static_cast<std::uint64_t>(index) + 100000 * static_cast<std::uint64_t>(attempt));
  Crash c;
  c.driven = !g_all_passive && index % 2 == 1;
  Scenario& sc = c.scenario;
  sc.name = "crash-" + std::to_string(index);
  sc.seed = seed + static_cast<std::uint64_t>(index);
  sc.output_rate_hz = kFps;
  sc.duration_s = kCollisionAtS + 0.7;
  sc.collision_restitution = Uniform(rng, 0.1, 0.8);
  sc.collision_friction = 0.3;
  sc.floor_friction = c.driven ? 0.8 : 0.0;
  const double heading_b = Uniform(rng, -M_PI, M_PI);
  const double approach =
      crashlab::core::RadFromDeg(Uniform(rng, 30.0, 180.0)) * (rng.Uniform() < 0.5 ? -1 : 1);
  const double offset = Uniform(rng, -0.05, 0.05);
  const double headings[2] = {heading_b + approach, heading_b};
  char text[256];
  std::snprintf(text, sizeof text, "%s, approach %.0f deg, offset %.3f m, e %.2f",
                c.driven ? "driven" : "passive", crashlab::core::DegFromRad(approach), offset,
                sc.collision_restitution);
  c.description = text;
  for (int k = 0; k < 2; ++k) {
    VehicleSpec v;
    v.name = std::string(1, static_cast<char>('a' + k));
    v.mass_kg = Uniform(rng, 0.3, 0.9);
    v.controller.kind = crashlab::core::ControllerKind::kNone;
    double speed = 0.0;
    if (c.driven) {
      v.controller.pwm = static_cast<int>(Uniform(rng, 120, 255));
      v.start.cruising = true;
      speed = CruiseSpeed(sc, v);
    } else {
      // An air-table puck: a disc, so the line of centres is the contact's
      // normal and the kinematic windows' restitution is the contact's.
      v.body = crashlab::core::BodyKind::kPuck;
      v.length_m = v.width_m = Uniform(rng, 0.06, 0.12);
      v.height_m = 0.02;
      v.controller.pwm = 0;
      speed = Uniform(rng, 0.1, 0.45);
      v.start.speed_mps = speed;
    }
    // b is struck (it may be slow); a strikes, its line offset sideways.
    if (k == 1) speed *= 0.6;
    if (k == 1 && !c.driven) v.start.speed_mps = speed;
    const double ux = std::cos(headings[k]), uy = std::sin(headings[k]);
    const double side = k == 0 ? offset : 0.0;
    v.start.heading_rad = headings[k];
    v.start.x_m = -ux * speed * kCollisionAtS - uy * side;
    v.start.y_m = -uy * speed * kCollisionAtS + ux * side;
    sc.vehicles.push_back(v);
  }
  return c;
}

// A crash whose vehicles start clear of each other (centres farther apart
// than their half-diagonals and 5 cm).
Crash MakeCrash(std::uint64_t seed, int index) {
  for (int attempt = 0;; ++attempt) {
    Crash c = MakeCrash(seed, index, attempt);
    const auto& a = c.scenario.vehicles[0];
    const auto& b = c.scenario.vehicles[1];
    const double clear =
        0.5 * (std::hypot(a.length_m, a.width_m) + std::hypot(b.length_m, b.width_m));
    if (std::hypot(a.start.x_m - b.start.x_m, a.start.y_m - b.start.y_m) > clear + 0.05) return c;
  }
}

struct Outcome {
  bool driven = false;
  bool fitted = false;
  // covered / tried per quantity: dv (2), pdof (2), restitution, start speed (2)
  int covered[4] = {0, 0, 0, 0};
  int tried[4] = {0, 0, 0, 0};
  // The kinematic windows beside it (crashlab fit without --simulation-fit):
  // the same counts for the quantities they give with an interval: delta-v
  // and restitution (their PDOF has no sigma; their start speed is the
  // first window's, not the simulation's start).
  int kinematic_covered[4] = {0, 0, 0, 0};
  int kinematic_tried[4] = {0, 0, 0, 0};
  std::string kinematic_note;    // why the windows gave no impact, if they did not
  std::string kinematic_values;  // their first delta-v and restitution, for the line
  // The worst delta-v error of each fit over the crash's two vehicles, as a
  // fraction of the true delta-v or of 0.05 m/s, whichever is larger (NaN:
  // no impact fitted).
  double worst_dv_error = NAN, kinematic_worst_dv_error = NAN;
  bool false_detection = false;  // an impact fitted where the simulation has none
  double seconds = 0.0;
  std::string line;
};

const char* kQuantity[4] = {"delta-v", "PDOF", "restitution", "start speed"};

// The test of the test (--sigma-scale): the estimator's half-widths times
// this, about its value.
double g_sigma_scale = 1.0;

bool Covers(const Estimate& e, double truth) {
  const double lower = e.value - g_sigma_scale * (e.value - e.lower);
  const double upper = e.value + g_sigma_scale * (e.upper - e.value);
  return truth >= lower && truth <= upper;
}

// |fit - truth| over max(truth, 0.05 m/s): the delta-v error the bench
// reports (a glancing crash's few cm/s judged against 5 cm/s, not itself).
double DeltaVError(double fitted, double truth) {
  return std::fabs(fitted - truth) / std::max(std::fabs(truth), 0.05);
}

// The kinematic windows' answer on the same tracks, as `crashlab fit` gives
// it without simulation in the loop (the robots' scenario as its world where
// they are driven), scored into `out` against the collision `event`.
void ScoreKinematic(const Crash& crash, const std::vector<crashlab::core::VehicleTrack>& tracks,
                    const crashlab::core::ContactEvent& event, Outcome* out) {
  crashlab::core::TracksFile file;
  file.source = crash.scenario.name;
  file.vehicles = tracks;
  out->kinematic_tried[0] += 2;
  out->kinematic_tried[2] += 1;
  std::optional<crashlab::estimation::Reconstruction> r;
  try {
    r = crashlab::estimation::Reconstruct(file, crash.scenario.vehicles, crash.scenario.name, {},
                                          crash.driven ? &crash.scenario : nullptr);
  } catch (const crashlab::core::InputError& e) {
    out->kinematic_note = std::string("refused: ") + e.what();
    return;
  }
  if (!r->impact) {
    out->kinematic_note = "no impact found: " + r->no_impact_reason;
    return;
  }
  const auto& impact = *r->impact;
  out->kinematic_worst_dv_error = 0.0;
  for (int k = 0; k < 2; ++k) {
    const auto& dv = impact.delta_v_mps[static_cast<std::size_t>(event.vehicles[k])];
    out->kinematic_covered[0] += Covers(dv, event.delta_v_mps[k]);
    out->kinematic_worst_dv_error =
        std::max(out->kinematic_worst_dv_error, DeltaVError(dv.value, event.delta_v_mps[k]));
  }
  out->kinematic_covered[2] += Covers(impact.restitution, event.restitution);
  const auto& dv = impact.delta_v_mps[static_cast<std::size_t>(event.vehicles[0])];
  char text[160];
  std::snprintf(text, sizeof text, "dv %.3f [%.3f, %.3f], e %.2f [%.2f, %.2f]", dv.value, dv.lower,
                dv.upper, impact.restitution.value, impact.restitution.lower,
                impact.restitution.upper);
  out->kinematic_values = text;
}

// The kinematic windows' part of a crash's line.
std::string KinematicText(const Outcome& out) {
  if (!out.kinematic_note.empty()) return "; kinematic: " + out.kinematic_note;
  char text[100];
  std::snprintf(text, sizeof text, ", covered %d/2 %d/1", out.kinematic_covered[0],
                out.kinematic_covered[2]);
  return "; kinematic " + out.kinematic_values + text;
}

// What became of a crash drawn: fitted against its collision, fitted
// without one (the simulation has none), or not fitted (its collision too
// early or too late in the clip to fit either side).
enum class Kind { kCollision, kNoCollision, kTooEarlyOrLate };

std::optional<Outcome> RunCrash(std::uint64_t seed, int index, Kind* kind) {
  Crash crash = MakeCrash(seed, index);
  const crashlab::sim::SimResult truth = crashlab::sim::Simulate(crash.scenario);
  *kind = truth.collisions.empty() ? Kind::kNoCollision : Kind::kCollision;
  if (!truth.collisions.empty()) {
    const auto& event = truth.collisions.front();
    if (event.t_s < 0.3 || event.t_s > crash.scenario.duration_s - 0.4) {
      *kind = Kind::kTooEarlyOrLate;
      return std::nullopt;
    }
  }

  Rng noise(seed, RandomStream::kMonteCarlo, 5000 + static_cast<std::uint64_t>(index));
  std::vector<crashlab::core::VehicleTrack> tracks(2);
  for (int k = 0; k < 2; ++k) tracks[k].name = crash.scenario.vehicles[k].name;
  for (const auto& s : truth.trajectory) {
    crashlab::core::TrackPoint p;
    p.t_s = s.t_s;
    p.x_m = s.x_m + kNoiseM * noise.Normal();
    p.y_m = s.y_m + kNoiseM * noise.Normal();
    p.sigma_m = kNoiseM;
    tracks[s.vehicle].points.push_back(p);
    tracks[s.vehicle].heading_rad.push_back(NAN);
  }

  crashlab::estimation::SimFitOptions options;
  options.start_speed = crash.driven ? crashlab::estimation::StartSpeedModel::kCruising
                                     : crashlab::estimation::StartSpeedModel::kFree;
  options.fit_restitution = true;
  options.jobs = 1;  // the crashes run side by side (--jobs), each fit on one thread
  Scenario blind = crash.scenario;
  blind.collision_restitution = 0.5;
  const auto start = std::chrono::steady_clock::now();
  Outcome out;
  out.driven = crash.driven;
  const crashlab::estimation::SimFitResult fit =
      crashlab::estimation::FitBySimulation(blind, tracks, crash.scenario.name, options);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char text[512];
  if (truth.collisions.empty()) {
    // No collision to compare with: the start speeds still are, and an
    // impact in the fit is a false detection (one miss).
    for (int k = 0; k < 2; ++k) {
      const auto& s0 = truth.trajectory[static_cast<std::size_t>(k)];
      out.tried[3]++;
      out.covered[3] += Covers(fit.vehicles[static_cast<std::size_t>(k)].speed_mps,
                               std::hypot(s0.vx_mps, s0.vy_mps));
    }
    out.false_detection = fit.impact.has_value();
    out.fitted = !out.false_detection;
    std::snprintf(text, sizeof text, "%3d %-55s no collision in the simulation; the fit %s, %.1f s",
                  index, crash.description.c_str(),
                  out.false_detection ? "REPORTS AN IMPACT (false detection)" : "reports none",
                  out.seconds);
    out.line = text;
    return out;
  }
  const auto& event = truth.collisions.front();
  ScoreKinematic(crash, tracks, event, &out);
  if (!fit.impact) {
    std::snprintf(text, sizeof text,
                  "%3d %-55s no impact in the fitted simulation (true at %.3f s)", index,
                  crash.description.c_str(), event.t_s);
    out.line = text + KinematicText(out);
    for (const auto& w : fit.warnings) out.line += "\n      warning: " + w;
    for (int q = 0; q < 4; ++q) out.tried[q] += q == 2 ? 1 : 2;
    return out;
  }
  out.fitted = true;
  const auto& p = *fit.impact;
  out.worst_dv_error = 0.0;
  for (int k = 0; k < 2; ++k) {
    const int j = p.vehicles[0] == crash.scenario.vehicles[event.vehicles[k]].name ? 0 : 1;
    out.tried[0]++;
    out.covered[0] += Covers(p.delta_v_mps[j], event.delta_v_mps[k]);
    out.worst_dv_error =
        std::max(out.worst_dv_error, DeltaVError(p.delta_v_mps[j].value, event.delta_v_mps[k]));
    Estimate pdof = p.pdof_rad[j];
    const double shift =
        std::remainder(event.pdof_rad[k] - pdof.value, 2 * M_PI) - (event.pdof_rad[k] - pdof.value);
    out.tried[1]++;
    out.covered[1] += Covers(pdof, event.pdof_rad[k] - shift);
  }
  out.tried[2]++;
  out.covered[2] += Covers(p.restitution, event.restitution);
  for (int k = 0; k < 2; ++k) {
    const auto& s0 = truth.trajectory[static_cast<std::size_t>(k)];
    out.tried[3]++;
    out.covered[3] += Covers(fit.vehicles[static_cast<std::size_t>(k)].speed_mps,
                             std::hypot(s0.vx_mps, s0.vy_mps));
  }
  std::snprintf(
      text, sizeof text,
      "%3d %-55s dv %.3f [%.3f, %.3f] (true %.3f), e %.2f [%.2f, %.2f] (true %.2f), "
      "covered %d/2 %d/2 %d/1 %d/2, %.1f s",
      index, crash.description.c_str(), p.delta_v_mps[0].value, p.delta_v_mps[0].lower,
      p.delta_v_mps[0].upper,
      event.delta_v_mps[p.vehicles[0] == crash.scenario.vehicles[event.vehicles[0]].name ? 0 : 1],
      p.restitution.value, p.restitution.lower, p.restitution.upper, event.restitution,
      out.covered[0], out.covered[1], out.covered[2], out.covered[3], out.seconds);
  out.line = text + KinematicText(out);
  return out;
}

// The coverage table of `outcomes` (crash `first` on), each fit's worst
// delta-v error and what became of every crash drawn, printed; the pooled
// coverage of the simulation fit's intervals (a false detection a miss).
double PrintCoverage(const std::vector<std::optional<Outcome>>& outcomes,
                     const std::vector<Kind>& kinds, std::uint64_t seed, int first) {
  const int crashes = static_cast<int>(outcomes.size());
  int covered[2][4] = {}, tried[2][4] = {}, runs[2] = {}, no_impact[2] = {};
  int kinematic_covered[2][4] = {}, kinematic_tried[2][4] = {}, kinematic_none[2] = {};
  // The worst delta-v error per kind, simulation fit [0] and kinematic [1],
  // and the crash it is in.
  double worst[2][2] = {}, worst_at[2][2] = {{-1, -1}, {-1, -1}};
  int no_collision = 0, false_detections = 0, not_fitted = 0;
  double seconds[2] = {};
  // Misses per crash (of its intervals): their scatter against a binomial's
  // says how strongly one crash's intervals miss together.
  std::vector<std::pair<int, int>> per_crash;  // {misses, intervals}
  for (std::size_t u = 0; u < outcomes.size(); ++u) {
    const auto& o = outcomes[u];
    if (kinds[u] == Kind::kTooEarlyOrLate) ++not_fitted;
    if (!o) continue;
    const int kind = o->driven ? 1 : 0;
    if (kinds[u] == Kind::kNoCollision) {
      ++no_collision;
      false_detections += o->false_detection ? 1 : 0;
    } else {
      ++runs[kind];
      no_impact[kind] += o->fitted ? 0 : 1;
    }
    seconds[kind] += o->seconds;
    kinematic_none[kind] += o->kinematic_note.empty() ? 0 : 1;
    const double errors[2] = {o->worst_dv_error, o->kinematic_worst_dv_error};
    for (int f = 0; f < 2; ++f) {
      if (errors[f] > worst[kind][f]) {
        worst[kind][f] = errors[f];
        worst_at[kind][f] = first + static_cast<int>(u);
      }
    }
    int misses = o->false_detection ? 1 : 0, intervals = misses;
    for (int q = 0; q < 4; ++q) {
      covered[kind][q] += o->covered[q];
      tried[kind][q] += o->tried[q];
      kinematic_covered[kind][q] += o->kinematic_covered[q];
      kinematic_tried[kind][q] += o->kinematic_tried[q];
      misses += o->tried[q] - o->covered[q];
      intervals += o->tried[q];
    }
    per_crash.push_back({misses, intervals});
  }
  std::printf("\nCoverage of the 95 %% intervals (target 0.92-0.97), seed %llu, crashes %d-%d%s:\n",
              static_cast<unsigned long long>(seed), first, first + crashes - 1,
              g_sigma_scale != 1.0 ? " (TEST OF THE TEST: sigmas scaled)" : "");
  if (g_sigma_scale != 1.0) {
    std::printf("every interval's half-widths scaled by %.3g (--sigma-scale)\n", g_sigma_scale);
  }
  std::printf(
      "| quantity | passive, simulation fit | passive, kinematic windows | driven, simulation "
      "fit | driven, kinematic windows |\n|---|---|---|---|---|\n");
  const auto cell = [](int c, int t) {
    if (t == 0) return std::string("n/a");
    char text[64];
    std::snprintf(text, sizeof text, "%.3f (%d/%d)", double(c) / t, c, t);
    return std::string(text);
  };
  int pooled_covered = 0, pooled_tried = 0;
  for (int q = 0; q < 4; ++q) {
    std::printf("| %s | %s | %s | %s | %s |\n", kQuantity[q],
                cell(covered[0][q], tried[0][q]).c_str(),
                cell(kinematic_covered[0][q], kinematic_tried[0][q]).c_str(),
                cell(covered[1][q], tried[1][q]).c_str(),
                cell(kinematic_covered[1][q], kinematic_tried[1][q]).c_str());
    pooled_covered += covered[0][q] + covered[1][q];
    pooled_tried += tried[0][q] + tried[1][q];
  }
  // A false detection is a wrong answer: one miss.
  pooled_tried += false_detections;
  for (int kind = 0; kind < 2; ++kind) {
    std::printf("%s: %d crashes fitted (%d without an impact in the fit), %.1f s per fit\n",
                kind ? "driven" : "passive", runs[kind], no_impact[kind],
                runs[kind] ? seconds[kind] / runs[kind] : 0.0);
  }
  for (int kind = 0; kind < 2; ++kind) {
    if (runs[kind] == 0) continue;
    std::printf(
        "%s: worst delta-v error (of the true delta-v or 0.05 m/s, whichever is larger): "
        "simulation fit %.1f %% (crash %.0f), kinematic windows %.1f %% (crash %.0f; %d crashes "
        "without their impact)\n",
        kind ? "driven" : "passive", 100 * worst[kind][0], worst_at[kind][0], 100 * worst[kind][1],
        worst_at[kind][1], kinematic_none[kind]);
  }
  std::printf(
      "no collision in the simulation: %d crashes (start speeds counted; %d false detections, "
      "each a miss); collision too early or too late to fit: %d crashes, not fitted\n",
      no_collision, false_detections, not_fitted);
  // The design effect: the variance of misses per crash over the binomial's
  // at the pooled miss rate (1: independent intervals; m, a crash's m
  // intervals missing all together).
  const double pooled = pooled_tried ? double(pooled_covered) / pooled_tried : 0.0;
  double var = 0.0, binomial = 0.0;
  for (const auto& [misses, intervals] : per_crash) {
    var += std::pow(misses - (1.0 - pooled) * intervals, 2);
    binomial += intervals * pooled * (1.0 - pooled);
  }
  if (binomial > 0.0) {
    std::printf(
        "misses per crash scatter %.2f times a binomial's: about %.0f independent intervals of "
        "%d\n",
        var / binomial, pooled_tried / std::max(1.0, var / binomial), pooled_tried);
  }
  std::printf("pooled coverage %.3f (%d/%d)\n", pooled, pooled_covered, pooled_tried);
  return pooled;
}

}  // namespace

int main(int argc, char** argv) {
  int crashes = 200, first = 0, jobs = 2;
  std::uint64_t seed = 1;
  double min_coverage = -1.0, max_coverage = 2.0;
  crashlab::bench::ParseFlags(
      argc, argv,
      "Usage: impact_coverage [--crashes N] [--first K] [--seed S] [--jobs J]\n"
      "                       [--kinds both|passive] [--min-coverage F] [--max-coverage F]\n"
      "                       [--sigma-scale S]\n"
      "A Monte Carlo of random passive and driven crashes (--kinds passive: passive only),\n"
      "each fitted by simulation in the loop and by the kinematic windows: the fraction of\n"
      "95 % intervals that cover the simulator's truth (delta-v, PDOF, restitution, start\n"
      "speeds), and the worst delta-v error. Defaults: 200 crashes, seed 1, 2 jobs. Exit 1\n"
      "when the simulation fit's pooled coverage is outside [--min-coverage, --max-coverage].\n",
      [&](const std::string& flag, const std::string& value) {
        if (flag == "--crashes")
          crashes = std::atoi(value.c_str());
        else if (flag == "--first")
          first = std::atoi(value.c_str());
        else if (flag == "--seed")
          seed = std::strtoull(value.c_str(), nullptr, 10);
        else if (flag == "--jobs")
          jobs = std::max(1, std::atoi(value.c_str()));
        else if (flag == "--min-coverage")
          min_coverage = std::atof(value.c_str());
        else if (flag == "--max-coverage")
          max_coverage = std::atof(value.c_str());
        else if (flag == "--sigma-scale")
          g_sigma_scale = std::atof(value.c_str());
        else if (flag == "--kinds" && (value == "passive" || value == "both"))
          g_all_passive = value == "passive";
        else
          return false;
        return true;
      });
  if (!(g_sigma_scale > 0.0)) {
    std::fprintf(stderr, "impact_coverage: --sigma-scale must be positive\n");
    return 2;
  }
  std::vector<std::optional<Outcome>> outcomes(static_cast<std::size_t>(crashes));
  std::vector<Kind> kinds(static_cast<std::size_t>(crashes), Kind::kCollision);
  std::atomic<int> next{0};
  std::mutex print;
  auto worker = [&] {
    for (int i; (i = next++) < crashes;) {
      const auto u = static_cast<std::size_t>(i);
      outcomes[u] = RunCrash(seed, first + i, &kinds[u]);
      std::lock_guard<std::mutex> lock(print);
      if (outcomes[u]) {
        std::fprintf(stderr, "%s\n", outcomes[u]->line.c_str());
      } else {
        std::fprintf(stderr, "%3d collision too early or too late in the clip to fit: not fitted\n",
                     first + i);
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();

  const double pooled = PrintCoverage(outcomes, kinds, seed, first);
  if (min_coverage >= 0.0 && !(pooled >= min_coverage)) {
    std::printf("FAIL: pooled coverage %.3f below %.3f: intervals too narrow\n", pooled,
                min_coverage);
    return 1;
  }
  if (!(pooled <= max_coverage)) {
    std::printf("FAIL: pooled coverage %.3f above %.3f: intervals too wide\n", pooled,
                max_coverage);
    return 1;
  }
  return 0;
}
