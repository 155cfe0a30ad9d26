// Motion-model fits: Jacobians of the residuals, efficiency against the
// Cramér–Rao bound, honest sigmas, model selection, observability warnings.
#include "estimation/motion_fit.h"

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/random.h"
#include "estimation/ceres_setup.h"
#include "estimation/motion_costs.h"
#include "estimation/sim_fit_layout.h"

namespace crashlab::estimation {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(MotionFit, DefaultOptionsAreValid) { EXPECT_NO_THROW(MotionFitOptions{}.Check()); }

void ExpectBadField(const MotionFitOptions& o, const std::string& field) {
  try {
    o.Check();
    ADD_FAILURE() << "no InputError for " << field;
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

// Every double field must be finite, not only in range; a noise sigma is 0
// (estimate) or within [1e-7, 1] m.
TEST(MotionFit, BadOptionsNameTheirField) {
  for (double sigma : {double{NAN}, double{INFINITY}, -0.001, 1e-200, 2.0}) {
    MotionFitOptions o;
    o.noise_sigma_m = sigma;
    ExpectBadField(o, "noise_sigma_m");
  }
  MotionFitOptions o;
  o.noise_sigma_m = kMinPositionSigmaM;
  EXPECT_NO_THROW(o.Check());
  o.noise_sigma_m = kMaxPositionSigmaM;
  EXPECT_NO_THROW(o.Check());
  o = {};
  o.huber_sigmas = INFINITY;
  ExpectBadField(o, "huber_sigmas");
  o = {};
  o.confidence = NAN;
  ExpectBadField(o, "confidence");
  o = {};
  o.stationary_sigmas = INFINITY;
  ExpectBadField(o, "stationary_sigmas");
  o = {};
  o.extrapolation_warning_s = NAN;
  ExpectBadField(o, "extrapolation_warning_s");
  o = {};
  o.max_iterations = 0;
  ExpectBadField(o, "max_iterations");
  for (double p : {double{NAN}, 0.0, -0.1, 1.5}) {
    o = {};
    o.acceleration_false_alarm = p;
    ExpectBadField(o, "acceleration_false_alarm");
  }
  o.acceleration_false_alarm = 1.0;  // BIC alone
  EXPECT_NO_THROW(o.Check());
}

std::vector<TrackPoint> StraightTrack(int n) {
  std::vector<TrackPoint> track;
  core::Rng rng(3, core::RandomStream::kMonteCarlo, 0);
  for (int i = 0; i < n; ++i) {
    const double t = 0.1 * i;
    track.push_back({t, 0.3 * t + 0.001 * rng.Normal(), 0.001 * rng.Normal(), 0.0, i + 2});
  }
  return track;
}

// A noise sigma of 1e-200 m whitened the residuals past what doubles hold
// (NaN), and Ceres' covariance, which does not check, died in the SVD of the
// NaN Jacobian. It is an InputError where it enters: the option, or a
// point's sigma_m (naming its line).
TEST(MotionFit, TinyNoiseSigmaIsAnInputError) {
  const std::vector<TrackPoint> track = StraightTrack(10);
  MotionFitOptions options;
  options.noise_sigma_m = 1e-200;
  EXPECT_THROW(FitMotion(track, "tracks.csv", options), core::InputError);
  std::vector<TrackPoint> tiny = track;
  tiny[4].sigma_m = 1e-200;
  try {
    FitMotion(tiny, "tracks.csv");
    ADD_FAILURE() << "no InputError for sigma_m 1e-200";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "tracks.csv");
    EXPECT_EQ(e.line(), 6);
    EXPECT_EQ(e.field(), "sigma_m");
  }
}

// A residual whose Jacobian is NaN at the parameters.
struct NanJacobianResidual {
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    using std::sqrt;
    residual[0] = sqrt(x[0]);  // d/dx at 0 is infinite, and 0 * inf is NaN
    residual[1] = x[0] * T(0.0);
    return true;
  }
};

// Ceres' covariance takes whatever Jacobian it evaluates (its dense SVD of a
// NaN one crashes); internal::ComputeCovariance looks first and declines.
TEST(MotionFit, CovarianceOfANonFiniteJacobianIsDeclined) {
  double x[1] = {0.0};
  ceres::Problem problem;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<NanJacobianResidual, 2, 1>(new NanJacobianResidual), nullptr,
      x);
  ceres::Covariance covariance(internal::CovarianceOptions());
  EXPECT_EQ(internal::ComputeCovariance({{x, x}}, &problem, &covariance),
            internal::CovarianceOutcome::kNoFiniteJacobian);
  x[0] = 4.0;  // finite there: computed
  EXPECT_EQ(internal::ComputeCovariance({{x, x}}, &problem, &covariance),
            internal::CovarianceOutcome::kComputed);
}

// A linear residual with a fixed Jacobian (row-major, 9 columns) over three
// blocks of 4, 4 and 1 values: the simulation fit's shape (two starts and a
// restitution).
class FixedJacobianCost : public ceres::CostFunction {
 public:
  explicit FixedJacobianCost(std::vector<double> jacobian) : jacobian_(std::move(jacobian)) {
    set_num_residuals(static_cast<int>(jacobian_.size() / 9));
    *mutable_parameter_block_sizes() = {4, 4, 1};
  }
  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const int rows = num_residuals();
    const int start[3] = {0, 4, 8}, size[3] = {4, 4, 1};
    for (int r = 0; r < rows; ++r) {
      residuals[r] = 0.0;
      for (int b = 0; b < 3; ++b) {
        for (int i = 0; i < size[b]; ++i) {
          const double j = jacobian_[static_cast<std::size_t>(9 * r + start[b] + i)];
          residuals[r] += j * p[b][i];
          if (jacobians != nullptr && jacobians[b] != nullptr) jacobians[b][r * size[b] + i] = j;
        }
      }
    }
    return true;
  }

 private:
  std::vector<double> jacobian_;
};

// The covariance of FixedJacobianCost's problem with its blocks at `blocks`,
// in block order.
std::vector<double> CovarianceWithBlocksAt(const std::vector<double>& jacobian,
                                           const std::vector<double*>& blocks, bool checked) {
  ceres::Problem problem;
  problem.AddResidualBlock(new FixedJacobianCost(jacobian), nullptr, blocks);
  ceres::Covariance covariance(internal::CovarianceOptions(/*pseudo_inverse=*/true));
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    for (std::size_t j = i; j < blocks.size(); ++j) pairs.emplace_back(blocks[i], blocks[j]);
  }
  const bool computed = checked ? internal::ComputeCovariance(pairs, &problem, &covariance) ==
                                      internal::CovarianceOutcome::kComputed
                                : covariance.Compute(pairs, &problem);
  std::vector<double> full(81, 0.0);
  const std::vector<const double*> in_order(blocks.begin(), blocks.end());
  EXPECT_TRUE(computed && covariance.GetCovarianceMatrix(in_order, full.data()));
  return full;
}

// Ceres' covariance orders the Jacobian's columns by the parameter blocks'
// addresses, and the SVD of the same columns in another order differs in
// the last bits. The simulation fit's blocks lived in separate heap
// allocations, whose order depends on the heap's history (which thread
// allocated them, what was freed before), so its sigmas differed in the last
// digit between --jobs values and between runs. ComputeCovariance now takes
// blocks only at increasing addresses, as ContiguousBlocks lays them out.
TEST(MotionFit, CovarianceNeedsBlocksAtIncreasingAddresses) {
  core::Rng rng(26, core::RandomStream::kMonteCarlo);
  std::vector<double> jacobian(40 * 9);
  for (std::size_t k = 0; k < jacobian.size(); ++k) {
    // Nearly collinear columns, badly scaled, as a fit's are.
    jacobian[k] = (1.0 + 1e-3 * rng.Normal()) * std::pow(10.0, static_cast<double>(k % 9) - 4.0);
  }
  const internal::ContiguousBlocks packed({{1, 2, 3, 4}, {5, 6, 7, 8}, {9}});
  const std::vector<double*>& in_order = packed.pointers();
  ASSERT_EQ(in_order.size(), 3u);
  EXPECT_EQ(in_order[1], in_order[0] + 4);
  EXPECT_EQ(in_order[2], in_order[1] + 4);
  EXPECT_EQ(in_order[1][3], 8.0);
  EXPECT_EQ(in_order[2][0], 9.0);
  const std::vector<double> forward = CovarianceWithBlocksAt(jacobian, in_order, true);

  // The same blocks at decreasing addresses: Ceres alone gives other bytes
  // (the cause), and ComputeCovariance refuses them.
  double buffer[9] = {};
  const std::vector<double*> reversed = {buffer + 5, buffer + 1, buffer};
  const std::vector<double> other = CovarianceWithBlocksAt(jacobian, reversed, false);
  EXPECT_NE(0, std::memcmp(forward.data(), other.data(), forward.size() * sizeof(double)));
  for (std::size_t k = 0; k < forward.size(); ++k) {
    EXPECT_NEAR(forward[k], other[k], 1e-9 * std::abs(forward[k])) << k;  // the same numbers
  }
  ceres::Problem problem;
  problem.AddResidualBlock(new FixedJacobianCost(jacobian), nullptr, reversed);
  ceres::Covariance covariance(internal::CovarianceOptions(/*pseudo_inverse=*/true));
  EXPECT_THROW(internal::ComputeCovariance({{buffer, buffer}}, &problem, &covariance),
               core::InternalError);
}

// (a) Autodiff Jacobians against Ceres' numerical differentiation (central).
TEST(MotionFit, ResidualJacobiansMatchCentralDifferences) {
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-6;
  core::Rng rng(7, core::RandomStream::kMonteCarlo, 900);
  for (int trial = 0; trial < 20; ++trial) {
    const double tau = 2.0 * rng.Normal();
    const double x = rng.Normal(), y = rng.Normal(), inv_sigma = 1.0 / (0.001 + rng.Uniform());
    double p0[2] = {rng.Normal(), rng.Normal()}, v[2] = {rng.Normal(), rng.Normal()},
           a[2] = {rng.Normal(), rng.Normal()};
    {
      ceres::AutoDiffCostFunction<internal::ConstantVelocityResidual, 2, 2, 2> cost(
          new internal::ConstantVelocityResidual{tau, x, y, inv_sigma});
      const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
      ceres::GradientChecker checker(&cost, no_manifolds, nd);
      ceres::GradientChecker::ProbeResults results;
      const double* params[] = {p0, v};
      EXPECT_TRUE(checker.Probe(params, 1e-7, &results)) << results.error_log;
      EXPECT_LT(results.maximum_relative_error, 1e-7);
    }
    {
      ceres::AutoDiffCostFunction<internal::ConstantAccelerationResidual, 2, 2, 2, 2> cost(
          new internal::ConstantAccelerationResidual{tau, x, y, inv_sigma});
      const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
      ceres::GradientChecker checker(&cost, no_manifolds, nd);
      ceres::GradientChecker::ProbeResults results;
      const double* params[] = {p0, v, a};
      EXPECT_TRUE(checker.Probe(params, 1e-7, &results)) << results.error_log;
      EXPECT_LT(results.maximum_relative_error, 1e-7);
    }
  }
}

struct Truth {
  double x0_m = 0.2, y0_m = -0.1;  // at t = t0
  double speed_mps = 0.3;
  double heading_rad = 35.0 * kPi / 180.0;
  double accel_mps2 = 0.0;  // along the heading
};

// N points at 30 fps from t0 = 0.5 s, Gaussian noise per axis.
std::vector<TrackPoint> SyntheticTrack(const Truth& truth, int n, double noise_m, core::Rng& rng) {
  const double dt = 1.0 / 30.0, t0 = 0.5;
  std::vector<TrackPoint> track;
  for (int k = 0; k < n; ++k) {
    const double tau = k * dt;
    const double along = truth.speed_mps * tau + 0.5 * truth.accel_mps2 * tau * tau;
    TrackPoint p;
    p.t_s = t0 + tau;
    p.x_m = truth.x0_m + along * std::cos(truth.heading_rad) + noise_m * rng.Normal();
    p.y_m = truth.y0_m + along * std::sin(truth.heading_rad) + noise_m * rng.Normal();
    p.line = k + 2;
    track.push_back(p);
  }
  return track;
}

struct MonteCarloStats {
  double speed_rmse = 0.0, heading_rmse = 0.0;
  double mean_speed_sigma = 0.0, mean_heading_sigma = 0.0;
  double speed_coverage = 0.0;  // fraction of trials with the truth inside the 95% interval
};

MonteCarloStats RunMonteCarlo(int n, int trials, const MotionFitOptions& options,
                              std::uint64_t seed) {
  const Truth truth;
  MonteCarloStats s;
  for (int trial = 0; trial < trials; ++trial) {
    core::Rng rng(seed, core::RandomStream::kMonteCarlo, static_cast<std::uint64_t>(trial));
    const auto track = SyntheticTrack(truth, n, 0.002, rng);
    const MotionFitResult r = FitMotion(track, "synthetic", options);
    const MotionState st = StateAt(r.constant_velocity, track.front().t_s, options);
    const double es = st.speed_mps.value - truth.speed_mps;
    const double eh = std::remainder(st.heading_rad.value - truth.heading_rad, 2.0 * kPi);
    s.speed_rmse += es * es;
    s.heading_rmse += eh * eh;
    s.mean_speed_sigma += st.speed_mps.sigma.value_or(NAN);
    s.mean_heading_sigma += st.heading_rad.sigma.value_or(NAN);
    if (truth.speed_mps >= st.speed_mps.lower && truth.speed_mps <= st.speed_mps.upper) {
      s.speed_coverage += 1.0;
    }
  }
  s.speed_rmse = std::sqrt(s.speed_rmse / trials);
  s.heading_rmse = std::sqrt(s.heading_rmse / trials);
  s.mean_speed_sigma /= trials;
  s.mean_heading_sigma /= trials;
  s.speed_coverage /= trials;
  return s;
}

// Cramér–Rao bound of the slope of a straight-line fit to N equally spaced
// points: var = 12 sigma^2 / (N (N^2 - 1) dt^2), per axis; speed is the slope
// along the motion, heading the slope across it divided by the speed.
double SpeedBound(int n, double sigma_m, double dt_s) {
  return std::sqrt(12.0 * sigma_m * sigma_m /
                   (n * (static_cast<double>(n) * n - 1.0) * dt_s * dt_s));
}

// (b) efficiency and (c) honest sigmas, known noise (2 mm).
TEST(MotionFit, ConstantVelocityReachesCramerRaoBound) {
  MotionFitOptions options;
  options.noise_sigma_m = 0.002;
  const Truth truth;
  for (const int n : {10, 30, 90}) {
    const int trials = 1000;
    const MonteCarloStats s = RunMonteCarlo(n, trials, options, 20261213);
    const double speed_bound = SpeedBound(n, 0.002, 1.0 / 30.0);
    const double heading_bound = speed_bound / truth.speed_mps;
    const double speed_ratio = s.speed_rmse / speed_bound;
    const double heading_ratio = s.heading_rmse / heading_bound;
    std::printf(
        "N=%2d known sigma: speed RMSE %.3e m/s, CRB %.3e, ratio %.3f | heading RMSE %.3e rad, "
        "CRB %.3e, ratio %.3f | reported sigma / MC spread: speed %.3f, heading %.3f | 95%% "
        "coverage %.3f\n",
        n, s.speed_rmse, speed_bound, speed_ratio, s.heading_rmse, heading_bound, heading_ratio,
        s.mean_speed_sigma / s.speed_rmse, s.mean_heading_sigma / s.heading_rmse, s.speed_coverage);
    EXPECT_NEAR(speed_ratio, 1.0, 0.10) << "N=" << n;
    EXPECT_NEAR(heading_ratio, 1.0, 0.10) << "N=" << n;
    EXPECT_NEAR(s.mean_speed_sigma / s.speed_rmse, 1.0, 0.15) << "N=" << n;
    EXPECT_NEAR(s.mean_heading_sigma / s.heading_rmse, 1.0, 0.15) << "N=" << n;
    EXPECT_NEAR(s.speed_coverage, 0.95, 0.04) << "N=" << n;
  }
}

// (c) with the noise estimated from the residuals instead of given.
TEST(MotionFit, EstimatedNoiseGivesHonestSigmas) {
  MotionFitOptions options;  // noise_sigma_m = 0: estimate
  for (const int n : {10, 30, 90}) {
    const MonteCarloStats s = RunMonteCarlo(n, 300, options, 777);
    const double speed_bound = SpeedBound(n, 0.002, 1.0 / 30.0);
    std::printf(
        "N=%2d estimated sigma: speed RMSE / CRB %.3f, reported sigma / MC spread: speed %.3f, "
        "heading %.3f | 95%% coverage %.3f\n",
        n, s.speed_rmse / speed_bound, s.mean_speed_sigma / s.speed_rmse,
        s.mean_heading_sigma / s.heading_rmse, s.speed_coverage);
    EXPECT_NEAR(s.speed_rmse / speed_bound, 1.0, 0.10) << "N=" << n;
    EXPECT_NEAR(s.mean_speed_sigma / s.speed_rmse, 1.0, 0.15) << "N=" << n;
    EXPECT_NEAR(s.mean_heading_sigma / s.heading_rmse, 1.0, 0.15) << "N=" << n;
  }
}

// (d) model selection.
TEST(MotionFit, BicPicksConstantAccelerationOnlyWhenTheDataAccelerate) {
  Truth accelerating;
  accelerating.accel_mps2 = 0.1;  // 1/2 a t^2 = 12 mm over the 0.5 s half-window: 6 sigma
  int ca_on_accelerating = 0, ca_on_constant = 0, bic_alone_on_constant = 0;
  MotionFitOptions bic_alone;
  bic_alone.acceleration_false_alarm = 1.0;
  const int trials = 200;
  std::string reason, refused;
  for (int trial = 0; trial < trials; ++trial) {
    core::Rng rng(99, core::RandomStream::kMonteCarlo, static_cast<std::uint64_t>(trial));
    const MotionFitResult a = FitMotion(SyntheticTrack(accelerating, 30, 0.002, rng), "acc");
    const auto constant = SyntheticTrack(Truth{}, 30, 0.002, rng);
    const MotionFitResult c = FitMotion(constant, "const");
    const MotionFitResult b = FitMotion(constant, "const", bic_alone);
    ca_on_accelerating += a.selected == MotionModel::kConstantAcceleration;
    ca_on_constant += c.selected == MotionModel::kConstantAcceleration;
    bic_alone_on_constant += b.selected == MotionModel::kConstantAcceleration;
    if (trial == 0) reason = a.selection_reason;
    if (b.selected != c.selected && refused.empty()) refused = c.selection_reason;
  }
  std::printf(
      "model selection (N=30): CA chosen on %d/%d accelerating tracks, %d/%d "
      "constant-velocity tracks (BIC alone: %d)\n  e.g. %s\n  refused: %s\n",
      ca_on_accelerating, trials, ca_on_constant, trials, bic_alone_on_constant, reason.c_str(),
      refused.c_str());
  EXPECT_GE(ca_on_accelerating, trials * 95 / 100);
  // The acceleration test at p < 1e-4: none of 200 (1 would be a 2 % event).
  EXPECT_LE(ca_on_constant, 1);
  // BIC alone, theory for a known sigma: P(chi2_2 > 2 ln 60) = 1.7%.
  EXPECT_LE(bic_alone_on_constant, trials * 5 / 100);
  EXPECT_GE(bic_alone_on_constant, ca_on_constant);
  EXPECT_NE(reason.find("BIC"), std::string::npos);
  EXPECT_NE(reason.find("acceleration against constant velocity: F = "), std::string::npos)
      << reason;
  if (!refused.empty()) {
    EXPECT_NE(refused.find("constant acceleration is not a candidate"), std::string::npos)
        << refused;
  }
}

TEST(MotionFit, ConstantAccelerationRecoversTheStateAtAnyTime) {
  Truth truth;
  truth.accel_mps2 = -0.2;  // braking: 0.3 -> 0.107 m/s over the window
  core::Rng rng(5, core::RandomStream::kMonteCarlo, 0);
  const auto track = SyntheticTrack(truth, 30, 0.002, rng);
  const MotionFitResult r = FitMotion(track, "brake");
  ASSERT_EQ(r.selected, MotionModel::kConstantAcceleration) << r.selection_reason;
  const double t_end = track.back().t_s;  // "just before the impact"
  const MotionState st = StateAt(r.Selected(), t_end);
  const double tau = t_end - 0.5;
  const double speed = truth.speed_mps + truth.accel_mps2 * tau;
  ASSERT_TRUE(st.speed_mps.sigma.has_value());
  EXPECT_NEAR(st.speed_mps.value, speed, 4.0 * *st.speed_mps.sigma);
  EXPECT_NEAR(st.heading_rad.value, truth.heading_rad, 4.0 * *st.heading_rad.sigma);
  EXPECT_LT(st.speed_mps.lower, st.speed_mps.value);
  EXPECT_GT(st.speed_mps.upper, st.speed_mps.value);
  EXPECT_TRUE(st.warnings.empty()) << st.warnings.front();
  // Later than the window: an extrapolation, said so.
  const MotionState later = StateAt(r.Selected(), t_end + 0.5);
  ASSERT_FALSE(later.warnings.empty());
  EXPECT_NE(later.warnings.back().find("extrapolating"), std::string::npos);
}

TEST(MotionFit, HuberLossResistsAnOutlier) {
  core::Rng rng(11, core::RandomStream::kMonteCarlo, 0);
  auto track = SyntheticTrack(Truth{}, 30, 0.002, rng);
  MotionFitOptions options;
  options.noise_sigma_m = 0.002;
  const double clean =
      StateAt(FitMotion(track, "t", options).constant_velocity, 0.5, options).speed_mps.value;
  track[29].x_m += 0.10;  // a 10 cm mistrack at the end of the window
  const MotionFitResult r = FitMotion(track, "t", options);
  const double robust = StateAt(r.constant_velocity, 0.5, options).speed_mps.value;
  // Least squares would move the slope by 0.1 m * 14.5 dt / (dt^2 N (N^2 - 1) / 12)
  // = 1.9 cm/s (1.6 cm/s along the heading); Huber caps the point's pull at 2
  // sigma = 4 mm, i.e. < 1 mm/s.
  EXPECT_NEAR(robust, clean, 0.002);
  EXPECT_GE(r.constant_velocity.outliers, 1);
}

TEST(MotionFit, WarnsWhenSomethingIsNotObservable) {
  // Two points: exact fit, no noise estimate.
  std::vector<TrackPoint> two = {{0.0, 0.0, 0.0, 0.0, 2}, {0.1, 0.03, 0.0, 0.0, 3}};
  const MotionFitResult r2 = FitMotion(two, "two.csv");
  EXPECT_FALSE(r2.warnings.empty());
  EXPECT_FALSE(r2.constant_acceleration.fitted);
  EXPECT_FALSE(r2.constant_velocity.covariance_ok);
  const MotionState s2 = StateAt(r2.constant_velocity, 0.0);
  EXPECT_NEAR(s2.speed_mps.value, 0.3, 1e-9);
  EXPECT_FALSE(s2.speed_mps.sigma.has_value());

  // Stationary vehicle: heading undefined.
  Truth parked;
  parked.speed_mps = 0.0;
  core::Rng rng(3, core::RandomStream::kMonteCarlo, 0);
  const MotionFitResult rp = FitMotion(SyntheticTrack(parked, 30, 0.002, rng), "parked.csv");
  EXPECT_EQ(rp.selected, MotionModel::kConstantVelocity) << rp.selection_reason;
  const MotionState sp = StateAt(rp.Selected(), 0.5);
  EXPECT_FALSE(sp.heading_defined);
  EXPECT_FALSE(sp.heading_rad.sigma.has_value());
  ASSERT_FALSE(sp.warnings.empty());
  EXPECT_NE(sp.warnings.front().find("stationary"), std::string::npos);
}

TEST(MotionFit, BadInputNamesFileAndLine) {
  std::vector<TrackPoint> track = {
      {0.0, 0.0, 0.0, 0.0, 2}, {0.1, 0.1, 0.0, 0.0, 3}, {0.05, 0.2, 0.0, 0.0, 4}};
  try {
    FitMotion(track, "tracks.csv");
    ADD_FAILURE() << "no error for time going backwards";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "tracks.csv");
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.field(), "t_s");
  }
  track[2].t_s = 0.2;
  track[1].y_m = NAN;
  try {
    FitMotion(track, "tracks.csv");
    ADD_FAILURE() << "no error for NaN";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "y_m");
  }
  EXPECT_THROW(FitMotion({track[0]}, "tracks.csv"), core::InputError);
}

}  // namespace
}  // namespace crashlab::estimation
