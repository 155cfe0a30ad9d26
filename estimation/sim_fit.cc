#include "estimation/sim_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/random.h"
#include "core/trajectory.h"
#include "estimation/ceres_setup.h"
#include "estimation/check.h"
#include "sim/simulation.h"

namespace crashlab::estimation {
namespace {

constexpr int kVehicleParams = 4;  // x, y, heading, speed

struct Observation {
  int vehicle;
  double tau_s;  // since the first observation
  double x_m, y_m, sigma_m;
};

// The simulated trajectory at the observations, as whitened residuals.
class SimResidual {
 public:
  SimResidual(const core::Scenario& base, std::vector<Observation> obs, bool cruising,
              bool friction, bool restitution, int* counter, double exposure_s)
      : base_(base),
        obs_(std::move(obs)),
        cruising_(cruising),
        friction_(friction),
        restitution_(restitution),
        counter_(counter),
        exposure_s_(exposure_s) {
    base_.output_rate_hz = base_.physics_rate_hz;  // every step, for interpolation
  }

  int NumResiduals() const { return 2 * static_cast<int>(obs_.size()); }

  core::Scenario ScenarioFor(double const* const* p) const {
    core::Scenario sc = base_;
    for (std::size_t v = 0; v < sc.vehicles.size(); ++v) {
      core::StartState& s = sc.vehicles[v].start;
      s.x_m = p[v][0];
      s.y_m = p[v][1];
      s.heading_rad = p[v][2];
      if (cruising_) {
        s.cruising = true;
        sc.vehicles[v].motor.supply_v = std::max(0.1, p[v][3]);
      } else {
        s.cruising = false;
        s.speed_mps = p[v][3];
      }
    }
    int k = static_cast<int>(sc.vehicles.size());
    if (friction_) sc.floor_friction = std::clamp(p[k++][0], 0.0, 2.0);
    if (restitution_) sc.collision_restitution = std::clamp(p[k++][0], 0.0, 1.0);
    return sc;
  }

  bool operator()(double const* const* p, double* residuals) const {
    const core::Scenario sc = ScenarioFor(p);
    sim::SimResult r;
    try {
      r = sim::Simulate(sc);
    } catch (...) {
      return false;
    }
    ++*counter_;
    const std::size_t n = sc.vehicles.size();
    const double rate = sc.physics_rate_hz;
    auto at = [&](double tau_s, int vehicle) {
      const core::Pose pose =
          core::PoseAt(r.trajectory, static_cast<int>(n), vehicle, 1.0 / rate, tau_s);
      return std::pair{pose.x, pose.y};
    };
    // A motion-blurred frame shows the average position over its exposure
    // (centred on the frame's time), as the renderer integrates it and a
    // camera films it.
    const int subs = exposure_s_ > 0.0 ? std::max(2, static_cast<int>(exposure_s_ * rate) + 1) : 1;
    for (std::size_t i = 0; i < obs_.size(); ++i) {
      const Observation& o = obs_[i];
      double x = 0.0, y = 0.0;
      for (int k = 0; k < subs; ++k) {
        const double tau = subs == 1 ? o.tau_s : o.tau_s + exposure_s_ * ((k + 0.5) / subs - 0.5);
        const auto [px, py] = at(tau, o.vehicle);
        x += px / subs;
        y += py / subs;
      }
      residuals[2 * i] = (x - o.x_m) / o.sigma_m;
      residuals[2 * i + 1] = (y - o.y_m) / o.sigma_m;
    }
    return true;
  }

 private:
  core::Scenario base_;
  std::vector<Observation> obs_;
  bool cruising_, friction_, restitution_;
  int* counter_;
  double exposure_s_;
};

}  // namespace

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
  internal::CheckField(relative_step > 0.0 && relative_step < 0.1, "relative_step", relative_step,
                       "a relative step in (0, 0.1)");
}

SimFitResult FitBySimulation(const core::Scenario& scenario,
                             const std::vector<VehicleTrack>& tracks, const std::string& source,
                             const SimFitOptions& options) {
  options.Check();
  const std::size_t n = scenario.vehicles.size();

  // Match tracks to vehicles by name.
  std::vector<const VehicleTrack*> track_of(n, nullptr);
  for (const VehicleTrack& t : tracks) {
    bool found = false;
    for (std::size_t v = 0; v < n; ++v) {
      if (scenario.vehicles[v].name == t.name) {
        track_of[v] = &t;
        found = true;
      }
    }
    if (!found) {
      throw core::InputError(source, t.points.empty() ? 0 : t.points.front().line, "vehicle",
                             "track of '" + t.name + "', which the scenario does not name");
    }
  }
  double t0 = 1e300, t1 = -1e300;
  for (std::size_t v = 0; v < n; ++v) {
    if (track_of[v] == nullptr || track_of[v]->points.size() < 3) {
      throw core::InputError(
          source, 0, "vehicle",
          "no track (or fewer than 3 points) for vehicle '" + scenario.vehicles[v].name + "'");
    }
    for (const TrackPoint& p : track_of[v]->points) internal::CheckTrackPoint(p, source);
    t0 = std::min(t0, track_of[v]->points.front().t_s);
    t1 = std::max(t1, track_of[v]->points.back().t_s);
  }

  SimFitResult result;
  result.t0_s = t0;
  std::vector<Observation> obs;
  for (std::size_t v = 0; v < n; ++v) {
    for (const TrackPoint& p : track_of[v]->points) {
      obs.push_back({static_cast<int>(v), p.t_s - t0, p.x_m, p.y_m,
                     p.sigma_m > 0.0 ? p.sigma_m : options.position_sigma_m});
    }
  }
  result.observations = static_cast<int>(obs.size());

  // Initial guess: a constant-velocity fit of each track's opening window,
  // evaluated at t0.
  std::vector<std::array<double, kVehicleParams>> guess(n);
  for (std::size_t v = 0; v < n; ++v) {
    std::vector<TrackPoint> window;
    for (const TrackPoint& p : track_of[v]->points) {
      if (p.t_s - track_of[v]->points.front().t_s <= options.initial_window_s) window.push_back(p);
    }
    if (window.size() < 3)
      window.assign(track_of[v]->points.begin(), track_of[v]->points.begin() + 3);
    MotionFitOptions fo;
    fo.noise_sigma_m = options.position_sigma_m;
    // Constant acceleration where the window allows: the motors take a robot
    // from its start speed to its cruising speed within a tenth of a second,
    // so a straight-line fit would report the cruising speed.
    const MotionFitResult fit = FitMotion(window, source, fo);
    const MotionState s = StateAt(
        fit.constant_acceleration.fitted ? fit.constant_acceleration : fit.constant_velocity, t0,
        fo);
    guess[v] = {s.x_m.value, s.y_m.value, std::atan2(s.vy_mps.value, s.vx_mps.value),
                s.speed_mps.value};
    // A vehicle at rest has no direction of travel: keep the scenario's heading.
    if (!s.heading_defined) guess[v][2] = scenario.vehicles[v].start.heading_rad;
    if (options.guess_from_scenario) {
      const core::StartState& st = scenario.vehicles[v].start;
      guess[v] = {st.x_m, st.y_m, st.heading_rad, st.speed_mps};
    }
  }

  const bool cruising = options.start_speed == StartSpeedModel::kCruising;
  if (cruising) {
    // The fourth parameter is the motor voltage, guessed from the scenario's
    // motor scaled by the observed over the nominal cruising speed.
    for (std::size_t v = 0; v < n; ++v) {
      core::Scenario probe = scenario;
      probe.duration_s = 2.0 / scenario.physics_rate_hz;
      probe.vehicles[v].start = {guess[v][0], guess[v][1], guess[v][2], 0.0, true};
      const sim::SimResult r = sim::Simulate(probe);
      const auto& s0 = r.trajectory[v];
      const double nominal = std::hypot(s0.vx_mps, s0.vy_mps);
      const double supply = scenario.vehicles[v].motor.supply_v;
      guess[v][3] = nominal > 1e-3 ? supply * std::clamp(guess[v][3] / nominal, 0.3, 3.0) : supply;
    }
  }
  core::Scenario base = scenario;
  base.duration_s = (t1 - t0) + 2.0 / scenario.physics_rate_hz;
  // One simulation of `params` against `observations` (with `settings`' duration and
  // the rest): the whitened residuals, empty if the simulation failed.
  auto residuals_at = [&](const core::Scenario& settings,
                          const std::vector<Observation>& observations,
                          const std::vector<std::vector<double>>& params) {
    SimResidual residual(settings, observations, cruising, options.fit_floor_friction,
                         options.fit_restitution, &result.simulations, options.exposure_s);
    std::vector<double> r(residual.NumResiduals());
    std::vector<const double*> ptrs;
    for (const auto& b : params) ptrs.push_back(b.data());
    if (!residual(ptrs.data(), r.data())) r.clear();
    return r;
  };
  core::Rng rng(options.seed, core::RandomStream::kMonteCarlo);
  const double z = TwoSidedZ(0.95);
  // Progress: the stage-1 solves, a scan and a profile (two solves per
  // offset) per fitted scalar, and the stage-2 starts.
  const int scalar_count = (options.fit_floor_friction ? 1 : 0) + (options.fit_restitution ? 1 : 0);
  const int stage1_solves = cruising ? 1 : 3;
  const int total_steps =
      stage1_solves + scalar_count * (1 + 16) + options.starts + (scalar_count > 0 ? 1 : 0);
  int steps_done = 0;
  auto step = [&](int count = 1) {
    steps_done = std::min(total_steps, steps_done + count);
    if (options.progress) options.progress(steps_done, total_steps);
  };

  // One Levenberg-Marquardt solve from `params` (updated in place) against
  // `observations`; returns Ceres' final cost. The problem is kept for the
  // covariance of the best solution.
  struct Solve {
    std::unique_ptr<ceres::Problem> problem;
    std::vector<double*> blocks;
    SimResidual* functor = nullptr;
    ceres::Solver::Summary summary;
  };
  auto solve = [&](const std::vector<Observation>& observations,
                   std::vector<std::vector<double>>& params, double duration_s,
                   int fixed_block = -1) {
    Solve out;
    core::Scenario sc = base;
    sc.duration_s = duration_s;
    out.functor = new SimResidual(sc, observations, cruising, options.fit_floor_friction,
                                  options.fit_restitution, &result.simulations, options.exposure_s);
    ceres::NumericDiffOptions nd;
    nd.relative_step_size = options.relative_step;
    auto* cost = new ceres::DynamicNumericDiffCostFunction<SimResidual, ceres::CENTRAL>(
        out.functor, ceres::TAKE_OWNERSHIP, nd);
    for (auto& p : params) cost->AddParameterBlock(static_cast<int>(p.size()));
    cost->SetNumResiduals(out.functor->NumResiduals());
    out.problem = std::make_unique<ceres::Problem>();
    for (auto& p : params) out.blocks.push_back(p.data());
    out.problem->AddResidualBlock(cost, nullptr, out.blocks);
    if (fixed_block >= 0) out.problem->SetParameterBlockConstant(out.blocks[fixed_block]);
    std::size_t k = n;
    if (options.fit_floor_friction) {
      out.problem->SetParameterLowerBound(out.blocks[k], 0, 0.0);
      out.problem->SetParameterUpperBound(out.blocks[k++], 0, 2.0);
    }
    if (options.fit_restitution) {
      out.problem->SetParameterLowerBound(out.blocks[k], 0, 0.0);
      out.problem->SetParameterUpperBound(out.blocks[k++], 0, 1.0);
    }
    ceres::Solve(internal::SolverOptions(options.max_iterations), out.problem.get(), &out.summary);
    return out;
  };

  // Stage 1, before any contact is possible (the tracks' centres farther apart
  // than the vehicles' half-diagonals): the motion is smooth there, and the
  // start speed, which the motors forget within a tenth of a second, is found
  // without the impact's rough cost landscape. Several start speeds, since a
  // straight-line guess reports the cruising speed.
  double t_contact = t1;
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const double reach =
          0.5 * std::hypot(scenario.vehicles[a].length_m, scenario.vehicles[a].width_m) +
          0.5 * std::hypot(scenario.vehicles[b].length_m, scenario.vehicles[b].width_m) + 0.02;
      for (const TrackPoint& p : track_of[a]->points) {
        for (const TrackPoint& q : track_of[b]->points) {
          if (std::abs(p.t_s - q.t_s) < 1e-6 && std::hypot(p.x_m - q.x_m, p.y_m - q.y_m) < reach) {
            t_contact = std::min(t_contact, p.t_s);
          }
        }
      }
    }
  }
  std::vector<Observation> early;
  for (const Observation& o : obs) {
    if (o.tau_s + t0 < t_contact) early.push_back(o);
  }
  std::vector<std::vector<double>> seed_params;
  for (std::size_t v = 0; v < n; ++v) seed_params.emplace_back(guess[v].begin(), guess[v].end());
  if (options.fit_floor_friction) seed_params.push_back({scenario.floor_friction});
  if (options.fit_restitution) seed_params.push_back({scenario.collision_restitution});
  if (early.size() >= 6 * n) {
    double best_early = 1e300;
    std::vector<std::vector<double>> best = seed_params;
    const std::vector<double> factors =
        cruising ? std::vector<double>{1.0} : std::vector<double>{1.0, 0.75, 0.5};
    for (double factor : factors) {
      auto p = seed_params;
      for (std::size_t v = 0; v < n; ++v) p[v][3] *= factor;
      const Solve s = solve(early, p, (t_contact - t0) + 2.0 / scenario.physics_rate_hz);
      step();
      if (s.summary.final_cost < best_early) {
        best_early = s.summary.final_cost;
        best = p;
      }
    }
    seed_params = best;
  } else {
    result.warnings.push_back("contact may begin almost at once: no pre-contact stage");
    step(stage1_solves);
  }
  const std::vector<std::vector<double>> stage1_params = seed_params;

  // From here on only the observations up to post_contact_window_s after the
  // first possible contact (see SimFitOptions): later, in a sliding contact
  // pushed by the motors, the simulation depends chaotically on everything.
  const std::vector<Observation> all_obs = obs;
  const double whole_duration_s = base.duration_s;
  if (options.post_contact_window_s > 0.0 && t_contact < t1) {
    // The impact as the stage-1 solution simulates it (the tracks' first
    // possible contact comes earlier: the centres are within the sum of the
    // half-diagonals well before a nose meets a side).
    double t_impact = t_contact;
    {
      SimResidual probe(base, {}, cruising, options.fit_floor_friction, options.fit_restitution,
                        &result.simulations, options.exposure_s);
      std::vector<const double*> ptrs;
      for (const auto& b : stage1_params) ptrs.push_back(b.data());
      try {
        const sim::SimResult r = sim::Simulate(probe.ScenarioFor(ptrs.data()));
        if (!r.collisions.empty()) t_impact = std::max(t_contact, t0 + r.collisions.front().t_s);
      } catch (const std::exception&) {
      }
    }
    const double t_end = t_impact + options.post_contact_window_s;
    std::erase_if(obs, [&](const Observation& o) { return o.tau_s + t0 > t_end; });
    base.duration_s = std::min(base.duration_s, (t_end - t0) + 2.0 / scenario.physics_rate_hz);
  }
  result.observations = static_cast<int>(obs.size());

  // Friction and restitution show only in the few frames after the impact,
  // and the cost is rough in them at the solver's step: scan each over its
  // range with the stage-1 starts held (one simulation a point; before any
  // post-impact frame has pulled the starts), take the parabola through the
  // best three, and start stage 2 from there.
  {
    std::size_t k = n;
    std::vector<std::pair<std::size_t, double>> scalars;  // block, upper bound
    if (options.fit_floor_friction) scalars.emplace_back(k++, 2.0);
    if (options.fit_restitution) scalars.emplace_back(k++, 1.0);
    for (const auto& [block, upper] : scalars) {
      auto cost_at = [&](double value) {
        auto p = seed_params;
        p[block][0] = value;
        const std::vector<double> r = residuals_at(base, obs, p);
        if (r.empty()) return 1e300;
        double c = 0.0;
        for (double x : r) c += 0.5 * x * x;
        return c;
      };
      constexpr int kGrid = 20;
      std::vector<double> values, costs;
      for (int i = 0; i <= kGrid; ++i) {
        values.push_back(upper * i / kGrid);
        costs.push_back(cost_at(values.back()));
      }
      const int best =
          static_cast<int>(std::min_element(costs.begin(), costs.end()) - costs.begin());
      const int c = std::clamp(best, 1, kGrid - 1);
      const double h = upper / kGrid;
      const double curvature = (costs[c + 1] - 2 * costs[c] + costs[c - 1]) / (h * h);  // of cost
      double value = values[best];
      if (curvature > 0.0) {
        value = std::clamp(values[c] - 0.5 * h * (costs[c + 1] - costs[c - 1]) /
                                           (costs[c + 1] - 2 * costs[c] + costs[c - 1]),
                           0.0, upper);
      }
      seed_params[block][0] = value;
      step();
    }
  }

  // Stage 2: every observation, from the stage-1 result and perturbations of it.
  double best_cost = 1e300;
  Solve best_solve;
  std::vector<std::vector<double>> best_params;
  for (int start = 0; start < options.starts; ++start) {
    auto params = seed_params;
    if (start > 0) {  // perturbed starts: 5 mm, 2 degrees, 5 % of speed
      for (std::size_t v = 0; v < n; ++v) {
        params[v][0] += 0.005 * rng.Normal();
        params[v][1] += 0.005 * rng.Normal();
        params[v][2] += 2.0 * M_PI / 180.0 * rng.Normal();
        params[v][3] *= 1.0 + 0.05 * rng.Normal();
      }
    }
    Solve s = solve(obs, params, base.duration_s);
    step();
    const double rms =
        options.position_sigma_m * std::sqrt(2.0 * s.summary.final_cost / (2.0 * obs.size()));
    result.start_rms_m.push_back(rms);
    if (s.summary.final_cost < best_cost) {
      best_cost = s.summary.final_cost;
      best_params = params;
      result.best_start = start;
      result.rms_residual_m = rms;
      result.termination = s.summary.BriefReport();
      best_solve = std::move(s);
    }
  }
  // The noise: the rows' own sigma_m where every row has one, else estimated
  // from the residuals (the reduced chi-square of the best solution, whose
  // cost is in units of the assumed position_sigma_m).
  std::size_t nparams = 0;
  for (const auto& p : best_params) nparams += p.size();
  const int dof = 2 * static_cast<int>(obs.size()) - static_cast<int>(nparams);
  const bool rows_have_sigma = std::all_of(tracks.begin(), tracks.end(), [](const VehicleTrack& t) {
    return std::all_of(t.points.begin(), t.points.end(),
                       [](const TrackPoint& p) { return p.sigma_m > 0.0; });
  });
  // Residuals of neighbouring frames are correlated (a tracker's error
  // drifts; the simulation's contact roughness spans frames): the chi-square
  // of n correlated residuals carries the information of fewer. For lag-one
  // correlation rho, as an AR(1) process, n (1 - rho) / (1 + rho) of them.
  auto correlation_factor = [&](const std::vector<std::vector<double>>& params) {
    const std::vector<double> r = residuals_at(base, obs, params);
    if (r.empty()) return 1.0;
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i + 1 < obs.size(); ++i) {
      if (obs[i + 1].vehicle != obs[i].vehicle) continue;
      for (std::size_t a = 0; a < 2; ++a) {
        num += r[2 * i + a] * r[2 * i + 2 + a];
        den += r[2 * i + a] * r[2 * i + a];
      }
    }
    const double rho = den > 0.0 ? std::clamp(num / den, 0.0, 0.95) : 0.0;
    return (1.0 + rho) / (1.0 - rho);
  };
  double correlation = 1.0;  // set once the best solution is final
  auto chi2_scale = [&] {    // chi-square of a cost: 2 cost / chi2_scale()
    const double reduced = dof > 0 ? 2.0 * best_cost / dof : 1.0;
    const double floor = std::pow(options.noise_floor_m / options.position_sigma_m, 2);
    return correlation *
           (rows_have_sigma ? std::max(1.0, reduced) : std::max({reduced, floor, 1e-12}));
  };

  // Intervals for friction and restitution from the profile of the cost:
  // each held at offsets from its best value while everything else is
  // refitted. The cost in them is rough and has several valleys (a change of
  // the impact can be traded for sub-millimetre shifts of the starts, which
  // move the first contact by a physics step), so each point is refitted
  // from two seeds (the best solution, and the starts fitted before any
  // contact) and the lower cost kept; a point that beats the best solution
  // becomes it. The curvature at the best value alone (the Jacobian's view)
  // would be far too optimistic.
  struct Profile {
    std::vector<std::pair<double, double>> points;  // value, cost
  };
  std::vector<Profile> profiles;
  std::vector<double> scalar_upper;
  {
    std::size_t k = n;
    std::vector<std::pair<std::size_t, double>> scalars;
    if (options.fit_floor_friction) scalars.emplace_back(k++, 2.0);
    if (options.fit_restitution) scalars.emplace_back(k++, 1.0);
    for (const auto& [block, upper] : scalars) {
      Profile profile;
      const double centre = best_params[block][0];
      profile.points.emplace_back(centre, best_cost);
      for (double offset : {-0.3, -0.2, -0.1, -0.05, 0.05, 0.1, 0.2, 0.3}) {
        const double value = std::clamp(centre + offset, 0.0, upper);
        if (std::any_of(profile.points.begin(), profile.points.end(),
                        [&](const auto& q) { return std::abs(q.first - value) < 1e-9; })) {
          step(2);
          continue;  // the centre, or an offset clamped to the same end of the range
        }
        double lowest = 1e300;
        std::vector<std::vector<double>> lowest_params;
        for (const std::vector<std::vector<double>>* seed :
             {&std::as_const(best_params), &stage1_params}) {
          auto params = *seed;
          for (std::size_t b = n; b < params.size(); ++b) params[b][0] = best_params[b][0];
          params[block][0] = value;
          const double c =
              solve(obs, params, base.duration_s, static_cast<int>(block)).summary.final_cost;
          step();
          if (c < lowest) {
            lowest = c;
            lowest_params = params;
          }
        }
        profile.points.emplace_back(value, lowest);
        if (lowest < best_cost) {  // a deeper valley: the best solution moves there
          best_cost = lowest;
          best_params = lowest_params;
          result.warnings.push_back(
              "the profile found a better solution than the fit (" +
              std::string(block == n && options.fit_floor_friction ? "friction" : "restitution") +
              " " + std::to_string(value) + ")");
        }
      }
      profiles.push_back(profile);
      scalar_upper.push_back(upper);
    }
  }
  result.rms_residual_m = options.position_sigma_m *
                          std::sqrt(2.0 * best_cost / (2.0 * static_cast<double>(obs.size())));
  correlation = correlation_factor(best_params);
  result.residual_correlation_factor = correlation;

  // Cramer-Rao bounds for the scanned scalars (SimFitResult): the Fisher
  // matrix of every parameter from central secants at the best solution.
  // Steps: 0.5 mm, 0.1 degree, 1 % of a speed or voltage, 0.05 of a friction
  // or restitution (one-sided at the end of its range).
  if (options.fit_floor_friction || options.fit_restitution) {
    struct Column {
      std::size_t block, index;
      double step, lower, upper;
    };
    std::vector<Column> columns;
    for (std::size_t v = 0; v < n; ++v) {
      columns.push_back({v, 0, 5e-4, -1e300, 1e300});
      columns.push_back({v, 1, 5e-4, -1e300, 1e300});
      columns.push_back({v, 2, 0.1 * M_PI / 180.0, -1e300, 1e300});
      columns.push_back({v, 3, std::max(1e-3, 0.01 * std::abs(best_params[v][3])), -1e300, 1e300});
    }
    std::size_t k = n;
    std::optional<std::size_t> friction_column, restitution_column;
    if (options.fit_floor_friction) {
      friction_column = columns.size();
      columns.push_back({k++, 0, 0.05, 0.0, 2.0});
    }
    if (options.fit_restitution) {
      restitution_column = columns.size();
      columns.push_back({k++, 0, 0.05, 0.0, 1.0});
    }
    Eigen::MatrixXd jacobian(2 * static_cast<Eigen::Index>(obs.size()),
                             static_cast<Eigen::Index>(columns.size()));
    bool ok = true;
    for (std::size_t c = 0; c < columns.size() && ok; ++c) {
      const Column& col = columns[c];
      const double x = best_params[col.block][col.index];
      const double lo = std::max(col.lower, x - col.step), hi = std::min(col.upper, x + col.step);
      auto a = best_params, b = best_params;
      a[col.block][col.index] = lo;
      b[col.block][col.index] = hi;
      const std::vector<double> ra = residuals_at(base, obs, a), rb = residuals_at(base, obs, b);
      ok = !ra.empty() && !rb.empty() && hi > lo;
      for (std::size_t i = 0; ok && i < ra.size(); ++i) {
        jacobian(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) =
            (rb[i] - ra[i]) / (hi - lo);
      }
    }
    if (ok) {
      // Residuals are in units of position_sigma_m: the noise's variance in
      // those units is chi2_scale().
      const Eigen::MatrixXd fisher = jacobian.transpose() * jacobian / chi2_scale();
      // Scaled to unit diagonal for conditioning. Where the matrix is
      // singular (a parameter the tracks do not tell apart from others), a
      // scalar with a share in its null space has no finite bound.
      const Eigen::VectorXd d = fisher.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
      const Eigen::MatrixXd scaled = d.asDiagonal() * fisher * d.asDiagonal();
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeFullV);
      const Eigen::VectorXd sv = svd.singularValues();
      const double tolerance = 1e-9 * sv(0);
      auto bound = [&](std::optional<std::size_t> c) -> std::optional<double> {
        if (!c) return std::nullopt;
        const Eigen::Index i = static_cast<Eigen::Index>(*c);
        double var = 0.0;
        for (Eigen::Index j = 0; j < sv.size(); ++j) {
          const double v = svd.matrixV()(i, j);
          if (sv(j) > tolerance) {
            var += v * v / sv(j);
          } else if (std::abs(v) > 1e-6) {
            return std::numeric_limits<double>::infinity();
          }
        }
        return std::sqrt(var) * d(i);
      };
      result.floor_friction_sigma_bound = bound(friction_column);
      result.restitution_sigma_bound = bound(restitution_column);
    }
    step();
  }
  {
    core::Scenario whole = base;
    whole.duration_s = whole_duration_s;
    const std::vector<double> r = residuals_at(whole, all_obs, best_params);
    double ss = 0.0;
    for (double x : r) ss += x * x;
    if (!r.empty()) {
      result.rms_residual_whole_m =
          options.position_sigma_m * std::sqrt(ss / static_cast<double>(r.size()));
    }
  }

  // The blocks of best_solve point into the `params` of its start, which went
  // out of scope: point them at best_params (same values) for the covariance.
  std::vector<double*> blocks;
  for (auto& p : best_params) blocks.push_back(p.data());
  {
    // Rebuild the problem at the best solution for the covariance.
    Solve s;
    core::Scenario sc = base;
    s.functor = new SimResidual(sc, obs, cruising, options.fit_floor_friction,
                                options.fit_restitution, &result.simulations, options.exposure_s);
    // A secant ten times wider than the solver's: the covariance needs the
    // slope of the cost valley, not of its step-to-step roughness.
    ceres::NumericDiffOptions nd;
    nd.relative_step_size = 10.0 * options.relative_step;
    auto* cost = new ceres::DynamicNumericDiffCostFunction<SimResidual, ceres::CENTRAL>(
        s.functor, ceres::TAKE_OWNERSHIP, nd);
    for (auto& p : best_params) cost->AddParameterBlock(static_cast<int>(p.size()));
    cost->SetNumResiduals(s.functor->NumResiduals());
    ceres::Problem problem;
    // Memoized: ComputeCovariance's check of the Jacobian and Ceres' own
    // evaluation share one set of simulations.
    problem.AddResidualBlock(new internal::MemoizedCostFunction(cost), nullptr, blocks);

    ceres::Covariance covariance(internal::CovarianceOptions(/*pseudo_inverse=*/true));
    std::vector<std::pair<const double*, const double*>> pairs;
    for (double* b : blocks) pairs.emplace_back(b, b);
    const double reduced_chi2 = dof > 0 ? 2.0 * best_cost / dof : 1.0;
    const double scale = std::sqrt(chi2_scale());
    const internal::CovarianceOutcome outcome =
        internal::ComputeCovariance(pairs, &problem, &covariance);
    const bool have_cov = outcome == internal::CovarianceOutcome::kComputed;
    result.fitted = s.functor->ScenarioFor(blocks.data());
    result.fitted.duration_s = scenario.duration_s;
    result.vehicles.clear();
    for (std::size_t v = 0; v < n; ++v) {
      double cov[kVehicleParams * kVehicleParams] = {};
      const bool ok = have_cov && covariance.GetCovarianceBlock(blocks[v], blocks[v], cov);
      auto sigma = [&](int i) -> std::optional<double> {
        if (!ok || !(cov[i * kVehicleParams + i] >= 0.0)) return std::nullopt;
        return scale * std::sqrt(cov[i * kVehicleParams + i]);
      };
      SimFitVehicle fv;
      fv.name = scenario.vehicles[v].name;
      fv.x_m = MakeEstimate(best_params[v][0], sigma(0), z);
      fv.y_m = MakeEstimate(best_params[v][1], sigma(1), z);
      fv.heading_rad = MakeEstimate(std::remainder(best_params[v][2], 2 * M_PI), sigma(2), z);
      if (cruising) {
        // The start speed the fitted voltage gives, and its sigma through
        // d(speed)/d(voltage), both from the simulator.
        fv.supply_v = MakeEstimate(best_params[v][3], sigma(3), z);
        auto speed_at_start = [&](double supply_v) {
          core::Scenario probe = result.fitted;
          probe.duration_s = 2.0 / scenario.physics_rate_hz;
          probe.vehicles[v].motor.supply_v = supply_v;
          const core::TrajectorySample s0 = sim::Simulate(probe).trajectory[v];
          return std::hypot(s0.vx_mps, s0.vy_mps);
        };
        const double vs = best_params[v][3];
        const double speed = speed_at_start(vs);
        const double slope = (speed_at_start(vs * 1.01) - speed_at_start(vs * 0.99)) / (0.02 * vs);
        const auto sv = sigma(3);
        fv.speed_mps = MakeEstimate(
            speed, sv ? std::optional<double>(std::abs(slope) * *sv) : std::nullopt, z);
      } else {
        fv.speed_mps = MakeEstimate(best_params[v][3], sigma(3), z);
      }
      result.vehicles.push_back(fv);
    }
    std::size_t k = n;
    // Their intervals from the profiles (the Jacobian sees only roughness):
    // where the chi-square rises by 1 (1 sigma) and by 3.84 (95 %) above the
    // best, linearly between profile points; open where the profile stays
    // flat to the end of the scanned range.
    std::size_t scanned = 0;
    auto scanned_scalar = [&](std::size_t b, const char* what, std::optional<double> sigma_bound,
                              std::vector<std::pair<double, double>>* profile_out) {
      const Profile& profile = profiles[scanned];
      const double upper = scalar_upper[scanned++];
      const double best_value = best_params[b][0];
      std::vector<std::pair<double, double>> pts = profile.points;  // value, delta chi-square
      for (auto& [v, c] : pts) c = std::max(0.0, 2.0 * (c - best_cost) / chi2_scale());
      std::sort(pts.begin(), pts.end());
      *profile_out = pts;
      const auto centre = std::min_element(
          pts.begin(), pts.end(), [](const auto& p, const auto& q) { return p.second < q.second; });
      bool open = false;
      auto bound = [&](double threshold, int direction) {
        auto i = centre;
        for (;;) {
          auto next = direction > 0 ? i + 1 : (i == pts.begin() ? pts.end() : i - 1);
          if (next == pts.end()) {
            // Flat to the end of the profile: nothing is known beyond it.
            const bool at_limit = direction > 0 ? i->first >= upper : i->first <= 0.0;
            if (!at_limit) open = true;
            return direction > 0 ? upper : 0.0;
          }
          if (next->second > threshold) {
            // Linear in the square root of the chi-square rise: exact for a
            // parabola about the best value.
            const double r0 = std::sqrt(i->second), r1 = std::sqrt(next->second);
            const double f = (std::sqrt(threshold) - r0) / (r1 - r0);
            return i->first + std::clamp(f, 0.0, 1.0) * (next->first - i->first);
          }
          i = next;
        }
      };
      Estimate e;
      e.value = best_value;
      const double lo1 = bound(1.0, -1), hi1 = bound(1.0, +1);
      e.sigma = 0.5 * (hi1 - lo1);
      e.lower = bound(z * z, -1);
      e.upper = bound(z * z, +1);
      // Never narrower than the Fisher information allows: a profile over
      // the rough cost can rise faster than the tracks' information.
      bool little_information = false;
      if (sigma_bound) {
        e.sigma = std::max(*e.sigma, *sigma_bound);
        e.lower = std::min(e.lower, std::max(0.0, best_value - z * *sigma_bound));
        e.upper = std::max(e.upper, std::min(upper, best_value + z * *sigma_bound));
        little_information = z * *sigma_bound >= 0.5 * upper;
      }
      if (open || little_information) {
        result.warnings.push_back(
            std::string(what) + " is weakly determined by the tracks: " +
            (open ? "the fit is about as good to the end of the scanned range"
             : std::isinf(*sigma_bound)
                 ? std::string("they do not tell it apart from the other parameters")
                 : "they hold too little information on it (Cramer-Rao bound on its "
                   "sigma " +
                       std::to_string(*sigma_bound) + ")") +
            "; 95 % interval " + std::to_string(e.lower) + " to " + std::to_string(e.upper));
      }
      return e;
    };
    if (options.fit_floor_friction)
      result.floor_friction = scanned_scalar(
          k++, "floor friction", result.floor_friction_sigma_bound, &result.floor_friction_profile);
    if (options.fit_restitution) {
      result.restitution = scanned_scalar(k++, "restitution", result.restitution_sigma_bound,
                                          &result.restitution_profile);
      // What the fitted simulation's impact shows at the contact point (as
      // events.json reports it), with the parameter's interval.
      core::Scenario probe = result.fitted;
      probe.duration_s = base.duration_s;
      const sim::SimResult r = sim::Simulate(probe);
      if (!r.collisions.empty()) {
        const double shift = r.collisions.front().restitution - result.restitution->value;
        Estimate e = *result.restitution;
        e.value += shift;
        e.lower += shift;
        e.upper += shift;
        result.impact_restitution = e;
      }
    }
    if (outcome == internal::CovarianceOutcome::kNoFiniteJacobian) {
      result.warnings.push_back(
          "covariance not available: the Jacobian at the solution is not finite (or a "
          "simulation failed)");
    } else if (!have_cov) {
      result.warnings.push_back("covariance not available: a parameter is not observable");
    }
    if (reduced_chi2 > 4.0) {
      result.warnings.push_back("the fit is poor (reduced chi-square " +
                                std::to_string(reduced_chi2) +
                                "): the model or the noise level does not match the tracks");
    }
  }
  return result;
}

std::string SimFitJson(const SimFitResult& fit) {
  constexpr double kRadToDeg = 180.0 / M_PI;
  nlohmann::ordered_json j;
  auto est = [](const Estimate& e, double scale) {
    nlohmann::ordered_json o;
    o["value"] = e.value * scale;
    if (e.sigma) o["sigma"] = *e.sigma * scale;
    if (e.sigma) o["interval_95"] = {e.lower * scale, e.upper * scale};
    return o;
  };
  j["t0_s"] = fit.t0_s;
  for (const auto& v : fit.vehicles) {
    auto& o = j["vehicles"][v.name];
    o["x_m"] = est(v.x_m, 1.0);
    o["y_m"] = est(v.y_m, 1.0);
    o["heading_deg"] = est(v.heading_rad, kRadToDeg);
    o["speed_mps"] = est(v.speed_mps, 1.0);
    if (v.supply_v) o["supply_v"] = est(*v.supply_v, 1.0);
  }
  if (fit.restitution) j["restitution"] = est(*fit.restitution, 1.0);
  if (fit.impact_restitution) j["impact_restitution"] = est(*fit.impact_restitution, 1.0);
  if (fit.restitution_sigma_bound) j["restitution_sigma_bound"] = *fit.restitution_sigma_bound;
  auto profile = [](const std::vector<std::pair<double, double>>& pts) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& [value, rise] : pts) a.push_back({value, rise});
    return a;
  };
  if (!fit.restitution_profile.empty()) {
    j["restitution_profile"] = profile(fit.restitution_profile);
  }
  if (!fit.floor_friction_profile.empty()) {
    j["floor_friction_profile"] = profile(fit.floor_friction_profile);
  }
  if (fit.floor_friction) j["floor_friction"] = est(*fit.floor_friction, 1.0);
  if (fit.floor_friction_sigma_bound) {
    j["floor_friction_sigma_bound"] = *fit.floor_friction_sigma_bound;
  }
  j["rms_residual_m"] = fit.rms_residual_m;
  j["rms_residual_whole_m"] = fit.rms_residual_whole_m;
  j["residual_correlation_factor"] = fit.residual_correlation_factor;
  j["observations"] = fit.observations;
  j["simulations"] = fit.simulations;
  j["warnings"] = fit.warnings;
  return j.dump(2) + "\n";
}

}  // namespace crashlab::estimation
