// Identifying the robot's program: each hypothesis fitted to the whole track
// through the Braitenberg model, then ranked (identify.h).
#include "estimation/identify.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <utility>

#include "core/error.h"
#include "core/parallel.h"
#include "core/units.h"
#include "estimation/braitenberg_dynamics.h"
#include "estimation/ceres_setup.h"
#include "estimation/check.h"
#include "estimation/motion_fit.h"

namespace crashlab::estimation {

void IdentifyOptions::Check() const {
  internal::CheckPositionSigma("noise_sigma_m", noise_sigma_m, "estimated");
  internal::CheckField(noise_floor_m >= 0.0 && noise_floor_m <= kMaxPositionSigmaM, "noise_floor_m",
                       noise_floor_m, "a noise floor from 0 to 1 m");
  internal::CheckField(model_error_m >= 0.0 && model_error_m <= kMaxPositionSigmaM, "model_error_m",
                       model_error_m, "a model error from 0 to 1 m");
  internal::CheckField(tie_chi2 >= 0.0 && tie_chi2 <= 1e6, "tie_chi2", tie_chi2,
                       "a chi-square from 0 to 1e6");
  internal::CheckField(max_iterations >= 1, "max_iterations", max_iterations, "at least 1");
}

std::vector<ControllerHypothesis> StandardHypotheses() {
  using core::ControllerKind;
  std::vector<ControllerHypothesis> h;
  for (ControllerKind kind : {ControllerKind::kLove, ControllerKind::kFear,
                              ControllerKind::kAggression, ControllerKind::kExplorer}) {
    core::ControllerSpec c;
    c.kind = kind;
    h.push_back({core::ControllerName(kind), c, false});
  }
  core::ControllerSpec none;
  none.kind = ControllerKind::kNone;
  none.pwm = 255;
  h.push_back({"none", none, true});
  core::ControllerSpec custom;
  custom.kind = ControllerKind::kCustom;
  h.push_back({"custom", custom, true});
  return h;
}

namespace {

using internal::RobotDynamics;

// Two programs command the same along a path within this [PWM counts]: 2 %
// of full scale, the smooth model's accuracy against the robot's integer
// PWM, its ADC noise and its controller's 5 ms loop.
constexpr double kSameCommandsPwm = 5.0;

int ProgramSize(const ControllerHypothesis& h) {
  if (!h.fit_program) return 0;
  if (h.controller.kind == core::ControllerKind::kNone) return 1;
  if (h.controller.kind == core::ControllerKind::kCustom) return 6;
  return 0;
}

// The robot cruising at the first point with pose (x, y, theta), integrated
// through the first `count` points: whitened position residuals.
struct TrackResidual {
  const RobotDynamics* robot;
  const std::vector<TrackPoint>* track;
  const std::vector<double>* inv_sigma;
  std::size_t count;

  template <typename T>
  bool Evaluate(const T* pose, const T* scale, const T* program, T* residual) const {
    T s[internal::kRobotStateSize] = {pose[0], pose[1], pose[2], T(0.0), T(0.0)};
    const std::array<T, 2> cruise = robot->Cruising(s, scale[0], program);
    s[3] = cruise[0];
    s[4] = cruise[1];
    double t = (*track)[0].t_s;
    for (std::size_t i = 0; i < count; ++i) {
      const TrackPoint& p = (*track)[i];
      robot->Advance(s, scale[0], p.t_s - t, program);
      t = p.t_s;
      residual[2 * i] = (s[0] - p.x_m) * (*inv_sigma)[i];
      residual[2 * i + 1] = (s[1] - p.y_m) * (*inv_sigma)[i];
    }
    return true;
  }
};

struct FixedProgram : TrackResidual {
  template <typename T>
  bool operator()(const T* pose, const T* scale, T* residual) const {
    return Evaluate(pose, scale, static_cast<const T*>(nullptr), residual);
  }
};

struct FreeProgram : TrackResidual {
  template <typename T>
  bool operator()(const T* pose, const T* scale, const T* program, T* residual) const {
    return Evaluate(pose, scale, program, residual);
  }
};

// A hypothesis' parameters: pose at the first point, the motors' supply
// scale, and the program's own (ProgramSize).
struct Params {
  double pose[3] = {0.0, 0.0, 0.0};
  double scale = 1.0;
  std::vector<double> program;
};

struct Solution {
  Params params;
  double cost = 1e300;             // 0.5 sum of squared whitened residuals
  std::vector<double> residuals;   // whitened, every point
  std::vector<double> covariance;  // free parameters, in Names() order; empty: none
};

// The data of one identification, shared by every hypothesis' fit.
struct Problem {
  const core::Scenario* world;
  const core::VehicleSpec* vehicle;
  const std::vector<TrackPoint>* track;
  std::vector<double> inv_sigma;
  const IdentifyOptions* options;
};

// The bounds of a hypothesis' parameters after the pose: the supply scale,
// or the program's (PWM counts; else PWM per reading count, then biases).
std::vector<std::pair<double, double>> ProgramBounds(int program_size) {
  if (program_size == 0) return {{0.05, 10.0}};
  std::vector<std::pair<double, double>> b;
  for (int i = 0; i < program_size; ++i) {
    const bool bias = program_size == 1 || i >= 4;
    b.push_back({program_size == 1 ? 0.0 : (bias ? -1024.0 : -2.0),
                 bias ? (program_size == 1 ? 255.0 : 1024.0) : 2.0});
  }
  return b;
}

// Levenberg-Marquardt over the first `count` points from `start`; with
// `covariance`, also the free parameters' covariance at the solution.
Solution Solve(const Problem& pb, const RobotDynamics& robot, const ControllerHypothesis& h,
               const Params& start, std::size_t count, bool covariance) {
  Solution sol;
  sol.params = start;
  Params& p = sol.params;
  const int k = ProgramSize(h);
  const TrackResidual base{&robot, pb.track, &pb.inv_sigma, count};
  const int m = 2 * static_cast<int>(count);
  ceres::Problem problem;
  if (k == 0) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<FixedProgram, ceres::DYNAMIC, 3, 1>(
                                 new FixedProgram{base}, m),
                             nullptr, p.pose, &p.scale);
    problem.SetParameterLowerBound(&p.scale, 0, ProgramBounds(0)[0].first);
    problem.SetParameterUpperBound(&p.scale, 0, ProgramBounds(0)[0].second);
  } else {
    ceres::CostFunction* cost =
        k == 1 ? static_cast<ceres::CostFunction*>(
                     new ceres::AutoDiffCostFunction<FreeProgram, ceres::DYNAMIC, 3, 1, 1>(
                         new FreeProgram{base}, m))
               : new ceres::AutoDiffCostFunction<FreeProgram, ceres::DYNAMIC, 3, 1, 6>(
                     new FreeProgram{base}, m);
    problem.AddResidualBlock(cost, nullptr, p.pose, &p.scale, p.program.data());
    problem.SetParameterBlockConstant(&p.scale);
    const std::vector<std::pair<double, double>> bounds = ProgramBounds(k);
    for (int i = 0; i < k; ++i) {
      problem.SetParameterLowerBound(p.program.data(), i, bounds[i].first);
      problem.SetParameterUpperBound(p.program.data(), i, bounds[i].second);
    }
  }
  ceres::Solver::Options so = internal::SolverOptions(pb.options->max_iterations);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  sol.cost = summary.final_cost;
  if (!covariance) return sol;

  sol.residuals.resize(static_cast<std::size_t>(m));
  base.Evaluate(p.pose, &p.scale, k > 0 ? p.program.data() : nullptr, sol.residuals.data());
  // The covariance (J^T J)^-1 of the free parameters, where the track
  // determines them (J^T J well conditioned; scaled to unit diagonal).
  double* free_block = k > 0 ? p.program.data() : &p.scale;
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = {p.pose, free_block};
  ceres::CRSMatrix crs;
  double cost = 0.0;
  if (!problem.Evaluate(eo, &cost, nullptr, nullptr, &crs)) return sol;
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int i = crs.rows[r]; i < crs.rows[r + 1]; ++i) jac(r, crs.cols[i]) = crs.values[i];
  }
  const Eigen::MatrixXd jtj = jac.transpose() * jac;
  if (!jtj.allFinite()) return sol;
  const Eigen::VectorXd d = jtj.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled = d.asDiagonal() * jtj * d.asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  if (sv.size() == 0 || !(sv(sv.size() - 1) > 1e-10 * sv(0))) return sol;
  const Eigen::MatrixXd inv =
      d.asDiagonal() * svd.solve(Eigen::MatrixXd::Identity(sv.size(), sv.size())) * d.asDiagonal();
  sol.covariance.assign(inv.data(), inv.data() + inv.size());  // symmetric: order irrelevant
  return sol;
}

// The first guess of a hypothesis from the track's opening 0.3 s.
Params Guess(const Problem& pb, const RobotDynamics& robot, const ControllerHypothesis& h,
             const core::VehicleTrack& vt, const std::string& source) {
  std::vector<TrackPoint> window;
  for (const TrackPoint& p : *pb.track) {
    if (p.t_s - pb.track->front().t_s <= 0.3 || window.size() < 3) window.push_back(p);
  }
  MotionFitOptions fo;
  fo.noise_sigma_m = 0.002;
  const MotionFitResult cv = FitMotion(window, source, fo);
  const MotionState s = StateAt(cv.constant_velocity, pb.track->front().t_s, fo);
  Params p;
  p.pose[0] = s.x_m.value;
  p.pose[1] = s.y_m.value;
  p.pose[2] = std::atan2(s.vy_mps.value, s.vx_mps.value);
  if (!s.heading_defined) {
    p.pose[2] = !vt.heading_rad.empty() && std::isfinite(vt.heading_rad.front())
                    ? vt.heading_rad.front()
                    : pb.vehicle->start.heading_rad;
  }
  const double speed = s.speed_mps.value;
  const int k = ProgramSize(h);
  if (k == 0) {
    const double unit = robot.Cruising(p.pose, 1.0)[0];
    p.scale = unit > 1e-6 ? std::clamp(speed / unit, 0.05, 10.0) : 1.0;
  } else if (k == 1) {
    // The constant PWM whose cruising speed is the observed one.
    double best = 1e300;
    for (int pwm = 0; pwm <= 255; pwm += 5) {
      const double program[6] = {static_cast<double>(pwm)};  // sized as custom's: one Pwm()
      const double err = std::abs(robot.Cruising(p.pose, 1.0, program)[0] - speed);
      if (err < best) {
        best = err;
        p.program = {static_cast<double>(pwm)};
      }
    }
  }
  return p;
}

// The named controller as custom gains and bias (what MeanPwm computes),
// times the supply scale it was fitted with: the same motion.
std::vector<double> AsCustomProgram(const core::ControllerSpec& c, double scale,
                                    const std::vector<double>& program) {
  using core::ControllerKind;
  const double k = 255.0 / 1023.0;
  std::vector<double> g;  // g_ll, g_lr, g_rl, g_rr, b_l, b_r
  switch (c.kind) {
    case ControllerKind::kLove:
      g = {-k, 0, 0, -k, 256, 256};
      break;
    case ControllerKind::kExplorer:
      g = {0, -k, -k, 0, 256, 256};
      break;
    case ControllerKind::kFear:
      g = {k, 0, 0, k, 0, 0};
      break;
    case ControllerKind::kAggression:
      g = {0, k, k, 0, 0, 0};
      break;
    case ControllerKind::kNone: {
      const double pwm = program.empty() ? c.pwm : program[0];
      g = {0, 0, 0, 0, pwm + 0.5, pwm + 0.5};
      break;
    }
    case ControllerKind::kCustom:
      g = program.size() == 6 ? program
                              : std::vector<double>{c.gains[0][0], c.gains[0][1], c.gains[1][0],
                                                    c.gains[1][1], c.bias[0],     c.bias[1]};
      break;
  }
  for (double& x : g) x *= scale;
  return g;
}

// Continuation: the first 30 %, then 60 %, then all of the track's duration,
// each stage from the one before.
Solution FitStaged(const Problem& pb, const RobotDynamics& robot, const ControllerHypothesis& h,
                   Params start, bool staged = true) {
  const std::vector<TrackPoint>& track = *pb.track;
  const double t0 = track.front().t_s, span = track.back().t_s - t0;
  for (double fraction : {0.3, 0.6}) {
    if (!staged) break;
    std::size_t count = 0;
    while (count < track.size() && track[count].t_s - t0 <= fraction * span) ++count;
    if (count < 10) continue;
    start = Solve(pb, robot, h, start, count, false).params;
  }
  return Solve(pb, robot, h, start, track.size(), true);
}

std::vector<std::string> ParameterNames(const ControllerHypothesis& h) {
  std::vector<std::string> names = {"x_m", "y_m", "heading_deg"};
  switch (ProgramSize(h)) {
    case 0:
      names.push_back("supply_scale");
      break;
    case 1:
      names.push_back("pwm");
      break;
    default:
      for (const char* n : {"g_left_from_left", "g_left_from_right", "g_right_from_left",
                            "g_right_from_right", "bias_left", "bias_right"}) {
        names.push_back(n);
      }
  }
  return names;
}

// How much the residuals' slow drift inflates the variance of their sum:
// b var(mean of b neighbours) / var(one), the blocks `block` points long, x
// and y apart (batch means), at least 1. White noise gives 1; the smooth
// model's own error, which drifts over seconds, gives more: its frames are
// not independent evidence.
double DriftInflation(const std::vector<double>& r, std::size_t block) {
  const std::size_t points = r.size() / 2;
  if (block < 2 || points < 2 * block) return 1.0;
  double raw = 0.0, means = 0.0;
  int blocks = 0;
  for (double x : r) raw += x * x;
  raw /= static_cast<double>(r.size());
  for (int axis = 0; axis < 2; ++axis) {
    for (std::size_t b = 0; b + block <= points; b += block) {
      double sum = 0.0;
      for (std::size_t i = b; i < b + block; ++i) sum += r[2 * i + axis];
      means += std::pow(sum / static_cast<double>(block), 2);
      ++blocks;
    }
  }
  means /= blocks;
  return raw > 0.0 ? std::max(1.0, static_cast<double>(block) * means / raw) : 1.0;
}

// Upper tail of the chi-square distribution with `dof` degrees of freedom:
// the regularised gamma Q(dof / 2, x / 2), by series or continued fraction.
double ChiSquareUpperTail(double x, int dof) {
  if (x <= 0.0) return 1.0;
  const double a = 0.5 * dof, z = 0.5 * x;
  const double log_prefix = a * std::log(z) - z - std::lgamma(a);
  if (z < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 500 && std::abs(term) > 1e-15 * std::abs(sum); ++n) {
      term *= z / (a + n);
      sum += term;
    }
    return std::clamp(1.0 - sum * std::exp(log_prefix), 0.0, 1.0);
  }
  // Lentz's continued fraction for Q.
  double b = z + 1.0 - a, c = 1e300, d = 1.0 / b, f = d;
  for (int n = 1; n < 500; ++n) {
    const double an = -n * (n - a);
    b += 2.0;
    d = an * d + b;
    d = std::abs(d) < 1e-300 ? 1e-300 : d;
    c = b + an / c;
    c = std::abs(c) < 1e-300 ? 1e-300 : c;
    d = 1.0 / d;
    const double delta = d * c;
    f *= delta;
    if (std::abs(delta - 1.0) < 1e-15) break;
  }
  return std::clamp(std::exp(log_prefix) * f, 0.0, 1.0);
}

// Each hypothesis fitted: the others side by side, then custom from each of
// them (as gains and bias), so that the general map starts where a named
// story already fits.
std::vector<Solution> FitAll(const Problem& pb, const core::VehicleTrack& vt,
                             const std::string& source,
                             const std::vector<ControllerHypothesis>& hypotheses) {
  std::vector<Solution> solutions(hypotheses.size());
  auto robot_of = [&](const ControllerHypothesis& h) {
    core::VehicleSpec v = *pb.vehicle;
    v.controller = h.controller;
    return RobotDynamics(v, pb.world->lights, pb.world->floor_friction);
  };
  auto is_custom = [](const ControllerHypothesis& h) { return ProgramSize(h) == 6; };
  std::vector<std::size_t> simple, general;
  for (std::size_t i = 0; i < hypotheses.size(); ++i) {
    (is_custom(hypotheses[i]) ? general : simple).push_back(i);
  }
  core::ParallelFor(simple.size(), 0, [&](std::size_t j) {
    const ControllerHypothesis& h = hypotheses[simple[j]];
    const RobotDynamics robot = robot_of(h);
    solutions[simple[j]] = FitStaged(pb, robot, h, Guess(pb, robot, h, vt, source));
  });
  // The custom starts: every simple fit as gains (a program like love but
  // lopsided is found from love, one like aggression from aggression), else
  // love and fear.
  std::vector<std::size_t> by_cost = simple;
  std::sort(by_cost.begin(), by_cost.end(),
            [&](std::size_t a, std::size_t b) { return solutions[a].cost < solutions[b].cost; });
  std::vector<Params> starts;
  for (std::size_t j = 0; j < by_cost.size(); ++j) {
    const Solution& s = solutions[by_cost[j]];
    Params p = s.params;
    p.program =
        AsCustomProgram(hypotheses[by_cost[j]].controller, s.params.scale, s.params.program);
    p.scale = 1.0;
    starts.push_back(p);
  }
  for (std::size_t i : general) {
    const ControllerHypothesis& h = hypotheses[i];
    const RobotDynamics robot = robot_of(h);
    std::vector<Params> from = starts;
    if (from.empty()) {
      const Params guess = Guess(pb, robot, h, vt, source);
      for (auto kind : {core::ControllerKind::kLove, core::ControllerKind::kFear}) {
        core::ControllerSpec c;
        c.kind = kind;
        Params p = guess;
        p.program = AsCustomProgram(c, 1.0, {});
        from.push_back(p);
      }
    }
    std::vector<Solution> tried(from.size());
    // A start from a whole-track fit needs no continuation.
    const bool staged = starts.empty();
    core::ParallelFor(from.size(), 0,
                      [&](std::size_t j) { tried[j] = FitStaged(pb, robot, h, from[j], staged); });
    solutions[i] = *std::min_element(tried.begin(), tried.end(),
                                     [](const auto& a, const auto& b) { return a.cost < b.cost; });
  }
  return solutions;
}

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[256];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

// One hypothesis' fit in the ranking's terms: its chi-square and BIC at the
// variance u2 of a whitened residual, its residuals in metres, its
// parameters with sigmas.
HypothesisFit Summarise(const Solution& s, const ControllerHypothesis& h, const Problem& pb,
                        double u2, double n_eff) {
  const std::vector<TrackPoint>& points = *pb.track;
  HypothesisFit f;
  f.hypothesis = h;
  f.fitted = std::isfinite(s.cost) && s.cost < 1e299;
  if (!f.fitted) f.not_fitted_reason = "the solver found no finite solution";
  f.parameters = 3 + std::max(1, ProgramSize(h));
  f.chi2 = f.fit_chi2 = 2.0 * s.cost / u2;
  f.bic = f.chi2 + f.parameters * std::log(n_eff);
  double sum2 = 0.0;
  for (std::size_t p = 0; p < points.size() && !s.residuals.empty(); ++p) {
    const double e = std::hypot(s.residuals[2 * p], s.residuals[2 * p + 1]) / pb.inv_sigma[p];
    sum2 += e * e;
    if (e > f.worst_residual_m) {
      f.worst_residual_m = e;
      f.worst_t_s = points[p].t_s;
      f.worst_x_m = points[p].x_m;
      f.worst_y_m = points[p].y_m;
    }
  }
  f.rms_residual_m = std::sqrt(sum2 / static_cast<double>(points.size()));
  for (std::size_t p = 0; p < points.size() && f.fitted && !s.residuals.empty(); ++p) {
    f.path_t_s.push_back(points[p].t_s);
    f.path_x_m.push_back(points[p].x_m + s.residuals[2 * p] / pb.inv_sigma[p]);
    f.path_y_m.push_back(points[p].y_m + s.residuals[2 * p + 1] / pb.inv_sigma[p]);
  }
  const std::vector<std::string> names = ParameterNames(h);
  std::vector<double> values = {s.params.pose[0], s.params.pose[1],
                                std::remainder(s.params.pose[2], 2 * std::numbers::pi)};
  if (ProgramSize(h) == 0) values.push_back(s.params.scale);
  values.insert(values.end(), s.params.program.begin(), s.params.program.end());
  const std::size_t dim = values.size();
  const double z = TwoSidedZ(0.95);
  for (std::size_t j = 0; j < dim; ++j) {
    std::optional<double> sigma;
    if (s.covariance.size() == dim * dim && s.covariance[j * dim + j] >= 0.0) {
      sigma = std::sqrt(s.covariance[j * dim + j] * u2);
    }
    const double unit = j == 2 ? core::kDegPerRad : 1.0;
    if (sigma) *sigma *= unit;
    f.values.emplace_back(names[j], MakeEstimate(values[j] * unit, sigma, z));
  }
  const std::vector<std::pair<double, double>> bounds = ProgramBounds(ProgramSize(h));
  for (std::size_t j = 3; j < dim && f.fitted; ++j) {
    const auto [lo, hi] = bounds[j - 3];
    if (std::fabs(values[j] - lo) <= 1e-6 * (hi - lo) ||
        std::fabs(values[j] - hi) <= 1e-6 * (hi - lo)) {
      f.at_bound.push_back(names[j]);
    }
  }
  return f;
}

// The largest difference along `custom`'s fitted path between its commands
// and `simple`'s (times its supply scale, or at its fitted PWM) [counts].
double CommandGap(const Problem& pb, const ControllerHypothesis& simple, const Solution& ss,
                  const ControllerHypothesis& custom, const Solution& cs) {
  auto robot_of = [&](const ControllerHypothesis& h) {
    core::VehicleSpec v = *pb.vehicle;
    v.controller = h.controller;
    return RobotDynamics(v, pb.world->lights, pb.world->floor_friction);
  };
  const RobotDynamics rc = robot_of(custom), rs = robot_of(simple);
  const double* program_s = ss.params.program.empty() ? nullptr : ss.params.program.data();
  const double scale_s = ProgramSize(simple) == 0 ? ss.params.scale : 1.0;
  double s[internal::kRobotStateSize] = {cs.params.pose[0], cs.params.pose[1], cs.params.pose[2],
                                         0.0, 0.0};
  const std::array<double, 2> cruise = rc.Cruising(s, 1.0, cs.params.program.data());
  s[3] = cruise[0];
  s[4] = cruise[1];
  double gap = 0.0, t = pb.track->front().t_s;
  for (const TrackPoint& p : *pb.track) {
    rc.Advance(s, 1.0, p.t_s - t, cs.params.program.data());
    t = p.t_s;
    const std::array<double, 2> a = rc.Pwm(s, cs.params.program.data()), b = rs.Pwm(s, program_s);
    for (int side = 0; side < 2; ++side) gap = std::max(gap, std::abs(a[side] - scale_s * b[side]));
  }
  return gap;
}

bool IsCustom(const HypothesisFit& f) {
  return f.hypothesis.fit_program && f.hypothesis.controller.kind == core::ControllerKind::kCustom;
}

// Weights from the BICs, the ranking, the ties and the test against custom.
void Rank(Identification* id, const IdentifyOptions& options) {
  std::vector<HypothesisFit>& r = id->ranking;
  std::stable_sort(r.begin(), r.end(), [](const HypothesisFit& a, const HypothesisFit& b) {
    if (a.fitted != b.fitted) return a.fitted;
    return a.bic < b.bic;
  });
  double total = 0.0;
  for (HypothesisFit& f : r) {
    f.weight = f.fitted ? std::exp(-0.5 * (f.bic - r.front().bic)) : 0.0;
    total += f.weight;
  }
  for (HypothesisFit& f : r) f.weight /= total;

  const HypothesisFit* simple = nullptr;  // the best other than custom
  const HypothesisFit* custom = nullptr;
  double simple_chi2 = 1e300;
  for (const HypothesisFit& f : r) {
    if (!f.fitted) continue;
    if (IsCustom(f)) {
      if (!custom) custom = &f;
    } else {
      if (!simple) simple = &f;
      simple_chi2 = std::min(simple_chi2, f.chi2);
    }
  }
  for (const HypothesisFit& f : r) {
    if (f.fitted && !IsCustom(f) && f.chi2 - simple_chi2 <= options.tie_chi2) {
      id->ties.push_back(f.hypothesis.label);
    }
  }
  if (id->ties.size() < 2) id->ties.clear();
  if (!id->ties.empty()) {
    std::string names;
    for (const std::string& t : id->ties) names += (names.empty() ? "" : ", ") + t;
    id->warnings.push_back(
        "tie: " + names + " explain the track equally well (chi-square within " +
        Format("%.1f", options.tie_chi2) +
        "); the footage cannot tell them apart. An experiment that would: crashlab experiment "
        "--scenario SCENARIO --hypotheses " +
        [&] {
          std::string list;
          for (const std::string& t : id->ties) list += (list.empty() ? "" : ",") + t;
          return list;
        }());
  }
  auto test = [&](const HypothesisFit& h) {
    LikelihoodRatioTest t;
    t.simple = h.hypothesis.label;
    t.statistic = std::max(0.0, h.fit_chi2 - custom->fit_chi2);
    t.dof = custom->parameters - h.parameters;
    t.p_value = t.dof > 0 ? ChiSquareUpperTail(t.statistic, t.dof) : 1.0;
    t.verdict = t.p_value >= 0.01
                    ? t.simple + " explains the track as well as the general map (p = " +
                          Format("%.2g", t.p_value) + "): the simple story is enough"
                    : "the general map explains the track better than " + t.simple +
                          " (p = " + Format("%.2g", t.p_value) +
                          "): something else is going on; see custom's fitted gains";
    return t;
  };
  if (simple && custom) {
    id->against_custom = test(*simple);
    // A rejection where custom commands what the simple story commands
    // along the path is the smooth model's own error speaking, not another
    // program: say so.
    LikelihoodRatioTest& t = *id->against_custom;
    if (t.p_value < 0.01 && id->command_gap_pwm <= kSameCommandsPwm) {
      t.verdict = "the general map fits a little better than " + t.simple +
                  " (p = " + Format("%.2g", t.p_value) + "), but along the path it commands what " +
                  t.simple + " does within " + Format("%.1f", id->command_gap_pwm) +
                  " PWM counts: the smooth model's own error, not another program";
    }
  }
  for (const HypothesisFit& f : r) {
    if (f.hypothesis.student && f.fitted && custom && !IsCustom(f)) {
      id->student_against_custom = test(f);
    }
  }
  // Error bars missing where they are read: the first's, and custom's gains.
  std::vector<const HypothesisFit*> read = {&r.front()};
  if (custom != nullptr && custom != &r.front()) read.push_back(custom);
  for (const HypothesisFit* f : read) {
    if (f->fitted && f->values.size() > 3 && !f->values[3].second.sigma) {
      id->warnings.push_back(f->hypothesis.label +
                             ": no error bars; the track does not determine its parameters (the "
                             "readings hardly vary along it, or a parameter has no effect)");
    }
  }
  if (r.front().fitted && r.front().weight < 0.9 && id->ties.empty()) {
    id->warnings.push_back("no hypothesis is clearly best (the first has weight " +
                           Format("%.2f", r.front().weight) + ")");
  }
}

}  // namespace

namespace {

// The track without its trailing rest: once the robot has stopped for good,
// the frames after show only where static friction (which the smooth model
// lacks: it creeps where the robot stands) holds it. Half a second of rest is
// kept. Empty `note` when nothing was left out.
std::vector<TrackPoint> WithoutTrailingRest(const std::vector<TrackPoint>& points,
                                            std::string* note) {
  // The tracking noise from the second differences (robust: their median).
  std::vector<double> d2;
  for (std::size_t i = 1; i + 1 < points.size(); ++i) {
    d2.push_back(std::hypot(points[i + 1].x_m - 2 * points[i].x_m + points[i - 1].x_m,
                            points[i + 1].y_m - 2 * points[i].y_m + points[i - 1].y_m));
  }
  std::nth_element(d2.begin(), d2.begin() + d2.size() / 2, d2.end());
  const double noise = d2.empty() ? 0.0 : d2[d2.size() / 2] / std::sqrt(6.0);
  const double reach = 0.002 + 5.0 * noise;
  const TrackPoint& last = points.back();
  std::size_t rest = points.size() - 1;  // the first point of the final rest
  while (rest > 0 &&
         std::hypot(points[rest - 1].x_m - last.x_m, points[rest - 1].y_m - last.y_m) < reach) {
    --rest;
  }
  const double keep_until = points[rest].t_s + 0.5;
  if (last.t_s - keep_until < 1.0) return points;
  std::vector<TrackPoint> kept;
  for (const TrackPoint& p : points) {
    if (p.t_s <= keep_until) kept.push_back(p);
  }
  if (kept.size() < 10) return points;
  *note = Format(
      "the robot is at rest from t = %.2f s: the frames after %.2f s are left out "
      "(where it stands tells its program nothing more)",
      points[rest].t_s, keep_until);
  return kept;
}

}  // namespace

Identification IdentifyController(const core::Scenario& world, const core::VehicleTrack& track,
                                  const std::string& source,
                                  const std::vector<ControllerHypothesis>& hypotheses,
                                  const IdentifyOptions& options) {
  options.Check();
  const int first_line = track.points.empty() ? 0 : track.points.front().line;
  const core::VehicleSpec* vehicle = nullptr;
  for (const core::VehicleSpec& v : world.vehicles) {
    if (v.name == track.name) vehicle = &v;
  }
  if (vehicle == nullptr) {
    throw core::InputError(source, first_line, "vehicle",
                           "track of '" + track.name + "', which the scenario does not name");
  }
  if (world.lights.empty()) {
    throw core::InputError(source, 0, "lights",
                           "the scenario has no lamps: a Braitenberg robot's program shows only "
                           "in how it answers light (add `lights:` as the footage was staged)");
  }
  if (track.points.size() < 10) {
    throw core::InputError(source, first_line, "vehicle",
                           "'" + track.name + "' has " + std::to_string(track.points.size()) +
                               " points: identification needs at least 10");
  }
  if (hypotheses.empty()) throw core::InputError(source, 0, "hypotheses", "none given");
  for (const TrackPoint& p : track.points) internal::CheckTrackPoint(p, source);

  Identification id;
  std::string rest_note;
  const std::vector<TrackPoint> points = WithoutTrailingRest(track.points, &rest_note);
  if (!rest_note.empty()) id.warnings.push_back(rest_note);
  Problem pb{&world, vehicle, &points, {}, &options};
  bool known_noise = true;
  std::vector<double> sigmas;
  for (const TrackPoint& p : points) {
    const double sigma = p.sigma_m > 0.0 ? p.sigma_m : options.noise_sigma_m;
    known_noise = known_noise && sigma > 0.0;
    sigmas.push_back(sigma);
  }
  for (double sigma : sigmas) pb.inv_sigma.push_back(known_noise ? 1.0 / sigma : 1.0);
  const std::vector<Solution> solutions = FitAll(pb, track, source, hypotheses);

  id.vehicle = track.name;
  id.points = static_cast<int>(points.size());
  id.t0_s = points.front().t_s;
  id.t1_s = points.back().t_s;
  // The variance of a whitened residual (metres where the noise is unknown):
  // the best fit's reduced chi-square, never below the noise the rows give
  // (or the floor), plus the smooth model's own error.
  const double n = 2.0 * id.points;
  std::size_t best = 0;
  for (std::size_t i = 0; i < solutions.size(); ++i) {
    if (solutions[i].cost < solutions[best].cost) best = i;
  }
  const int k_best = 3 + std::max(1, ProgramSize(hypotheses[best]));
  const double reduced = 2.0 * solutions[best].cost / std::max(1.0, n - k_best);
  std::vector<double> sorted = sigmas;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double unit_m = known_noise ? sorted[sorted.size() / 2] : 1.0;  // a whitened unit [m]
  const double noise2 =
      known_noise ? std::max(1.0, reduced) : std::max(reduced, std::pow(options.noise_floor_m, 2));
  const double model2 = std::pow(options.model_error_m / unit_m, 2);
  // Blocks of half a second.
  const double span = points.back().t_s - points.front().t_s;
  const std::size_t block = static_cast<std::size_t>(
      std::lround(0.5 * static_cast<double>(points.size() - 1) / std::max(span, 1e-9)));
  // Measured on the best hypothesis other than custom: custom's freedom
  // absorbs part of the drift that is to be weighed.
  std::size_t best_simple = best;
  for (std::size_t i = 0; i < solutions.size(); ++i) {
    if (ProgramSize(hypotheses[i]) < 6 && (ProgramSize(hypotheses[best_simple]) == 6 ||
                                           solutions[i].cost < solutions[best_simple].cost)) {
      best_simple = i;
    }
  }
  id.correlation_factor = DriftInflation(solutions[best_simple].residuals, block);
  id.noise_sigma_m = std::sqrt(noise2) * unit_m;
  const double u2 = (noise2 + model2) * id.correlation_factor;
  const double n_eff = n / id.correlation_factor;
  for (std::size_t i = 0; i < solutions.size(); ++i) {
    id.ranking.push_back(Summarise(solutions[i], hypotheses[i], pb, u2, n_eff));
  }
  std::optional<std::size_t> simple, custom;
  for (std::size_t i = 0; i < solutions.size(); ++i) {
    if (!id.ranking[i].fitted) continue;
    if (ProgramSize(hypotheses[i]) == 6) {
      if (!custom) custom = i;
    } else if (!simple || id.ranking[i].bic < id.ranking[*simple].bic) {
      simple = i;
    }
  }
  if (simple && custom) {
    id.command_gap_pwm = CommandGap(pb, hypotheses[*simple], solutions[*simple],
                                    hypotheses[*custom], solutions[*custom]);
    // Where custom commands along its path what the best other story
    // commands, its better fit is the smooth model's own error, no evidence
    // against that story: its chi-square is taken as the story's, and its
    // BIC pays for its five more parameters.
    HypothesisFit& c = id.ranking[*custom];
    const HypothesisFit& s = id.ranking[*simple];
    if (id.command_gap_pwm <= kSameCommandsPwm && c.chi2 < s.chi2) {
      c.bic += s.chi2 - c.chi2;
      c.chi2 = s.chi2;
    }
  }
  Rank(&id, options);
  return id;
}

}  // namespace crashlab::estimation
