#include "estimation/motion_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

#include "core/error.h"
#include "estimation/braitenberg_dynamics.h"
#include "estimation/ceres_setup.h"
#include "estimation/check.h"
#include "estimation/motion_costs.h"

namespace crashlab::estimation {
namespace {

using core::InputError;

std::string Format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

int ParameterCount(MotionModel model) {
  return model == MotionModel::kConstantAcceleration ? 6 : 4;
}

// The kinematic fits are convex and cheap: solved to machine precision.
ceres::Solver::Options SolverOptions(const MotionFitOptions& options) {
  return internal::SolverOptions(options.max_iterations, {1e-14, 1e-14, 1e-14});
}

// A solved fit's chi2 (2 x the robust cost), BIC, rms residual and outliers,
// from its final cost and raw errors (x, y per point, metres).
void SetFitStatistics(double final_cost, const std::vector<double>& error,
                      const std::vector<double>& sigma, double huber_scale, MotionFit* fit) {
  const std::size_t n = sigma.size();
  fit->chi2 = 2.0 * final_cost;
  fit->bic = fit->chi2 + fit->parameters * std::log(2.0 * static_cast<double>(n));
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ex = error[2 * i], ey = error[2 * i + 1];
    sum_sq += ex * ex + ey * ey;
    if (huber_scale > 0.0 && std::max(std::abs(ex), std::abs(ey)) > huber_scale * sigma[i]) {
      ++fit->outliers;
    }
  }
  fit->rms_residual_m = std::sqrt(sum_sq / (2.0 * static_cast<double>(n)));
  fit->residuals = error;
}

// The goodness of fit of one solved model (see MotionFitResult).
struct FitTest {
  double runs_z = 0.0;  // Wald-Wolfowitz, x and y pooled; < -3: residuals in runs
  double chi2_z = 0.0;  // Wilson-Hilferty normal score of chi2 / dof; > 3.09: too large
  bool chi2_tested = false;
  double lag1 = 0.0;  // lag-one autocorrelation of the residuals
  bool rejected = false;
  std::string text;
};

FitTest TestFit(const MotionFit& f, bool chi2_meaningful) {
  FitTest t;
  const std::size_t n = f.residuals.size() / 2;
  if (n < 6) {
    t.text = "goodness of fit not tested (fewer than 6 points)";
    return t;
  }
  double runs = 0, expected = 0, variance = 0, num = 0, den = 0;
  for (int axis = 0; axis < 2; ++axis) {
    int positive = 0, negative = 0, r = 0, last = 0;
    double mean = 0;
    for (std::size_t i = 0; i < n; ++i) mean += f.residuals[2 * i + axis] / n;
    for (std::size_t i = 0; i < n; ++i) {
      const double e = f.residuals[2 * i + axis];
      const int sign = e > 0 ? 1 : e < 0 ? -1 : 0;
      if (sign == 0) continue;
      (sign > 0 ? positive : negative)++;
      if (sign != last) ++r;
      last = sign;
      den += (e - mean) * (e - mean);
      if (i > 0) num += (e - mean) * (f.residuals[2 * (i - 1) + axis] - mean);
    }
    const double np = positive, nm = negative, total = np + nm;
    if (total < 2 || np == 0 || nm == 0) continue;
    const double e_runs = 2 * np * nm / total + 1;
    runs += r;
    expected += e_runs;
    variance += (e_runs - 1) * (e_runs - 2) / (total - 1);
  }
  t.runs_z = variance > 0 ? (runs - expected) / std::sqrt(variance) : 0.0;
  t.lag1 = den > 0 ? num / den : 0.0;
  const int dof = 2 * static_cast<int>(n) - f.parameters;
  if (chi2_meaningful && dof > 0) {
    const double k = dof, c = 2.0 / (9.0 * k);
    t.chi2_z = (std::cbrt(f.chi2 / k) - (1 - c)) / std::sqrt(c);
    t.chi2_tested = true;
  }
  t.rejected = t.runs_z < -3.0 || (t.chi2_tested && t.chi2_z > 3.09);
  t.text =
      Format("runs test z = %.2f (reject below -3), lag-one correlation %.2f", t.runs_z, t.lag1);
  if (t.chi2_tested) {
    t.text += Format(", chi2 %.1f on %.0f degrees of freedom (z = %.2f, reject above 3.09)", f.chi2,
                     dof, t.chi2_z);
  }
  t.text += t.rejected ? ": rejected" : ": passes";
  return t;
}

// Huber's loss folded into a whitened 2-vector residual e: scaled so that
// |e'|^2 = rho(|e|^2), rho(s) = s for s <= k^2, else 2 k sqrt(s) - k^2 (as
// ceres::HuberLoss(k)). Least squares on e' minimises the robust cost.
template <typename T>
void Robustify(double k, T* e) {
  using std::sqrt;
  if (k <= 0.0) return;
  const T s = e[0] * e[0] + e[1] * e[1];
  if (s <= k * k) return;
  const T norm = sqrt(s);
  const T f = sqrt(2.0 * k * norm - k * k) / norm;
  e[0] *= f;
  e[1] *= f;
}

// The Braitenberg model's residuals over a whole window: the robot starts
// cruising at the first observation with pose and supply scale p = (x, y,
// theta, scale) and is integrated through the observation times.
struct BraitenbergResidual {
  const internal::RobotDynamics* robot;
  const std::vector<TrackPoint>* track;
  const std::vector<double>* sigma;  // nullptr: unit sigma (residuals in metres)
  double huber_scale;                // whitened units; 0: plain least squares

  template <typename T>
  bool operator()(const T* p, T* residual) const {
    T s[internal::kRobotStateSize] = {p[0], p[1], p[2], T(0.0), T(0.0)};
    const std::array<T, 2> cruise = robot->Cruising(s, p[3]);
    s[3] = cruise[0];
    s[4] = cruise[1];
    double t = track->front().t_s;
    for (std::size_t i = 0; i < track->size(); ++i) {
      const TrackPoint& pt = (*track)[i];
      robot->Advance(s, p[3], pt.t_s - t);
      t = pt.t_s;
      const double inv = sigma ? 1.0 / (*sigma)[i] : 1.0;
      T e[2] = {(s[0] - pt.x_m) * inv, (s[1] - pt.y_m) * inv};
      Robustify(huber_scale, e);
      residual[2 * i] = e[0];
      residual[2 * i + 1] = e[1];
    }
    return true;
  }
};

// The Braitenberg model fitted by robust least squares, started from the
// constant-velocity fit `cv` (its position and direction of travel at the
// first observation; the supply scale that makes the cruising speed match).
MotionFit SolveBraitenberg(const std::shared_ptr<const internal::RobotDynamics>& robot,
                           const std::vector<TrackPoint>& track, const std::vector<double>& sigma,
                           const MotionFit& cv, double huber_scale,
                           const MotionFitOptions& options) {
  MotionFit fit;
  fit.model = MotionModel::kBraitenberg;
  fit.t_ref_s = track.front().t_s;
  fit.t_first_s = track.front().t_s;
  fit.t_last_s = track.back().t_s;
  fit.points = static_cast<int>(track.size());
  fit.parameters = ParameterCount(MotionModel::kBraitenberg);
  fit.robot = robot;

  const double tau = fit.t_ref_s - cv.t_ref_s;
  double p[4] = {cv.state[0] + cv.state[2] * tau, cv.state[1] + cv.state[3] * tau,
                 std::atan2(cv.state[3], cv.state[2]), 1.0};
  const double cv_speed = std::hypot(cv.state[2], cv.state[3]);
  const double unit_speed = robot->Cruising(p, 1.0)[0];
  if (!(unit_speed > 1e-6)) {
    fit.not_fitted_reason = "the controller commands no forward motion at the first observation";
    return fit;
  }
  p[3] = std::clamp(cv_speed / unit_speed, 0.1, 5.0);

  ceres::Problem problem;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<BraitenbergResidual, ceres::DYNAMIC, 4>(
                               new BraitenbergResidual{robot.get(), &track, &sigma, huber_scale},
                               2 * static_cast<int>(track.size())),
                           nullptr, p);
  // The supply scale stays within a twentieth to ten times nominal.
  problem.SetParameterLowerBound(p, 3, 0.05);
  problem.SetParameterUpperBound(p, 3, 10.0);
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(options), &problem, &summary);
  fit.fitted = true;
  p[2] = std::remainder(p[2], 2.0 * std::numbers::pi);
  fit.state = {p[0], p[1], p[2], p[3], 0.0, 0.0};
  std::vector<double> error(2 * track.size());
  BraitenbergResidual{robot.get(), &track, nullptr, 0.0}(p, error.data());
  SetFitStatistics(summary.final_cost, error, sigma, huber_scale, &fit);

  ceres::Covariance covariance(internal::CovarianceOptions());
  double c[16];
  const std::vector<std::pair<const double*, const double*>> block = {{p, p}};
  fit.covariance_ok = 2 * fit.points > fit.parameters &&
                      internal::ComputeCovariance(block, &problem, &covariance) ==
                          internal::CovarianceOutcome::kComputed &&
                      covariance.GetCovarianceBlock(p, p, c);
  if (fit.covariance_ok) {
    for (int r = 0; r < 4; ++r) {
      for (int k = 0; k < 4; ++k)
        fit.covariance[static_cast<std::size_t>(6 * r + k)] = c[4 * r + k];
    }
  }
  return fit;
}

// One robust solve of `model`. sigma[i] is point i's 1-sigma; huber_scale is
// in whitened units (0: plain least squares).
MotionFit Solve(MotionModel model, const std::vector<TrackPoint>& track,
                const std::vector<double>& sigma, double t_ref_s, double huber_scale,
                const MotionFitOptions& options) {
  MotionFit fit;
  fit.model = model;
  fit.fitted = true;
  fit.t_ref_s = t_ref_s;
  fit.t_first_s = track.front().t_s;
  fit.t_last_s = track.back().t_s;
  fit.points = static_cast<int>(track.size());
  fit.parameters = ParameterCount(model);

  // A rough start (the problem is convex): mean position, end-to-end velocity.
  // One array, so that the blocks are at increasing addresses (as
  // ComputeCovariance needs).
  double x[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  double *p0 = x, *v = x + 2, *a = x + 4;
  for (const auto& p : track) {
    p0[0] += p.x_m / static_cast<double>(track.size());
    p0[1] += p.y_m / static_cast<double>(track.size());
  }
  const double span = track.back().t_s - track.front().t_s;
  v[0] = (track.back().x_m - track.front().x_m) / span;
  v[1] = (track.back().y_m - track.front().y_m) / span;

  ceres::Problem problem;
  for (std::size_t i = 0; i < track.size(); ++i) {
    const TrackPoint& p = track[i];
    ceres::LossFunction* loss = huber_scale > 0.0 ? new ceres::HuberLoss(huber_scale) : nullptr;
    const double tau = p.t_s - t_ref_s;
    if (model == MotionModel::kConstantVelocity) {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<internal::ConstantVelocityResidual, 2, 2, 2>(
              new internal::ConstantVelocityResidual{tau, p.x_m, p.y_m, 1.0 / sigma[i]}),
          loss, p0, v);
    } else {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<internal::ConstantAccelerationResidual, 2, 2, 2, 2>(
              new internal::ConstantAccelerationResidual{tau, p.x_m, p.y_m, 1.0 / sigma[i]}),
          loss, p0, v, a);
    }
  }
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(options), &problem, &summary);
  fit.state = {p0[0], p0[1], v[0], v[1], a[0], a[1]};
  std::vector<double> error(2 * track.size());
  for (std::size_t i = 0; i < track.size(); ++i) {
    const double tau = track[i].t_s - t_ref_s;
    error[2 * i] = p0[0] + v[0] * tau + 0.5 * a[0] * tau * tau - track[i].x_m;
    error[2 * i + 1] = p0[1] + v[1] * tau + 0.5 * a[1] * tau * tau - track[i].y_m;
  }
  SetFitStatistics(summary.final_cost, error, sigma, huber_scale, &fit);

  ceres::Covariance covariance(internal::CovarianceOptions());
  std::vector<const double*> blocks = {p0, v};
  if (model == MotionModel::kConstantAcceleration) blocks.push_back(a);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (const double* b1 : blocks) {
    for (const double* b2 : blocks) pairs.emplace_back(b1, b2);
  }
  const int n = fit.parameters;
  std::vector<double> c(static_cast<std::size_t>(n * n), 0.0);
  fit.covariance_ok = 2 * fit.points >= n &&
                      internal::ComputeCovariance(pairs, &problem, &covariance) ==
                          internal::CovarianceOutcome::kComputed &&
                      covariance.GetCovarianceMatrix(blocks, c.data());
  if (fit.covariance_ok) {
    for (int r = 0; r < n; ++r) {
      for (int k = 0; k < n; ++k) {
        fit.covariance[static_cast<std::size_t>(6 * r + k)] =
            c[static_cast<std::size_t>(n * r + k)];
      }
    }
  }
  return fit;
}

}  // namespace

AccelerationEstimate AccelerationOf(const MotionFit& fit, double z) {
  const auto& c = fit.covariance;
  const double ax = fit.state[4], ay = fit.state[5];
  const double vx = fit.state[2], vy = fit.state[3], speed = std::hypot(vx, vy);
  const double ux = speed > 0 ? vx / speed : 1.0, uy = speed > 0 ? vy / speed : 0.0;
  auto sigma = [&](double var) {
    return fit.covariance_ok ? std::optional<double>(std::sqrt(std::max(0.0, var))) : std::nullopt;
  };
  const double var_along =
      ux * ux * c[4 * 6 + 4] + 2 * ux * uy * c[4 * 6 + 5] + uy * uy * c[5 * 6 + 5];
  return {MakeEstimate(ax, sigma(c[4 * 6 + 4]), z), MakeEstimate(ay, sigma(c[5 * 6 + 5]), z),
          MakeEstimate(ax * ux + ay * uy, sigma(var_along), z)};
}

double TwoSidedZ(double confidence) {
  CRASHLAB_CHECK(confidence > 0.0 && confidence < 1.0, "confidence must be in (0, 1)");
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid / std::numbers::sqrt2) < confidence ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

const char* MotionModelName(MotionModel model) {
  switch (model) {
    case MotionModel::kConstantVelocity:
      return "constant_velocity";
    case MotionModel::kConstantAcceleration:
      return "constant_acceleration";
    case MotionModel::kBraitenberg:
      return "braitenberg";
  }
  return "unknown";
}

void MotionFitOptions::Check() const {
  internal::CheckPositionSigma("noise_sigma_m", noise_sigma_m, "estimate it from the residuals");
  internal::CheckField(huber_sigmas > 0.0, "huber_sigmas", huber_sigmas, "a number > 0");
  internal::CheckField(confidence > 0.0 && confidence < 1.0, "confidence", confidence,
                       "a level in (0, 1)");
  internal::CheckField(stationary_sigmas >= 0.0, "stationary_sigmas", stationary_sigmas,
                       "a number >= 0");
  internal::CheckField(acceleration_false_alarm > 0.0 && acceleration_false_alarm <= 1.0,
                       "acceleration_false_alarm", acceleration_false_alarm,
                       "a probability in (0, 1]");
  internal::CheckField(max_iterations >= 1, "max_iterations", max_iterations, "at least 1");
  internal::CheckField(extrapolation_warning_s >= 0.0, "extrapolation_warning_s",
                       extrapolation_warning_s, "a time >= 0 s");
}

// The selected model's goodness of fit (MotionFitResult::goodness_of_fit),
// its covariance inflated when it fails. `estimate`: the noise sigma was
// estimated (from the constant-acceleration fit).
void CheckGoodnessOfFit(int n, bool estimate, MotionFitResult* out) {
  MotionFitResult& result = *out;
  // Goodness of fit: chi2 tells only where the noise is known or was
  // estimated from a richer model than the one tested.
  auto chi2_meaningful = [&](MotionModel m) {
    return !estimate || m == MotionModel::kConstantVelocity || m == MotionModel::kBraitenberg;
  };
  FitTest test = TestFit(result.Selected(), chi2_meaningful(result.selected));
  result.goodness_of_fit = test.text;
  result.fit_rejected = test.rejected;
  if (test.rejected) {
    // No model here describes the window: its sigmas would claim too much.
    // Inflate the covariance by the residuals' excess (chi2 / dof) and their
    // correlation ((1 + rho) / (1 - rho)), and say so.
    MotionFit& f = result.selected == MotionModel::kConstantVelocity ? result.constant_velocity
                   : result.selected == MotionModel::kConstantAcceleration
                       ? result.constant_acceleration
                       : result.braitenberg;
    const int dof = 2 * n - f.parameters;
    const double excess = test.chi2_tested && dof > 0 ? std::max(1.0, f.chi2 / dof) : 1.0;
    const double rho = std::clamp(test.lag1, 0.0, 0.9);
    const double factor = excess * (1 + rho) / (1 - rho);
    for (double& c : f.covariance) c *= factor;
    result.sigma_inflation = std::sqrt(factor);
    result.warnings.push_back(
        std::string("the ") + MotionModelName(result.selected) +
        " model does not describe this window (" + test.text +
        Format("): its sigmas are inflated %.2f times", result.sigma_inflation));
  }
  result.selection_reason += "; goodness of fit: " + test.text;
}

namespace {

// The test of the constant-acceleration fit against the constant-velocity
// one (nested: 2 more parameters): its p-value, and the sentence. With the
// noise estimated, the F test (chi2 drop / 2 over chi2 / dof of the richer
// fit: the noise sigma cancels), else chi2 on 2 degrees of freedom.
std::pair<double, std::string> AccelerationTest(const MotionFitResult& result, int n,
                                                bool estimate) {
  const MotionFit &cv = result.constant_velocity, &ca = result.constant_acceleration;
  const double drop = std::max(0.0, cv.chi2 - ca.chi2);
  const int dof = 2 * n - ca.parameters;
  if (estimate && dof > 0) {
    if (!(ca.chi2 > 0.0)) return {drop > 0.0 ? 0.0 : 1.0, "F test: exact fit"};
    const double f = 0.5 * drop / (ca.chi2 / dof);
    const double p = std::pow(1.0 + 2.0 * f / dof, -0.5 * dof);
    return {p, Format("F = %.2f on 2 and %.0f degrees of freedom, p = %.2g", f, dof, p)};
  }
  const double p = std::exp(-0.5 * drop);
  return {p, Format("chi2 drop %.2f on 2 degrees of freedom, p = %.2g", drop, p)};
}

// The model chosen (MotionFitResult::selected) and the reason, with the
// numbers. BIC rather than AIC: for the nested kinematic models BIC is
// consistent (it picks the true model with probability -> 1 as points
// accumulate), while AIC's fixed penalty of 2 per parameter picks a spurious
// acceleration on ~14% of constant-velocity tracks (P(chi2_2 > 4)). The
// Braitenberg model is not nested with them; BIC still ranks it by the same
// evidence (chi2 at the same noise sigma, and its 4 parameters). On a short
// window BIC's penalty is small (ln 62 per parameter at 31 points: a
// spurious acceleration on 1.7% of constant-velocity tracks), and a
// spurious acceleration costs much: the parabola's velocity at the window's
// edge, where the start and the impact are read, has 15 times the line's
// variance, and the tracks that pass the test are those whose noise bends
// most, so the start speed of those is off by ~8 sigma; the start speed's
// RMSE was 1.5 times the Cramer-Rao bound (bench/no_collision_crb). So the
// acceleration must also pass a test at options.acceleration_false_alarm.
void SelectModel(int n, bool estimate, const MotionFitOptions& options, MotionFitResult* out) {
  MotionFitResult& result = *out;
  result.selected = MotionModel::kConstantVelocity;
  std::string numbers = Format("chi2 %.2f (CV, 4 parameters)", result.constant_velocity.chi2);
  std::string absent, test;
  for (MotionModel m : {MotionModel::kConstantAcceleration, MotionModel::kBraitenberg}) {
    const MotionFit& f = result.Fit(m);
    if (!f.fitted) {
      absent += std::string("; ") + MotionModelName(m) + " not fitted: " +
                (f.not_fitted_reason.empty() ? "fewer than 4 points" : f.not_fitted_reason);
      continue;
    }
    numbers += Format(m == MotionModel::kConstantAcceleration ? ", %.2f (CA, %.0f)"
                                                              : ", %.2f (Braitenberg, %.0f)",
                      f.chi2, f.parameters);
    if (m == MotionModel::kConstantAcceleration) {
      const auto [p, text] = AccelerationTest(result, n, estimate);
      const bool significant = p < options.acceleration_false_alarm;
      test = "; acceleration against constant velocity: " + text +
             Format(significant ? " (below %.2g: a candidate)"
                                : " (not below %.2g: constant acceleration is not a candidate)",
                    options.acceleration_false_alarm);
      if (!significant) continue;
    }
    if (f.bic < result.Selected().bic) result.selected = m;
  }
  std::string bics = Format("; BIC %.2f (CV)", result.constant_velocity.bic);
  if (result.constant_acceleration.fitted) {
    bics += Format(", %.2f (CA)", result.constant_acceleration.bic);
  }
  if (result.braitenberg.fitted) bics += Format(", %.2f (Braitenberg)", result.braitenberg.bic);
  result.selection_reason =
      std::string(MotionModelName(result.selected)) +
      ": lowest BIC among the candidates = chi2 + k ln(2N), which claims more than constant "
      "velocity only when the "
      "data need it (AIC would pick a spurious acceleration on ~14% of constant-velocity "
      "tracks), constant acceleration only where its test also rejects constant velocity. " +
      numbers + Format(", penalty %.2f per parameter", std::log(2.0 * n)) + bics + test + absent;
}

}  // namespace

MotionFitResult FitMotion(const std::vector<TrackPoint>& track, const std::string& source,
                          const MotionFitOptions& options, const BraitenbergRobot* robot,
                          const std::string& no_robot_reason) {
  options.Check();
  if (track.size() < 2) {
    throw InputError(source, track.empty() ? 0 : track.front().line, "",
                     "a motion fit needs at least 2 points, got " + std::to_string(track.size()));
  }
  for (std::size_t i = 0; i < track.size(); ++i) {
    const TrackPoint& p = track[i];
    internal::CheckTrackPoint(p, source);
    if (i > 0 && !(p.t_s > track[i - 1].t_s)) {
      throw InputError(
          source, p.line, "t_s",
          Format("time must increase: %.6f s follows %.6f s", p.t_s, track[i - 1].t_s));
    }
  }
  MotionFitResult result;
  const int n = static_cast<int>(track.size());
  double t_ref = 0.0;
  for (const auto& p : track) t_ref += p.t_s / n;

  // Per-point sigma: the point's own, else the option, else estimated.
  std::vector<double> sigma(track.size());
  bool estimate = false;
  for (std::size_t i = 0; i < track.size(); ++i) {
    sigma[i] = track[i].sigma_m > 0.0 ? track[i].sigma_m : options.noise_sigma_m;
    if (sigma[i] == 0.0) estimate = true;
  }
  double noise = options.noise_sigma_m;
  bool noise_ok = true;
  if (estimate) {
    // RSS / dof of a plain least-squares fit of the richest model that leaves
    // residual degrees of freedom; unbiased whichever model is true, since CA
    // contains CV. CA needs 5 points for it: with 4 its residuals have 2
    // degrees of freedom, and a noise estimated from 2 is below half the
    // true one one time in four (chi2_2 < 0.58), which then makes any wobble
    // a significant acceleration.
    const MotionModel richest =
        n >= 5 ? MotionModel::kConstantAcceleration : MotionModel::kConstantVelocity;
    const int dof = 2 * n - ParameterCount(richest);
    if (dof > 0) {
      // Unit weights: chi2 is then the residual sum of squares [m^2].
      const std::vector<double> unit(track.size(), 1.0);
      const MotionFit plain = Solve(richest, track, unit, t_ref, 0.0, options);
      noise = std::max(std::sqrt(plain.chi2 / dof), 1e-12);
    } else {
      noise_ok = false;
      noise = 1.0;
      result.warnings.push_back(
          "2 points and no noise sigma: the noise cannot be estimated, so no uncertainty is "
          "reported (give sigma_m or MotionFitOptions::noise_sigma_m)");
    }
    for (std::size_t i = 0; i < track.size(); ++i) {
      if (track[i].sigma_m == 0.0) sigma[i] = noise;
    }
  }
  if (n < 3) {
    result.warnings.push_back(
        "fewer than 3 points: the constant-velocity fit passes exactly through them; speed and "
        "heading have no redundancy to check them and acceleration is not observable");
  }

  auto finish = [&](MotionFit fit) {
    fit.noise_sigma_m = noise;
    fit.noise_estimated = estimate;
    if (!noise_ok) fit.covariance_ok = false;
    if (!fit.covariance_ok) fit.covariance.fill(0.0);
    return fit;
  };
  result.constant_velocity = finish(
      Solve(MotionModel::kConstantVelocity, track, sigma, t_ref, options.huber_sigmas, options));
  if (!result.constant_velocity.covariance_ok && noise_ok) {
    result.warnings.push_back(
        "constant velocity: covariance is rank-deficient (degenerate window)");
  }
  result.constant_acceleration.model = MotionModel::kConstantAcceleration;
  if (n >= 4) {
    result.constant_acceleration = finish(Solve(MotionModel::kConstantAcceleration, track, sigma,
                                                t_ref, options.huber_sigmas, options));
  }

  result.braitenberg.model = MotionModel::kBraitenberg;
  if (robot == nullptr) {
    result.braitenberg.not_fitted_reason = no_robot_reason;
  } else if (n < 4) {
    result.braitenberg.not_fitted_reason = "fewer than 4 points";
  } else {
    auto dynamics = std::make_shared<const internal::RobotDynamics>(robot->vehicle, robot->lights,
                                                                    robot->floor_friction);
    result.braitenberg = finish(SolveBraitenberg(dynamics, track, sigma, result.constant_velocity,
                                                 options.huber_sigmas, options));
  }

  SelectModel(n, estimate, options, &result);
  CheckGoodnessOfFit(n, estimate, &result);
  const MotionFit& chosen = result.Selected();
  if (chosen.outliers > 0) {
    result.warnings.push_back(std::to_string(chosen.outliers) + " of " + std::to_string(n) +
                              " points lie beyond the Huber scale and were down-weighted");
  }
  return result;
}

MotionState StateAt(const MotionFit& fit, double t_s, const MotionFitOptions& options) {
  options.Check();
  MotionState s;
  s.t_s = t_s;
  s.confidence = options.confidence;
  if (!fit.fitted) {
    s.warnings.push_back(std::string(MotionModelName(fit.model)) + " was not fitted");
    s.heading_defined = false;
    return s;
  }
  // (x, y, vx, vy) at t_s, and its Jacobian with respect to `state`.
  Eigen::Vector4d value;
  Eigen::Matrix<double, 4, 6> j = Eigen::Matrix<double, 4, 6>::Zero();
  if (fit.model == MotionModel::kBraitenberg) {
    CRASHLAB_CHECK(fit.robot != nullptr, "a Braitenberg fit without its robot");
    using Jet = ceres::Jet<double, 4>;
    Jet p[4];
    for (int k = 0; k < 4; ++k) p[k] = Jet(fit.state[static_cast<std::size_t>(k)], k);
    Jet st[internal::kRobotStateSize] = {p[0], p[1], p[2], Jet(0.0), Jet(0.0)};
    const std::array<Jet, 2> cruise = fit.robot->Cruising(st, p[3]);
    st[3] = cruise[0];
    st[4] = cruise[1];
    fit.robot->Advance(st, p[3], t_s - fit.t_ref_s);
    const std::array<Jet, 2> vel = fit.robot->CentreVelocity(st);
    const Jet out[4] = {st[0], st[1], vel[0], vel[1]};
    for (int r = 0; r < 4; ++r) {
      value(r) = out[r].a;
      j.block<1, 4>(r, 0) = out[r].v.transpose();
    }
  } else {
    // (x, y, vx, vy) at t = J state, J = [[I, tau I, tau^2/2 I], [0, I, tau I]].
    const double tau = t_s - fit.t_ref_s;
    j.block<2, 2>(0, 0).setIdentity();
    j.block<2, 2>(0, 2) = tau * Eigen::Matrix2d::Identity();
    j.block<2, 2>(0, 4) = 0.5 * tau * tau * Eigen::Matrix2d::Identity();
    j.block<2, 2>(2, 2).setIdentity();
    j.block<2, 2>(2, 4) = tau * Eigen::Matrix2d::Identity();
    const Eigen::Map<const Eigen::Matrix<double, 6, 1>> state(fit.state.data());
    value = j * state;
  }
  const double vx = value(2), vy = value(3);
  const double speed = std::hypot(vx, vy);
  const double z = TwoSidedZ(options.confidence);
  std::optional<double> sx, sy, svx, svy, sspeed, sheading;
  if (fit.covariance_ok) {
    const Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> c(fit.covariance.data());
    const Eigen::Matrix4d ct = j * c * j.transpose();
    sx = std::sqrt(std::max(0.0, ct(0, 0)));
    sy = std::sqrt(std::max(0.0, ct(1, 1)));
    svx = std::sqrt(std::max(0.0, ct(2, 2)));
    svy = std::sqrt(std::max(0.0, ct(3, 3)));
    const Eigen::Matrix2d cv = ct.block<2, 2>(2, 2);
    s.velocity_covariance = {cv(0, 0), cv(0, 1), cv(1, 0), cv(1, 1)};
    if (*sx > 0.0 && *sy > 0.0) {
      s.xy_correlation = std::clamp(ct(0, 1) / (*sx * *sy), -1.0, 1.0);
    }
    if (speed > 0.0) {
      // d|v|/dv = u, d(atan2)/dv = w / |v| with u = v/|v|, w = u turned 90 deg.
      const Eigen::Vector2d u(vx / speed, vy / speed), w(-vy / speed, vx / speed);
      sspeed = std::sqrt(std::max(0.0, u.dot(cv * u)));
      sheading = std::sqrt(std::max(0.0, w.dot(cv * w))) / speed;
    } else {
      sspeed = std::sqrt(std::max(0.0, cv.trace()));
    }
  } else {
    s.warnings.push_back("no valid covariance: uncertainties are not reported");
  }
  s.x_m = MakeEstimate(value(0), sx, z);
  s.y_m = MakeEstimate(value(1), sy, z);
  s.vx_mps = MakeEstimate(vx, svx, z);
  s.vy_mps = MakeEstimate(vy, svy, z);
  s.speed_mps = MakeEstimate(speed, sspeed, z);
  s.heading_rad = MakeEstimate(std::atan2(vy, vx), sheading, z);
  const double speed_sigma = sspeed.value_or(0.0);
  if (speed == 0.0 || speed < options.stationary_sigmas * speed_sigma) {
    s.heading_defined = false;
    s.heading_rad.sigma.reset();
    s.heading_rad.lower = s.heading_rad.upper = s.heading_rad.value;
    s.warnings.push_back("stationary: speed " +
                         core::FormatEstimate(s.speed_mps, 1.0, -1, /*ascii=*/true) +
                         " m/s is not significantly above 0, heading is undefined");
  }
  if (fit.points < 3) {
    s.warnings.push_back("fewer than 3 points: speed and heading are not over-determined");
  }
  const double margin = 1e-9 * std::max(1.0, std::abs(t_s));
  const double gap = t_s < fit.t_first_s ? fit.t_first_s - t_s : t_s - fit.t_last_s;
  if (gap > margin + options.extrapolation_warning_s) {
    s.warnings.push_back(Format("extrapolating %.3f s beyond the observed window [%.3f, %.3f] s",
                                gap, fit.t_first_s, fit.t_last_s));
  }
  return s;
}

}  // namespace crashlab::estimation
