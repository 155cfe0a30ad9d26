// Per-vehicle trajectory fits: constant-velocity, constant-acceleration and
// Braitenberg-vehicle models fitted to one vehicle's observed positions
// (robust least squares), with covariances, evaluation at any time with
// 1-sigma and confidence intervals, and model selection by BIC.
//
// Frames and units: world floor frame (x east, y north), SI inside: t [s],
// positions [m], velocities [m/s], headings [rad] counter-clockwise from +x.
//
// The kinematic fits are linear in their parameters; the Braitenberg model is
// the robot itself (estimation/braitenberg_dynamics.h: a unicycle whose motors
// lag their commands, driven by its light sensors and controller), integrated
// from the window's first observation and differentiated automatically. All
// are solved with a Huber loss (scale `huber_sigmas` times the noise sigma)
// so that a few mistracked points do not drag the result; covariances come
// from the robustified Jacobian at the solution (Ceres, dense SVD).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "core/tracks.h"
#include "estimation/estimate.h"

namespace crashlab::estimation {

namespace internal {
class RobotDynamics;
}

// One observed position (core/tracks.h).
using core::TrackPoint;

enum class MotionModel { kConstantVelocity, kConstantAcceleration, kBraitenberg };

// "constant_velocity" / "constant_acceleration" / "braitenberg".
const char* MotionModelName(MotionModel model);

// What the Braitenberg model needs to know of a robot: the robot (motors,
// wheels, sensors, controller, mass, size) and its world (the lights its
// sensors see, the floor's friction, which caps rolling resistance).
struct BraitenbergRobot {
  core::VehicleSpec vehicle;
  std::vector<core::Light> lights;
  double floor_friction = 0.8;
};

// The range of a position noise sigma wherever one enters (the options of
// the fits, a track's sigma_m) [m]. Tracks carry positions to 0.1 um, and a
// sigma far below that whitens the residuals past the solvers' arithmetic
// (1e-200 m overflows to NaN); a sigma above a metre is no measurement of a
// small robot on a floor.
using core::kMaxPositionSigmaM;
using core::kMinPositionSigmaM;

struct MotionFitOptions {
  // Position noise for points without their own sigma_m [m], in
  // [kMinPositionSigmaM, kMaxPositionSigmaM]. 0: estimate it from the
  // residuals (the richest model that leaves degrees of freedom).
  double noise_sigma_m = 0.0;
  // Huber loss scale in units of the noise sigma [-]. 2 keeps ~99% of least
  // squares' efficiency on Gaussian noise while bounding an outlier's pull.
  double huber_sigmas = 2.0;
  double confidence = 0.95;  // level of the reported intervals [-], in (0, 1)
  // Heading is reported as undefined when speed < stationary_sigmas * sigma(speed) [-].
  double stationary_sigmas = 3.0;
  // Constant acceleration is chosen only where its test against constant
  // velocity (chi2 drop on 2 degrees of freedom; the F test where the noise
  // is estimated) gives a p-value below this [-], in (0, 1], as well as a
  // lower BIC: the false alarms it lets through on constant-velocity tracks,
  // each of which puts a start or impact speed, read at its window's edge,
  // several sigma off. 1: BIC alone. The default's effect on efficiency
  // (bench/no_collision_crb) and its price in power: docs/reconstruction.md.
  double acceleration_false_alarm = 1e-4;
  int max_iterations = 50;  // Ceres iterations per solve [-]
  // StateAt warns when extrapolating more than this beyond the window [s].
  double extrapolation_warning_s = 0.0;

  // Throws core::InputError naming the field (e.g. "noise_sigma_m") for a
  // value out of range or not finite.
  void Check() const;
};

// One fitted model.
struct MotionFit {
  MotionModel model = MotionModel::kConstantVelocity;
  bool fitted = false;            // false when there were too few points for this model
  std::string not_fitted_reason;  // why, when fitted is false
  // Reference time of `state`: the mean observation time (CV, CA), the first
  // observation's (Braitenberg).
  double t_ref_s = 0.0;
  double t_first_s = 0.0, t_last_s = 0.0;
  int points = 0;
  int parameters = 0;  // 4 (CV), 6 (CA), 4 (Braitenberg)
  // CV, CA: x, y [m], vx, vy [m/s], ax, ay [m/s^2] at t_ref_s (ax = ay = 0 for
  // CV). Braitenberg: x, y [m], chassis heading [rad] at t_ref_s, the motors'
  // supply voltage over the vehicle file's supply_v [-], then 0, 0; the robot
  // cruises at t_ref_s (each wheel at the steady speed of its command).
  std::array<double, 6> state{};
  // Covariance of `state`, row-major (unused rows and columns 0).
  std::array<double, 36> covariance{};
  bool covariance_ok = false;  // false: rank-deficient (see warnings)
  double noise_sigma_m = 0.0;  // the sigma used for points without one
  bool noise_estimated = false;
  double chi2 = 0.0;  // 2 x robust cost (sum of squared whitened residuals)
  double bic = 0.0;   // chi2 + parameters * ln(2 * points)
  double rms_residual_m = 0.0;
  int outliers = 0;  // points beyond the Huber scale
  // Raw residuals (observed - fitted), x and y per point [m], in time order.
  std::vector<double> residuals;
  // Braitenberg only: the robot's dynamics, for StateAt.
  std::shared_ptr<const internal::RobotDynamics> robot;
};

// The fitted motion at one time.
struct MotionState {
  double t_s = 0.0;
  Estimate x_m, y_m, vx_mps, vy_mps, speed_mps, heading_rad;
  bool heading_defined = true;  // false for a (statistically) stationary vehicle
  // Covariance of (vx, vy), row-major [m^2/s^2]; zero when not available.
  std::array<double, 4> velocity_covariance{};
  // Correlation of the x and y errors [-], in [-1, 1]: with x_m.sigma and
  // y_m.sigma, the position's error ellipse; 0 when not available.
  double xy_correlation = 0.0;
  double confidence = 0.95;
  std::vector<std::string> warnings;  // not observable, extrapolating, ...
};

struct MotionFitResult {
  MotionFit constant_velocity;
  MotionFit constant_acceleration;  // fitted = false with fewer than 4 points
  MotionFit braitenberg;            // fitted = false without a robot, or with < 4 points
  MotionModel selected = MotionModel::kConstantVelocity;
  std::string selection_reason;  // which criterion and the numbers that decided
  // The selected model's goodness of fit: a runs test of its residuals'
  // signs (residuals in long runs: the model misses a trend) and, where the
  // noise is known or was estimated from a richer model, chi-square against
  // its degrees of freedom. BIC has already weighed the richer models; a
  // selected model that fails (on real footage: tracking errors correlated
  // from frame to frame) keeps its value, with its covariance inflated by
  // the residuals' excess and correlation (sigma_inflation, 1 when it
  // passes) and a warning.
  std::string goodness_of_fit;
  bool fit_rejected = false;
  double sigma_inflation = 1.0;
  std::vector<std::string> warnings;

  const MotionFit& Selected() const { return Fit(selected); }
  const MotionFit& Fit(MotionModel model) const {
    switch (model) {
      case MotionModel::kConstantVelocity:
        return constant_velocity;
      case MotionModel::kConstantAcceleration:
        return constant_acceleration;
      case MotionModel::kBraitenberg:
        return braitenberg;
    }
    return constant_velocity;
  }
};

// Fits the models to `track` (in time order): constant velocity, constant
// acceleration, and with a `robot` the Braitenberg vehicle; selects one by
// BIC. Throws core::InputError naming `source` and the point's line for fewer
// than 2 points, a non-finite value, a sigma_m neither 0 nor in
// [kMinPositionSigmaM, kMaxPositionSigmaM] or time not strictly increasing,
// and (options.Check()) for invalid options. Fewer than 3 points, or a noise
// sigma that cannot be estimated, give warnings (and covariance_ok = false
// where it applies). Without a robot, `no_robot_reason` says why in the
// selection reason.
MotionFitResult FitMotion(const std::vector<TrackPoint>& track, const std::string& source,
                          const MotionFitOptions& options = {},
                          const BraitenbergRobot* robot = nullptr,
                          const std::string& no_robot_reason = "no robot given");

// A constant-acceleration fit's acceleration at its reference time t_ref_s:
// x, y and along the direction of travel [m/s^2], their sigmas from its
// covariance (unset without a valid one), intervals at z sigma.
struct AccelerationEstimate {
  Estimate x_mps2, y_mps2, along_track_mps2;
};
AccelerationEstimate AccelerationOf(const MotionFit& constant_acceleration, double z);

// z such that P(|N(0, 1)| <= z) = confidence (1.96 for 0.95).
double TwoSidedZ(double confidence);

// The fitted motion at `t_s` (any time; outside the observed window the
// result is an extrapolation and says so). Speed and heading sigmas are
// propagated from the velocity covariance through their Jacobians. Throws
// core::InputError for invalid options.
MotionState StateAt(const MotionFit& fit, double t_s, const MotionFitOptions& options = {});

}  // namespace crashlab::estimation
