// Simulation in the loop: the noise level, the profiles of friction and
// restitution, their Cramer-Rao bounds, the covariance of the starts, and the
// result.
#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/parallel.h"
#include "estimation/ceres_setup.h"
#include "estimation/sim_fit_stages.h"
#include "sim/drivetrain.h"
#include "sim/simulation.h"

namespace crashlab::estimation::internal {

double SimulationFit::ChiSquareScale() const {
  // The noise: the rows' own sigma_m where every row has one, else estimated
  // from the residuals (the reduced chi-square of the best solution, whose
  // cost is in units of the assumed position_sigma_m), never below the floor.
  const double reduced = dof_ > 0 ? 2.0 * best_cost_ / dof_ : 1.0;
  const double floor = std::pow(options_.noise_floor_m / options_.position_sigma_m, 2);
  return correlation_ *
         (rows_have_sigma_ ? std::max(1.0, reduced) : std::max({reduced, floor, 1e-12}));
}

double SimulationFit::CorrelationFactor(const ParameterBlocks& params) {
  // Residuals of neighbouring frames are correlated (a tracker's error
  // drifts; the simulation's contact roughness spans frames): the chi-square
  // of n correlated residuals carries the information of fewer. For lag-one
  // correlation rho, as an AR(1) process, n (1 - rho) / (1 + rho) of them.
  const std::vector<double> r = ResidualsAt(base_, obs_, params);
  if (r.empty()) return 1.0;
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i + 1 < obs_.size(); ++i) {
    if (obs_[i + 1].vehicle != obs_[i].vehicle) continue;
    for (std::size_t a = 0; a < 2; ++a) {
      num += r[2 * i + a] * r[2 * i + 2 + a];
      den += r[2 * i + a] * r[2 * i + a];
    }
  }
  const double rho = den > 0.0 ? std::clamp(num / den, 0.0, 0.95) : 0.0;
  return (1.0 + rho) / (1.0 - rho);
}

void SimulationFit::ProfileScalars() {
  // The cost in friction and restitution is rough and has several valleys (a
  // change of the impact can be traded for sub-millimetre shifts of the
  // starts, which move the first contact by a physics step), so each point
  // is refitted from two seeds (the best solution, and the starts fitted
  // before any contact) and the lower cost kept. The curvature at the best
  // value alone (the Jacobian's view) would be far too optimistic. The
  // solves are independent: they run side by side, one thread each.
  for (SceneScalar scalar : layout_.scalars()) {
    const double upper = ParameterLayout::Upper(scalar);
    const double centre = layout_.Scalar(best_, scalar);
    std::vector<double> values;
    for (double offset : {-0.3, -0.2, -0.1, -0.05, 0.05, 0.1, 0.2, 0.3}) {
      const double value = std::clamp(centre + offset, 0.0, upper);
      // The centre, or an offset clamped to the same end of the range.
      const bool repeated = std::abs(value - centre) < 1e-9 ||
                            std::any_of(values.begin(), values.end(),
                                        [&](double v) { return std::abs(v - value) < 1e-9; });
      if (repeated) {
        Step(2);
      } else {
        values.push_back(value);
      }
    }
    const ParameterBlocks* seeds[] = {&best_, &stage1_};
    std::vector<ParameterBlocks> solved(2 * values.size());
    std::vector<double> costs(solved.size());
    core::ParallelFor(solved.size(), options_.jobs, options_.spare_threads, [&](std::size_t k) {
      ParameterBlocks params = *seeds[k % 2];
      for (SceneScalar s : layout_.scalars())
        layout_.SetScalar(&params, s, layout_.Scalar(best_, s));
      layout_.SetScalar(&params, scalar, values[k / 2]);
      costs[k] = Solve(obs_, &params, base_.duration_s, scalar, /*jobs=*/1).final_cost;
      solved[k] = std::move(params);
      Step();
    });
    Profile profile{scalar, {{centre, best_cost_}}, {best_}};
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::size_t k = costs[2 * i + 1] < costs[2 * i] ? 2 * i + 1 : 2 * i;
      profile.points.emplace_back(values[i], costs[k]);
      profile.solutions.push_back(solved[k]);
      if (costs[k] < best_cost_) {  // a deeper valley: the best solution moves there
        best_cost_ = costs[k];
        best_ = solved[k];
        result_.warnings.push_back("the profile found a better solution than the fit (" +
                                   std::string(ParameterLayout::ShortName(scalar)) + " " +
                                   std::to_string(values[i]) + ")");
      }
    }
    profiles_.push_back(profile);
  }
}

void SimulationFit::CramerRaoBounds() {
  // The Fisher matrix of every parameter from central secants at the best
  // solution (one-sided at the end of a scalar's range), wide enough to step
  // over the contact's roughness.
  const std::vector<ParameterLayout::Secant> columns = layout_.Secants(best_);
  Eigen::MatrixXd jacobian(2 * static_cast<Eigen::Index>(obs_.size()),
                           static_cast<Eigen::Index>(columns.size()));
  std::vector<char> column_ok(columns.size(), 0);
  core::ParallelFor(columns.size(), options_.jobs, options_.spare_threads, [&](std::size_t c) {
    const ParameterLayout::Secant& col = columns[c];
    const double x = best_[col.block][col.index];
    const double lo = std::max(col.lower, x - col.step), hi = std::min(col.upper, x + col.step);
    ParameterBlocks a = best_, b = best_;
    a[col.block][col.index] = lo;
    b[col.block][col.index] = hi;
    const std::vector<double> ra = ResidualsAt(base_, obs_, a), rb = ResidualsAt(base_, obs_, b);
    if (ra.empty() || rb.empty() || hi <= lo) return;
    for (std::size_t i = 0; i < ra.size(); ++i) {
      jacobian(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) =
          (rb[i] - ra[i]) / (hi - lo);
    }
    column_ok[c] = 1;
  });
  bool ok = std::find(column_ok.begin(), column_ok.end(), 0) == column_ok.end();
  // Residuals are in units of position_sigma_m: the noise's variance in
  // those units is ChiSquareScale().
  const Eigen::MatrixXd fisher =
      ok ? Eigen::MatrixXd(jacobian.transpose() * jacobian / ChiSquareScale()) : Eigen::MatrixXd();
  if (ok && !fisher.allFinite()) {  // Eigen's SVD of NaNs may crash
    ok = false;
    result_.warnings.push_back("no Cramer-Rao bound: the Fisher matrix is not finite");
  }
  if (ok) {
    // Scaled to unit diagonal for conditioning. Where the matrix is singular
    // (a parameter the tracks do not tell apart from others), a scalar with
    // a share in its null space has no finite bound.
    const Eigen::VectorXd d = fisher.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd scaled = d.asDiagonal() * fisher * d.asDiagonal();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeFullV);
    const Eigen::VectorXd sv = svd.singularValues();
    const double tolerance = 1e-9 * sv(0);
    auto bound = [&](SceneScalar s) -> std::optional<double> {
      if (!layout_.Fits(s)) return std::nullopt;
      // The scalars' columns follow the vehicles', in block order.
      const auto i =
          static_cast<Eigen::Index>(ParameterLayout::kVehicleBlockSize * layout_.vehicles() +
                                    (layout_.BlockOf(s) - layout_.vehicles()));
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
    result_.floor_friction_sigma_bound = bound(SceneScalar::kFloorFriction);
    result_.restitution_sigma_bound = bound(SceneScalar::kRestitution);
  }
  Step();
}

void SimulationFit::WholeTrackResidual() {
  core::Scenario whole = base_;
  whole.duration_s = whole_duration_s_;
  const std::vector<double> r = ResidualsAt(whole, all_obs_, best_);
  double ss = 0.0;
  for (double x : r) ss += x * x;
  if (!r.empty()) {
    result_.rms_residual_whole_m =
        options_.position_sigma_m * std::sqrt(ss / static_cast<double>(r.size()));
  }
}

SimFitVehicle SimulationFit::VehicleEstimate(std::size_t v, const double* cov, double scale) {
  constexpr std::size_t kSize = ParameterLayout::kVehicleBlockSize;
  auto sigma = [&](std::size_t i) -> std::optional<double> {
    if (cov == nullptr || !(cov[i * kSize + i] >= 0.0)) return std::nullopt;
    return scale * std::sqrt(cov[i * kSize + i]);
  };
  const VehicleStart best = layout_.Start(best_, v);
  SimFitVehicle fv;
  fv.name = scenario_.vehicles[v].name;
  fv.first_seen_s = track_of_[v]->points.front().t_s;
  fv.x_m = MakeEstimate(best.x_m, sigma(ParameterLayout::kX), z_);
  fv.y_m = MakeEstimate(best.y_m, sigma(ParameterLayout::kY), z_);
  const std::optional<double> drive_sigma = sigma(ParameterLayout::kDrive);
  if (!layout_.cruising()) {
    // The start velocity is fitted as a signed speed along the heading; a
    // speed is reported as a speed (>= 0), its heading turned half round
    // where the fit's is negative: the same velocity.
    const bool backward = best.drive < 0.0;
    fv.heading_rad =
        MakeEstimate(std::remainder(best.heading_rad + (backward ? M_PI : 0.0), 2 * M_PI),
                     sigma(ParameterLayout::kHeading), z_);
    fv.speed_mps = MakeEstimate(std::abs(best.drive), drive_sigma, z_);
    return fv;
  }
  fv.heading_rad = MakeEstimate(std::remainder(best.heading_rad, 2 * M_PI),
                                sigma(ParameterLayout::kHeading), z_);
  // The start speed the fitted voltage gives, and its sigma through
  // d(speed)/d(voltage), both from the simulator.
  fv.supply_v = MakeEstimate(best.drive, drive_sigma, z_);
  auto speed_at_start = [&](double supply_v) {
    core::Scenario probe = result_.fitted;
    probe.duration_s = 2.0 / scenario_.physics_rate_hz;
    probe.vehicles[v].motor.supply_v = supply_v;
    const core::TrajectorySample s0 = sim::Simulate(probe).trajectory[v];
    return std::hypot(s0.vx_mps, s0.vy_mps);
  };
  const double vs = best.drive;
  const double speed = speed_at_start(vs);
  const double slope = (speed_at_start(vs * 1.01) - speed_at_start(vs * 0.99)) / (0.02 * vs);
  fv.speed_mps = MakeEstimate(
      speed, drive_sigma ? std::optional<double>(std::abs(slope) * *drive_sigma) : std::nullopt,
      z_);
  return fv;
}

Estimate SimulationFit::ScalarEstimate(const Profile& profile, std::optional<double> sigma_bound,
                                       std::vector<std::pair<double, double>>* profile_out) {
  // The interval from the profile (the Jacobian sees only roughness): where
  // the chi-square rises by 1 (1 sigma) and by 3.84 (95 %) above the best,
  // linearly between profile points; open where the profile stays flat to
  // the end of the scanned range.
  const double upper = ParameterLayout::Upper(profile.scalar);
  const double best_value = layout_.Scalar(best_, profile.scalar);
  std::vector<std::pair<double, double>> pts = profile.points;  // value, delta chi-square
  for (auto& [v, c] : pts) c = std::max(0.0, 2.0 * (c - best_cost_) / ChiSquareScale());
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
  e.lower = bound(z_ * z_, -1);
  e.upper = bound(z_ * z_, +1);
  // Never narrower than the Fisher information allows: a profile over the
  // rough cost can rise faster than the tracks' information.
  bool little_information = false;
  if (sigma_bound) {
    e.sigma = std::max(*e.sigma, *sigma_bound);
    e.lower = std::min(e.lower, std::max(0.0, best_value - z_ * *sigma_bound));
    e.upper = std::max(e.upper, std::min(upper, best_value + z_ * *sigma_bound));
    // Weakly determined when no method could reach the accuracy a user
    // grades against (2 sigma within the tolerance).
    little_information = 2.0 * *sigma_bound > ParameterLayout::Tolerance(profile.scalar);
  }
  if (open || little_information) {
    // The tracks fit about as well across [lo1, hi1]: its best point is
    // the cost's roughness, not information, and the middle of that range
    // is the value least far from any of it.
    e.value = std::clamp(0.5 * (lo1 + hi1), e.lower, e.upper);
    char range[320];
    std::snprintf(range, sizeof range,
                  "; the value given, %.3f, is the middle of the range the tracks fit within one "
                  "sigma (%.3f to %.3f), not the best fit (%.3f), which a flat profile does not "
                  "single out; 95 %% interval %.3f to %.3f",
                  e.value, lo1, hi1, best_value, e.lower, e.upper);
    char bound_text[64] = "";
    if (sigma_bound && std::isfinite(*sigma_bound)) {
      std::snprintf(bound_text, sizeof bound_text, "%.3f", *sigma_bound);
    }
    result_.warnings.push_back(
        std::string(ParameterLayout::Name(profile.scalar)) +
        " is weakly determined by the tracks: " +
        (open ? "the fit is about as good to the end of the scanned range"
         : std::isinf(*sigma_bound)
             ? std::string("they do not tell it apart from the other parameters")
             : "they hold too little information on it (Cramer-Rao bound on its sigma " +
                   std::string(bound_text) + ", where " +
                   std::to_string(ParameterLayout::Tolerance(profile.scalar) / 2).substr(0, 5) +
                   " would be needed to be within " +
                   std::to_string(ParameterLayout::Tolerance(profile.scalar)).substr(0, 4) +
                   " at 95 %)") +
        range);
  }
  return e;
}

void SimulationFit::CheckStarts() {
  // A push can start a robot faster than its motors drive it, not several
  // times faster (or backwards that fast).
  constexpr double kReachable = 3.0;
  for (std::size_t v = 0; v < result_.vehicles.size(); ++v) {
    const core::VehicleSpec& spec = scenario_.vehicles[v];
    const SimFitVehicle& fv = result_.vehicles[v];
    if (spec.passive() || !result_.failure.empty()) continue;
    const double top_mps = sim::NoLoadWheelSpeed(spec.motor, 255) * spec.wheels.radius_m;
    if (std::abs(fv.speed_mps.value) > kReachable * top_mps) {
      char text[320];
      std::snprintf(text, sizeof text,
                    "'%s' starts at %.2f m/s in the fitted simulation, %.0f times its top speed "
                    "(%.2f m/s, its motors at full PWM unloaded): not a start it can have",
                    fv.name.c_str(), fv.speed_mps.value, std::abs(fv.speed_mps.value) / top_mps,
                    top_mps);
      result_.failure = text;
    }
  }
  // One run of the fitted simulation: each vehicle's state where it is first
  // seen (if late) and at the first collision.
  core::Scenario probe = result_.fitted;
  probe.duration_s = base_.duration_s;
  const sim::SimResult run = sim::Simulate(probe);
  ++result_.simulations;
  const double t_hit = run.collisions.empty() ? std::numeric_limits<double>::quiet_NaN()
                                              : run.collisions.front().t_s;
  for (std::size_t v = 0; v < result_.vehicles.size(); ++v) {
    SimFitVehicle& fv = result_.vehicles[v];
    const bool late = fv.first_seen_s - t0_ > 0.07;
    for (const core::TrajectorySample& s : run.trajectory) {
      if (s.vehicle != static_cast<int>(v)) continue;
      if (late && !fv.at_first_seen && s.t_s + t0_ >= fv.first_seen_s - 1e-9) {
        fv.at_first_seen = s;
        fv.at_first_seen->t_s += t0_;
      }
      if (!fv.at_impact && s.t_s >= t_hit - 1e-9) {
        fv.at_impact = s;
        fv.at_impact->t_s += t0_;
      }
    }
    if (!fv.at_first_seen) continue;
    char text[480];
    std::snprintf(text, sizeof text,
                  "'%s' is first tracked at t=%.3f s, %.3f s after the fit's start: its start "
                  "there (speed %.3f m/s at t=%.3f s) is the model's extrapolation back to before "
                  "it was seen, not a measurement; its start is reported where it is first seen, "
                  "%.3f m/s at t=%.3f s in the fitted simulation (no sigma)",
                  fv.name.c_str(), fv.first_seen_s, fv.first_seen_s - t0_, fv.speed_mps.value, t0_,
                  std::hypot(fv.at_first_seen->vx_mps, fv.at_first_seen->vy_mps),
                  fv.at_first_seen->t_s);
    result_.warnings.push_back(text);
  }
}

void SimulationFit::AssembleResult() {
  // The problem at the best solution, for the covariance. A secant ten times
  // wider than the solver's: the covariance needs the slope of the cost
  // valley, not of its step-to-step roughness. The blocks in one buffer:
  // Ceres orders the covariance's columns by address (ComputeCovariance).
  const ContiguousBlocks contiguous(best_);
  const std::vector<double*>& blocks = contiguous.pointers();
  auto* cost =
      new SimCost(SimResidual(base_, obs_, layout_, &simulations_, options_.exposure_s), layout_,
                  10.0 * options_.relative_step, options_.jobs, options_.spare_threads);
  ceres::Problem problem;
  // Memoized: ComputeCovariance's check of the Jacobian and Ceres' own
  // evaluation share one set of simulations.
  problem.AddResidualBlock(new MemoizedCostFunction(cost), nullptr, blocks);
  ceres::Covariance covariance(CovarianceOptions(/*pseudo_inverse=*/true));
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    for (std::size_t j = i; j < blocks.size(); ++j) pairs.emplace_back(blocks[i], blocks[j]);
  }
  const double reduced_chi2 = dof_ > 0 ? 2.0 * best_cost_ / dof_ : 1.0;
  const double scale = std::sqrt(ChiSquareScale());
  const CovarianceOutcome outcome = ComputeCovariance(pairs, &problem, &covariance);
  const bool have_cov = outcome == CovarianceOutcome::kComputed;

  result_.fitted = cost->residual().ScenarioFor(blocks.data());
  result_.fitted.duration_s = scenario_.duration_s;
  result_.vehicles.clear();
  for (std::size_t v = 0; v < layout_.vehicles(); ++v) {
    double cov[ParameterLayout::kVehicleBlockSize * ParameterLayout::kVehicleBlockSize] = {};
    const bool ok = have_cov && covariance.GetCovarianceBlock(blocks[v], blocks[v], cov);
    result_.vehicles.push_back(VehicleEstimate(v, ok ? cov : nullptr, scale));
  }
  CheckStarts();
  for (const Profile& profile : profiles_) {
    if (profile.scalar == SceneScalar::kFloorFriction) {
      result_.floor_friction = ScalarEstimate(profile, result_.floor_friction_sigma_bound,
                                              &result_.floor_friction_profile);
      continue;
    }
    result_.restitution =
        ScalarEstimate(profile, result_.restitution_sigma_bound, &result_.restitution_profile);
    // What the fitted simulation's impact shows at the contact point (as
    // events.json reports it), with the parameter's interval.
    core::Scenario probe = result_.fitted;
    probe.duration_s = base_.duration_s;
    const sim::SimResult r = sim::Simulate(probe);
    if (!r.collisions.empty()) {
      // The contact point's restitution of the fitted simulation, moved with
      // the parameter's estimate (its value may be the profile's middle).
      const double shift =
          r.collisions.front().restitution - layout_.Scalar(best_, SceneScalar::kRestitution);
      Estimate e = *result_.restitution;
      e.value += shift;
      e.lower += shift;
      e.upper += shift;
      result_.impact_restitution = e;
    }
  }
  std::vector<double> full(layout_.ParameterCount() * layout_.ParameterCount());
  const std::vector<const double*> const_blocks(blocks.begin(), blocks.end());
  const bool have_full = have_cov && covariance.GetCovarianceMatrix(const_blocks, full.data());
  ImpactOfFit(have_full ? &full : nullptr, scale);
  if (outcome == CovarianceOutcome::kNoFiniteJacobian) {
    result_.warnings.push_back(
        "covariance not available: the Jacobian at the solution is not finite (or a "
        "simulation failed)");
  } else if (!have_cov) {
    result_.warnings.push_back("covariance not available: a parameter is not observable");
  }
  if (reduced_chi2 > 4.0) {
    const bool passive = std::all_of(scenario_.vehicles.begin(), scenario_.vehicles.end(),
                                     [](const core::VehicleSpec& v) { return v.passive(); });
    char text[320];
    std::snprintf(text, sizeof text,
                  "the fit is poor (reduced chi-square %.1f, rms residual %.1f mm): %s",
                  reduced_chi2, 1e3 * result_.rms_residual_m,
                  passive ? "free bodies sliding on the floor do not move as these tracks do "
                            "(something else acts on them: a tether, a hand, a wall, a rail), or "
                            "the tracks are noisier than they say; its numbers hold only as far as "
                            "the model does"
                          : "the model or the noise level does not match the tracks");
    result_.warnings.push_back(text);
  }
}

}  // namespace crashlab::estimation::internal
