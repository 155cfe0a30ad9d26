// Simulation in the loop: refine every vehicle's initial pose, speed and
// heading (optionally the floor friction and the restitution between the
// vehicles) so that the Bullet simulation of the scenario reproduces the whole
// observed trajectories, through the impact and after it.
//
// Ceres minimises the position residuals (simulated minus observed, over the
// position noise) by Levenberg-Marquardt with numeric derivatives (each
// residual evaluation is one simulation), from several starts against local
// minima. The initial guess comes from constant-velocity fits of each track's
// first observations. Uncertainties: Ceres' covariance at the solution, scaled
// by the reduced chi-square when that exceeds 1.
//
// Time: the simulation's t = 0 is the first observation's time.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "core/trajectory.h"
#include "estimation/motion_fit.h"
#include "estimation/reconstruction.h"

namespace crashlab::core {
class SpareThreads;  // core/parallel.h
}  // namespace crashlab::core

namespace crashlab::estimation {

// What the fit takes the start speed to be.
enum class StartSpeedModel {
  // A free parameter. Only the motors' transient (about 0.1 s) tells it apart
  // from a shift of the start position, so it is weakly determined.
  kFree,
  // The robot is already cruising: its start speed is the steady speed of its
  // motors under its program at the start pose (as `speed_mps: cruise`
  // starts it), and what is fitted is each robot's motor
  // supply voltage (battery charge is the usual unknown). Every observation
  // before the impact then informs the speed.
  kCruising,
};

struct SimFitOptions {
  StartSpeedModel start_speed = StartSpeedModel::kFree;
  bool fit_floor_friction = false;  // also fit scenario.floor_friction
  bool fit_restitution = false;     // also fit scenario.collision_restitution
  int starts = 3;                   // the initial guess and starts-1 perturbations of it
  double initial_window_s = 0.3;    // observations used for the initial guess [s]
  // The impact as the tracks show it (the kinematic reconstruction's), where
  // known: the initial guess uses only observations before it, so that a
  // vehicle first seen just before the impact (a puck entering the picture)
  // is not guessed from a line across its bounce [s].
  std::optional<double> guess_before_s;
  // Position noise for points without their own sigma [m]: the unit of the
  // cost. Without rows' sigma_m the noise is estimated from the residuals,
  // but never below noise_floor_m: the starts absorb the smooth part of a
  // tracker's error, so the residuals understate it (rendered footage, ArUco:
  // tracks 0.05-0.12 mm from the truth, residuals 0.02-0.06 mm), and the
  // simulation's own roughness (a contact begins on a physics step) adds to
  // it: fitted restitutions moved by 0.01-0.07 under sub-pixel changes of the
  // tracks. position_sigma_m in [kMinPositionSigmaM, kMaxPositionSigmaM],
  // noise_floor_m in [0, kMaxPositionSigmaM].
  double position_sigma_m = 0.002;
  double noise_floor_m = 0.00025;
  // Observations later than this after the first possible contact (centres
  // closer than the vehicles' half-diagonals) are left out of the fit; 0:
  // none. Robots whose motors keep pushing slide along each other for a
  // second or more, and there the simulation depends chaotically on every
  // parameter (measured on the bundled T-bone: with the true starts the
  // residual over the whole track is 0.22 mm at restitution 0.30 but 0.72 mm
  // at 0.32 and 0.51 mm at 0.25): a fit of the whole track finds one of many
  // equally good valleys, none of them telling. The first 0.3 s after the
  // contact hold the rebound, smoothly (docs/reconstruction.md) [s].
  double post_contact_window_s = 0.3;
  // The camera's exposure time: a motion-blurred frame shows the average
  // position over it, which matters at the impact (the velocity jumps within
  // one exposure); 0: instants [s], at most 1 s.
  double exposure_s = 0.0;
  int max_iterations = 30;  // Levenberg-Marquardt iterations per start
  // Numeric differentiation step, relative to each parameter (with a floor of
  // the same size in absolute units). Larger than machine precision because
  // the simulation is piecewise smooth: integer ADC readings and PWM, and
  // contacts that begin on whole physics steps.
  double relative_step = 1e-3;
  unsigned long long seed = 1;  // perturbations of the starts
  // Ceres' projected line search after a rejected step of this bounded
  // problem (Ceres' default). Each of its gradients is a whole Jacobian of
  // simulations: on the demo it took 4 of every 5 simulations and found the
  // same minima. Off; on only as bench/sim_fit_bench's baseline.
  bool line_search = false;
  // Threads for the simulations (those of one Jacobian, or the profiles'
  // solves); 0: one per core. The result is the same for any number.
  int jobs = 0;
  // More threads to borrow for them while they are spare (a batch's cores
  // that its finished inputs have left idle); not owned, may be null.
  core::SpareThreads* spare_threads = nullptr;
  // Start from the scenario's own start states instead of guessing them from
  // the tracks (for a user who knows roughly how the crash was staged).
  bool guess_from_scenario = false;
  // Called after each step of the fit (a Levenberg-Marquardt solve or a
  // scan) with the steps done and the steps in all; may be empty.
  std::function<void(int done, int total)> progress;

  // Throws core::InputError naming the field (e.g. "exposure_s") for a value
  // out of range or not finite.
  void Check() const;
};

struct SimFitVehicle {
  std::string name;
  Estimate x_m, y_m, heading_rad, speed_mps;  // at the first observation (of any vehicle)
  std::optional<Estimate> supply_v;           // kCruising: the fitted motor voltage
  // Where this vehicle's own track begins [s]. Later than t0_s (it drove
  // into the picture, or was hidden): its start above is the model's
  // extrapolation back to t0_s, not something the tracks show, and a warning
  // says so.
  double first_seen_s = 0.0;
  // The fitted simulation's state at first_seen_s (values, no sigmas): what
  // the answer reports as this vehicle's start when it was first tracked
  // after t0_s. Set only then.
  std::optional<core::TrajectorySample> at_first_seen;
  // The fitted simulation's state at its first collision (values, no
  // sigmas; t_s absolute): the answer's position at the impact where the
  // kinematic windows, whose position it is otherwise, are not fitted.
  std::optional<core::TrajectorySample> at_impact;
};

struct SimFitResult {
  double t0_s = 0.0;                    // time of the first observation (simulation t = 0)
  std::vector<SimFitVehicle> vehicles;  // in scenario order
  std::optional<Estimate> floor_friction;
  // The scenario's collision_restitution, with its 1-sigma and 95 % interval
  // from the profile of the cost (lower/upper; asymmetric where the profile
  // is). A warning says when the interval reaches the end of the scanned
  // range: the tracks hardly tell that value.
  std::optional<Estimate> restitution;
  // The restitution the fitted simulation's first collision shows at the
  // contact point (as events.json reports it), with the same interval.
  std::optional<Estimate> impact_restitution;
  // The fitted simulation's first collision pulse, with sigmas (none when the
  // fitted simulation has no collision).
  std::optional<CollisionPulseEstimate> impact;
  // The Cramer-Rao bound on the 1-sigma of the restitution (and of the floor
  // friction): the least any unbiased estimate from these tracks could have,
  // at the fit's noise level, with every other fitted parameter unknown too
  // (the Fisher matrix of all of them, from secant derivatives at the
  // solution wide enough to step over the contact's roughness). Over about
  // 0.025 the 0.05 a teacher grades against is out of reach of any method:
  // the rebound barely shows in the tracks (a higher frame rate, or a
  // collision whose rebound the motors do not at once undo, shows more).
  std::optional<double> restitution_sigma_bound;
  std::optional<double> floor_friction_sigma_bound;
  // The profiles behind those intervals, sorted by value: {value, rise of
  // the chi-square above the best} with every other parameter refitted at
  // each value (0 at the best; 1 is one sigma, 3.84 the 95 % limit). A
  // profile that stays under 1 over a range says the tracks fit as well
  // anywhere in it.
  std::vector<std::pair<double, double>> restitution_profile, floor_friction_profile;
  core::Scenario fitted;        // the scenario with the fitted values
  double rms_residual_m = 0.0;  // of the best solution, over the observations fitted
  // Of the fitted simulation over every observation, also those after the
  // post-contact window.
  double rms_residual_whole_m = 0.0;
  int observations = 0;  // fitted
  // How much the residuals' frame-to-frame correlation inflates every
  // variance: (1 + rho) / (1 - rho) for their lag-one correlation rho.
  double residual_correlation_factor = 1.0;
  int simulations = 0;  // simulator runs in all
  int best_start = 0;
  std::vector<double> start_rms_m;  // final RMS residual of each start
  std::string termination;          // Ceres' report for the best start
  std::vector<std::string> warnings;
  // Why the fitted simulation cannot be the answer, though it converged: a
  // robot's start speed that its motors cannot reach (over three times its
  // top speed); empty when it can.
  std::string failure;

  // What a person reads on the terminal ("\n"-terminated lines): the
  // simulations run, the residual, each vehicle's start, the restitution and
  // floor friction with their intervals. Not the warnings.
  std::string BriefReport() const;
};

// Fits `scenario`'s vehicle starts (and optionally friction and restitution)
// to `tracks`, matched to the scenario's vehicles by name. Throws
// core::InputError for invalid options (options.Check(), before any work),
// and (naming `source`) for a track of an unknown vehicle, a vehicle without
// a track, a point that MotionFitOptions would reject (not finite, or a
// sigma_m out of range), or too few points for the initial guess.
SimFitResult FitBySimulation(const core::Scenario& scenario,
                             const std::vector<VehicleTrack>& tracks, const std::string& source,
                             const SimFitOptions& options = {});

// Makes the fitted simulation the reconstruction's answer (unless
// fit.failure says it cannot be): its collision pulse the impact's `pulse`
// and verdict (AnswerByPulse),
// and each vehicle's `simulated` states (its start, and its motion just
// before and after the pulse), the kinematic windows' states staying beside
// them as the check. Nothing changes without an impact in both.
void AdoptSimulationAnswer(const SimFitResult& fit, Reconstruction* reconstruction);

// The result as simulation_fit.json (docs/reconstruction.md): degrees for
// headings, each estimate {value, sigma, interval_95}.
std::string SimFitJson(const SimFitResult& fit);

}  // namespace crashlab::estimation
