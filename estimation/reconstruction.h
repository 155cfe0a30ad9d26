// Reconstruction of a two-vehicle collision from observed tracks: find the
// impact, fit each vehicle's motion before and after it, and derive the
// impact quantities (delta-v, impulse, principal direction of force,
// restitution along the line of centres, energy lost, momentum residual) with
// 1-sigma uncertainties.
//
// Tracks come from a CSV read by header name (docs/reconstruction.md): the
// simulator's trajectory.csv and the trackers' tracks.csv both work. Masses
// and sizes come from core::VehicleSpec (core::LoadVehicles).
//
// World floor frame, SI inside; degrees only in the JSON.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "core/tracks.h"
#include "estimation/contact_distance.h"
#include "estimation/contact_point.h"
#include "estimation/motion_fit.h"

namespace crashlab::estimation {

// The tracks (core/tracks.h), by the names the estimators use.
using core::TrackPoint;
using core::TracksFile;
using core::VehicleTrack;

struct ReconstructionOptions {
  MotionFitOptions fit;           // for every window's fit
  double initial_window_s = 0.5;  // fit window from each vehicle's first observation [s]
  double pre_window_s = 0.5;      // fit window ending at the impact [s]
  double post_window_s = 0.15;    // fit window starting at the impact [s]; short, because
                                  // the vehicles keep pushing each other afterwards
  double exclude_s = 0.0;         // points closer than this to the impact are left out [s]
  double search_before_s = 0.1;   // impact search: from this long before first possible
  double search_after_s = 1.0;    // contact to this long after it [s]
  double detect_window_s = 0.1;   // straight-line fits either side of a candidate impact [s]
  int min_points = 4;             // per fit window [-], at least 3
  // Where a fit window cannot hold min_points points however far it widens
  // because the track holds fewer on a side of the impact (a puck whole in
  // two frames before the contact): false, Reconstruct throws; true, it
  // returns the impact it found without the window fits,
  // ImpactEstimate::windows_missing saying why, for simulation in the loop
  // to answer from the whole tracks.
  bool impact_without_windows = false;
  // The point the angular momentum is taken about (`--about x,y`) [m]; none:
  // the pair's centre of mass at the impact. It must lie on the floor the
  // tracks cover (Reconstruct throws naming "--about" otherwise).
  std::optional<std::array<double, 2>> about_m;

  // Throws core::InputError naming the field ("pre_window_s", or under
  // "fit." those of MotionFitOptions) for a value out of range or not finite.
  void Check() const;
};

struct VehicleReconstruction {
  std::string name;
  double mass_kg = 0.0;
  // Without an impact only initial_fit is made, over the whole track, and
  // `initial` and `final` are its states at the first and last observation.
  MotionFitResult initial_fit, pre_fit, post_fit;
  MotionState final;                   // without an impact: at the last observation
  MotionState initial;                 // at the first observation
  MotionState pre_impact;              // at the impact time, from the fit before it
  MotionState post_impact;             // at the impact time, from the fit after it
  double heading_at_impact_rad = 0.0;  // from the heading column, else the direction of travel
  // With simulation in the loop (AdoptSimulationAnswer, sim_fit.h): the
  // fitted simulation's states, which are the answer; the states above are
  // then the kinematic windows' check beside it (reconstruction.json's
  // window_fit). Positions at the impact are the windows' (the pulse has
  // none of its own); a start the tracks never saw is the simulation's
  // where this vehicle is first tracked, without sigmas, and says so.
  struct Simulated {
    MotionState initial, pre_impact, post_impact;
  };
  std::optional<Simulated> simulated;

  // The answer: the simulation's states where it ran, else the windows'.
  const MotionState& Initial() const { return simulated ? simulated->initial : initial; }
  const MotionState& PreImpact() const { return simulated ? simulated->pre_impact : pre_impact; }
  const MotionState& PostImpact() const { return simulated ? simulated->post_impact : post_impact; }
};

// The impact as the simulation that explains the tracks has it (crashlab
// fit --simulation-fit): the fitted simulation's first collision pulse, as
// events.json defines it: the contact impulse alone, without the drive and
// floor forces during it or the pushing afterwards. Sigmas are propagated
// from the fitted starts' covariance through secant derivatives (a pair of
// simulations per parameter), plus the restitution's own profile sigma when
// it is fitted.
struct CollisionPulseEstimate {
  double t_s = 0.0;
  std::array<std::string, 2> vehicles;  // names, in the order of the arrays below
  std::array<Estimate, 2> delta_v_mps;  // |contact impulse| / mass
  std::array<Estimate, 2> pdof_rad;     // vehicle frame, as events.json
  // Each vehicle's speed and direction of travel (from +x) just before the
  // pulse and just after it (before + the pulse's change).
  std::array<Estimate, 2> speed_before_mps, speed_after_mps;
  std::array<Estimate, 2> heading_before_rad, heading_after_rad;
  Estimate impulse_ns;
  Estimate restitution;    // at the contact point, rotation included
  Estimate energy_lost_j;  // translation and rotation
  // The pair's translational kinetic energy (sum of m v^2 / 2 of the
  // centres, as a worksheet computes it from the speeds) just before and
  // just after the pulse, and the fraction of it lost, with their sigmas
  // (propagated as every quantity here, correlations included).
  Estimate kinetic_before_j, kinetic_after_j, kinetic_lost_relative;
  std::array<double, 2> other_impulse_ns{};  // floor and drive over the pulse
  bool restitution_fitted = false;           // false: the scenario's value, assumed
};

struct ImpactEstimate {
  double t_s = 0.0;
  std::array<double, 2> point_m{};      // midpoint of the two centres at the impact
  std::array<double, 2> normal{};       // line of centres, unit, from vehicle 0 to vehicle 1
  std::array<Estimate, 2> delta_v_mps;  // |v_after - v_before| per vehicle
  std::array<double, 2> pdof_rad{};     // direction the force comes from, vehicle frame
                                        // (0 frontal, +90 deg from the left), as events.json
  Estimate impulse_ns;                  // |impulse|, mean of the two vehicles' momentum changes
  Estimate restitution;                 // -(closing speed after) / (before) along the normal
  // The vehicles stay together after the impact (restitution under 0.1,
  // centres within contact distance through the post-impact window): the
  // restitution is the window's, not the rebound's (a warning says so).
  bool restitution_of_window = false;
  Estimate energy_lost_j;                   // translational kinetic energy before - after
  double momentum_residual_ns = 0.0;        // |m0 dv0 + m1 dv1|
  double momentum_residual_relative = 0.0;  // / impulse
  // Total linear momentum and translational kinetic energy of the pair just
  // before and just after the impact (the pre- and post-impact fits).
  std::array<double, 2> momentum_before_ns{}, momentum_after_ns{};
  Estimate momentum_change_relative;  // |p_after - p_before| / |p_before|
  double kinetic_before_j = 0.0, kinetic_after_j = 0.0;
  Estimate energy_lost_relative;  // energy_lost_j / kinetic_before_j
  // The pair's (orbital) angular momentum about `about_m`, z component,
  // counter-clockwise positive [kg m^2/s]: sum of m (r - about) x v, r and v
  // at the impact from each side's fits; its change after - before.
  std::array<double, 2> about_m{};
  std::string about;  // "--about" or "the centre of mass at the impact"
  Estimate angular_momentum_before, angular_momentum_after, angular_momentum_change;
  // One plain sentence of what the numbers say (momentum conserved or not,
  // elastic or not, or why the after-speeds are not a rebound), rounded to
  // what the sigmas support.
  std::string verdict;
  // Its one-word answers (estimation/verdict.h): "conserved", "not
  // conserved" or "cannot tell"; "elastic", "inelastic", "gained" or
  // "cannot tell".
  std::string momentum_verdict, energy_verdict;
  // The kinematic windows' own verdicts, kept where a pulse answers
  // (AnswerByPulse), for impact.window_average; empty otherwise.
  std::string window_verdict, window_momentum_verdict, window_energy_verdict;
  std::string detection;  // how the impact time was found
  // Why the kinematic windows were not fitted (ReconstructionOptions::
  // impact_without_windows: too few points on a side); empty: they were.
  // Without them the window quantities above are not set, the vehicles have
  // no fits, and the verdict says so until a pulse answers (AnswerByPulse).
  std::string windows_missing;
  // At the contact point, rotation included, where the tracks have headings
  // (a frictionless contact: the normal along the impulse; contact_point.h).
  std::optional<ContactPointImpact> contact_point;
  std::string contact_point_note;  // why there is none
  // How far apart the centres were when the tracks' paths bend, the stated
  // sizes taking no part (contact_distance.h); none without sigmas.
  std::optional<ContactDistance> contact_distance;
  // With simulation in the loop: the collision pulse of the fitted
  // simulation, which reconstruction.json then reports as the impact (the
  // window quantities above stay beside it, as "window_average").
  std::optional<CollisionPulseEstimate> pulse;
};

struct Reconstruction {
  std::vector<VehicleReconstruction> vehicles;  // in the tracks file's order
  // None when there is no collision to reconstruct: one vehicle, or tracks
  // that never come within contact distance (no_impact_reason says which).
  std::optional<ImpactEstimate> impact;
  std::string no_impact_reason;
  std::vector<std::string> warnings;

  // What a person reads on the terminal, one line or more each ending in
  // "\n": each vehicle's speeds and headings with their sigmas, the impact
  // (delta-v, PDOF, momentum and energy, impulse, restitution, the verdict)
  // or, without one, the motion fits. Not the warnings (the caller prints
  // them where warnings go). Estimates as core::FormatEstimate writes them.
  std::string BriefReport() const;
};

// Reconstructs the collision. `world`: the scenario the vehicles come from,
// when the vehicles file is a whole one; its lights and floor make the
// Braitenberg model (the robot driven by its own sensors and controller) a
// candidate for the initial and pre-impact windows. (Not after the impact:
// there the robots push and slide sideways, which the model's tyres do not.)
// One vehicle, more than two, or two that never come within contact distance
// are not an error: each vehicle's whole track gets a motion fit (constant
// velocity, constant acceleration, the robot itself with a whole scenario),
// and there is no impact. Throws core::InputError (naming the tracks file,
// and the line where there is one) for a vehicle name the vehicles file does
// not define, or a fit window with fewer than min_points points, and
// (options.Check()) for invalid options.
Reconstruction Reconstruct(const TracksFile& tracks, const std::vector<core::VehicleSpec>& vehicles,
                           const std::string& vehicles_source,
                           const ReconstructionOptions& options = {},
                           const core::Scenario* world = nullptr);

// Makes the fitted simulation's collision pulse the impact's answer: sets
// impact->pulse, and the verdict (and its one-word answers) from it: the
// kinetic energy by the pulse's fraction lost (estimation/verdict.h), the
// restitution by the pulse's; momentum, which the simulated contact
// conserves by construction, by the kinematic windows, or, where they are
// missing, "cannot tell" with their reason.
void AnswerByPulse(const CollisionPulseEstimate& pulse, ImpactEstimate* impact);

// reconstruction.json (docs/reconstruction.md).
std::string ReconstructionJson(const Reconstruction& reconstruction);

// motion.csv (docs/reconstruction.md): one row per tracked point, vehicle by
// vehicle in time order, of the fitted motion at that time with 1-sigma (position,
// velocity, speed), the window and model it comes from, and the tracked
// position beside it; a point in no fit window has only its tracked position.
std::string MotionCsv(const Reconstruction& reconstruction, const core::TracksFile& tracks,
                      const ReconstructionOptions& options = {});

}  // namespace crashlab::estimation
