// Simulation in the loop: its options, the set-up of the fit (tracks matched
// to vehicles, the observations, the starting guess) and the order of its
// stages (sim_fit_stages.h).
#include "estimation/sim_fit.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <utility>
#include <vector>

#include "core/error.h"
#include "estimation/check.h"
#include "estimation/sim_fit_stages.h"
#include "sim/simulation.h"
#include "sim/staging.h"

namespace crashlab::estimation {

void SimFitOptions::Check() const {
  internal::CheckField(starts >= 1, "starts", starts, "at least 1");
  internal::CheckField(initial_window_s > 0.0, "initial_window_s", initial_window_s,
                       "a time > 0 s");
  internal::CheckPositionSigma("position_sigma_m", position_sigma_m, "");
  internal::CheckField(noise_floor_m >= 0.0 && noise_floor_m <= kMaxPositionSigmaM, "noise_floor_m",
                       noise_floor_m, "a noise floor from 0 to 1 m");
  internal::CheckField(post_contact_window_s >= 0.0, "post_contact_window_s", post_contact_window_s,
                       "a time >= 0 s");
  internal::CheckField(exposure_s >= 0.0 && exposure_s <= 1.0, "exposure_s", exposure_s,
                       "an exposure from 0 to 1 s");
  internal::CheckField(max_iterations >= 1, "max_iterations", max_iterations, "at least 1");
  internal::CheckField(jobs >= 0 && jobs <= 256, "jobs", jobs, "0 (one per core) to 256");
  internal::CheckField(relative_step > 0.0 && relative_step < 0.1, "relative_step", relative_step,
                       "a relative step in (0, 0.1)");
}

namespace internal {
namespace {

const SimFitOptions& Checked(const SimFitOptions& options) {
  options.Check();
  return options;
}

}  // namespace

SimulationFit::SimulationFit(const core::Scenario& scenario,
                             const std::vector<VehicleTrack>& tracks, const std::string& source,
                             const SimFitOptions& options)
    : scenario_(scenario),
      tracks_(tracks),
      source_(source),
      options_(Checked(options)),
      layout_(scenario.vehicles.size(), options.start_speed == StartSpeedModel::kCruising,
              options.fit_floor_friction, options.fit_restitution),
      z_(TwoSidedZ(0.95)),
      rng_(options.seed, core::RandomStream::kMonteCarlo) {
  // Progress: the stage-1 solves, a scan and a profile (two solves per
  // offset) per fitted scalar, the stage-2 starts, and the Cramer-Rao bounds.
  const int scalar_count = static_cast<int>(layout_.scalars().size());
  const int stage1_solves = layout_.cruising() ? 1 : 3;
  total_steps_ =
      stage1_solves + scalar_count * (1 + 16) + options_.starts + (scalar_count > 0 ? 1 : 0);
}

SimFitResult SimulationFit::Run() {
  MatchTracks();
  std::vector<VehicleStart> starts = GuessStarts();
  if (layout_.cruising()) GuessSupplies(&starts);
  base_ = scenario_;
  base_.duration_s = (t1_ - t0_) + 2.0 / scenario_.physics_rate_hz;
  seed_ = layout_.Blocks(starts, scenario_);

  FitBeforeContact();
  KeepPostContactWindow();
  ScanScalars();
  SolveFromStarts();

  ProfileScalars();
  result_.rms_residual_m = options_.position_sigma_m *
                           std::sqrt(2.0 * best_cost_ / (2.0 * static_cast<double>(obs_.size())));
  correlation_ = CorrelationFactor(best_);
  result_.residual_correlation_factor = correlation_;
  if (!layout_.scalars().empty()) CramerRaoBounds();
  WholeTrackResidual();
  AssembleResult();
  result_.simulations = simulations_;
  return std::move(result_);
}

void SimulationFit::MatchTracks() {
  const std::size_t n = scenario_.vehicles.size();
  track_of_.assign(n, nullptr);
  for (const VehicleTrack& t : tracks_) {
    bool found = false;
    for (std::size_t v = 0; v < n; ++v) {
      if (scenario_.vehicles[v].name == t.name) {
        track_of_[v] = &t;
        found = true;
      }
    }
    if (!found) {
      throw core::InputError(source_, t.points.empty() ? 0 : t.points.front().line, "vehicle",
                             "track of '" + t.name + "', which the scenario does not name");
    }
  }
  t0_ = 1e300;
  t1_ = -1e300;
  for (std::size_t v = 0; v < n; ++v) {
    if (track_of_[v] == nullptr || track_of_[v]->points.size() < 3) {
      throw core::InputError(
          source_, 0, "vehicle",
          "no track (or fewer than 3 points) for vehicle '" + scenario_.vehicles[v].name + "'");
    }
    for (const TrackPoint& p : track_of_[v]->points) CheckTrackPoint(p, source_);
    t0_ = std::min(t0_, track_of_[v]->points.front().t_s);
    t1_ = std::max(t1_, track_of_[v]->points.back().t_s);
  }
  result_.t0_s = t0_;
  for (std::size_t v = 0; v < n; ++v) {
    for (const TrackPoint& p : track_of_[v]->points) {
      obs_.push_back({static_cast<int>(v), p.t_s - t0_, p.x_m, p.y_m,
                      p.sigma_m > 0.0 ? p.sigma_m : options_.position_sigma_m});
    }
  }
  result_.observations = static_cast<int>(obs_.size());
  rows_have_sigma_ = std::all_of(tracks_.begin(), tracks_.end(), [](const VehicleTrack& t) {
    return std::all_of(t.points.begin(), t.points.end(),
                       [](const TrackPoint& p) { return p.sigma_m > 0.0; });
  });
}

std::vector<VehicleStart> SimulationFit::GuessStarts() const {
  std::vector<VehicleStart> starts;
  for (std::size_t v = 0; v < layout_.vehicles(); ++v) {
    // A constant-acceleration fit where the window allows, evaluated at t0:
    // the motors take a robot from its start speed to its cruising speed
    // within a tenth of a second, so a straight-line fit would report the
    // cruising speed.
    const std::vector<TrackPoint>& points = track_of_[v]->points;
    std::vector<TrackPoint> window;
    for (const TrackPoint& p : points) {
      if (p.t_s - points.front().t_s <= options_.initial_window_s &&
          (!options_.guess_before_s || p.t_s < *options_.guess_before_s)) {
        window.push_back(p);
      }
    }
    VehicleStart start;
    bool heading_defined = true;
    if (window.size() == 2) {
      // Seen twice before the impact: the line through both points.
      const double dt = window[1].t_s - window[0].t_s;
      const double vx = (window[1].x_m - window[0].x_m) / dt;
      const double vy = (window[1].y_m - window[0].y_m) / dt;
      start = {window[0].x_m + vx * (t0_ - window[0].t_s),
               window[0].y_m + vy * (t0_ - window[0].t_s), std::atan2(vy, vx), std::hypot(vx, vy)};
    } else {
      if (window.size() < 3) window.assign(points.begin(), points.begin() + 3);
      MotionFitOptions fo;
      fo.noise_sigma_m = options_.position_sigma_m;
      const MotionFitResult fit = FitMotion(window, source_, fo);
      const MotionState s = StateAt(
          fit.constant_acceleration.fitted ? fit.constant_acceleration : fit.constant_velocity, t0_,
          fo);
      start = {s.x_m.value, s.y_m.value, std::atan2(s.vy_mps.value, s.vx_mps.value),
               s.speed_mps.value};
      heading_defined = s.heading_defined;
    }
    // A vehicle at rest has no direction of travel: keep the scenario's heading.
    const core::StartState& st = scenario_.vehicles[v].start;
    if (!heading_defined) start.heading_rad = st.heading_rad;
    if (options_.guess_from_scenario) start = {st.x_m, st.y_m, st.heading_rad, st.speed_mps};
    starts.push_back(start);
  }
  return starts;
}

void SimulationFit::GuessSupplies(std::vector<VehicleStart>* starts) const {
  // The scenario's motor voltage scaled by the observed over the nominal
  // cruising speed.
  for (std::size_t v = 0; v < layout_.vehicles(); ++v) {
    VehicleStart& g = (*starts)[v];
    core::Scenario probe = scenario_;
    probe.duration_s = 2.0 / scenario_.physics_rate_hz;
    probe.vehicles[v].start = {g.x_m, g.y_m, g.heading_rad, 0.0, true};
    const sim::SimResult r = sim::Simulate(probe);
    const auto& s0 = r.trajectory[v];
    const double nominal = std::hypot(s0.vx_mps, s0.vy_mps);
    const double supply = scenario_.vehicles[v].motor.supply_v;
    g.drive = nominal > 1e-3 ? supply * std::clamp(g.drive / nominal, 0.3, 3.0) : supply;
  }
}

std::vector<double> SimulationFit::ResidualsAt(const core::Scenario& settings,
                                               const std::vector<Observation>& observations,
                                               const ParameterBlocks& params) {
  return internal::ResidualsAt(settings, observations, layout_, params, &simulations_,
                               options_.exposure_s);
}

void SimulationFit::Step(int count) {
  const std::lock_guard<std::mutex> lock(progress_mutex_);
  steps_done_ = std::min(total_steps_, steps_done_ + count);
  if (options_.progress) options_.progress(steps_done_, total_steps_);
}

}  // namespace internal

SimFitResult FitBySimulation(const core::Scenario& scenario,
                             const std::vector<VehicleTrack>& tracks, const std::string& source,
                             const SimFitOptions& options) {
  // `pwm: auto` is solved once, at the scenario's start speeds: the PWM is
  // the robot's, not something to move with each trial start speed.
  core::Scenario staged = scenario;
  sim::ResolveStaging(&staged);
  return internal::SimulationFit(staged, tracks, source, options).Run();
}

}  // namespace crashlab::estimation
