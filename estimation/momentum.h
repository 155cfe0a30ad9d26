// 2D momentum (and optionally kinetic-energy) conservation for textbook and
// homework collision problems: bodies with a mass, a velocity before and a
// velocity after, some of whose speeds and headings are `unknown`.
//
// The unknowns are solved from conservation of linear momentum (2 equations)
// plus conservation of kinetic energy when the collision is elastic (1 more):
//   unknowns == equations -> solved exactly (Newton-type, from several starts);
//   unknowns <  equations -> least squares, the residual is reported;
//   unknowns >  equations -> InputError naming both counts.
// Given values may carry 1-sigma uncertainties; they are propagated linearly
// (through the Jacobians of the equations, implicit-function theorem) to every
// reported speed, heading and the energy lost.
//
// Units: SI inside (kg, m/s, rad, J). Headings: counter-clockwise from +x
// (east), so north = +90 deg, south = -90 deg, west = 180 deg. Degrees appear
// only in the file and in the JSON. docs/momentum.md documents the file.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace crashlab::estimation {

// The range of a problem's values, checked where they are read
// (docs/momentum.md). Far beyond any collision a problem describes, the sums
// of m v^2 leave the range of doubles (a mass of 1e308 kg, or a speed of
// 1e160 m/s in an elastic problem, made every residual NaN).
inline constexpr double kMaxMassKg = 1e6;          // a loaded freight wagon: 1e5 kg
inline constexpr double kMaxSpeedMps = 1e4;        // a rifle bullet: 1e3 m/s
inline constexpr double kMaxHeadingDeg = 360.0;    // |heading_deg|; its sigma up to half that
inline constexpr double kMaxSlideDistanceM = 1e4;  // and its sigma
inline constexpr double kMaxFriction = 10.0;       // and its sigma

// One body's velocity before or after the collision, as the problem states it.
struct MomentumMotion {
  enum class Kind {
    kVelocity,  // speed and heading, each a number or unknown
    kJoined,    // moves with another body (they stick together)
    kSlide,     // speed from a slide on the floor, heading a number or unknown
  };
  Kind kind = Kind::kVelocity;

  std::optional<double> speed_mps;    // kVelocity; nullopt = unknown; >= 0
  double speed_sigma_mps = 0.0;       // 1-sigma of a given speed [m/s]
  std::optional<double> heading_rad;  // kVelocity and kSlide; nullopt = unknown
  double heading_sigma_rad = 0.0;     // 1-sigma of a given heading [rad]

  std::string joined;  // kJoined: the other body's name

  // kSlide: speed just after the impact v = sqrt(v_end^2 + 2 mu g d).
  double slide_distance_m = 0.0;
  double slide_distance_sigma_m = 0.0;
  double friction = 0.0;  // sliding friction coefficient [-]
  double friction_sigma = 0.0;
  double end_speed_mps = 0.0;  // speed at the end of the slide (0: to rest)
  double end_speed_sigma_mps = 0.0;

  int line = 0;  // line of this motion in the file (0: not from a file)
};

struct MomentumBody {
  std::string name;
  double mass_kg = 0.0;        // > 0
  double mass_sigma_kg = 0.0;  // 1-sigma [kg]
  MomentumMotion before;
  MomentumMotion after;
  int line = 0;
};

struct MomentumProblem {
  std::vector<MomentumBody> bodies;  // at least two, unique names
  bool elastic = false;              // adds conservation of kinetic energy
  std::string source;                // file name, for error messages
  int bodies_line = 0;               // line of `bodies:` in the file
  // The fewest significant figures of the given masses, speeds and slides as
  // written ("8.0": 2, "17.0": 3; an integer ending in zeros, "1200", and 0
  // are not counted), within [2, 6]; 3 when no number says. Answers are
  // rounded to it.
  int significant_figures = 3;
};

// Significant figures of a number as written: "8.0" 2, "17.0" 3, "0.050" 2,
// "1.20e3" 3, "17" 2; 0 when the text does not say (an integer ending in
// zeros such as "1200", a zero, not a number).
int SignificantFigures(const std::string& number_text);

// Reads a problem file (docs/momentum.md). Throws core::InputError naming the
// file, line and field for an unknown key, a missing or wrong-typed field, a
// value that is not finite or outside its range (a mass in (0, kMaxMassKg],
// speeds in [0, kMaxSpeedMps], ...), a join to an unknown body or to itself,
// or a sigma on an unknown value.
MomentumProblem LoadMomentumProblem(const std::string& path);
MomentumProblem ParseMomentumProblem(const std::string& yaml_text, const std::string& source_name);

struct MomentumOptions {
  double gravity_mps2 = 9.81;  // for slides [m/s^2]
  int starts = 32;             // deterministic starting points of the solver [-]
  int max_iterations = 200;    // per start [-]
  // Relative residual (|momentum residual| / momentum scale) below which a
  // solution counts as exact [-].
  double exact_tolerance = 1e-9;

  // Throws core::InputError naming the field (e.g. "gravity_mps2") for a
  // value out of range or not finite.
  void Check() const;
};

// A solved or given velocity.
struct MomentumVelocity {
  double speed_mps = 0.0;
  double heading_rad = 0.0;                 // in (-pi, pi]
  std::optional<double> speed_sigma_mps;    // set when some input has a sigma
  std::optional<double> heading_sigma_rad;  // unset also when speed is ~0
  bool speed_solved = false;                // was unknown in the problem
  bool heading_solved = false;
};

struct MomentumBodyResult {
  std::string name;
  double mass_kg = 0.0;
  MomentumVelocity before;
  MomentumVelocity after;
};

struct MomentumSolution {
  std::vector<MomentumBodyResult> bodies;  // in the problem's order
  int unknowns = 0;
  int equations = 0;
  std::string determination;  // "exactly determined", "over-determined", "no unknowns"
  // Every motion along one line (every heading given, all on one line): the
  // momentum across it is 0 = 0, so one equation fewer.
  bool one_dimensional = false;
  bool elastic = false;

  double energy_before_j = 0.0;
  double energy_after_j = 0.0;
  double energy_lost_j = 0.0;  // before - after
  std::optional<double> energy_lost_sigma_j;

  double momentum_residual_x_kg_mps = 0.0;  // after - before
  double momentum_residual_y_kg_mps = 0.0;
  double momentum_residual_kg_mps = 0.0;    // norm
  double momentum_residual_relative = 0.0;  // norm / (sum of m |v|)
  std::optional<double> energy_residual_j;  // elastic only: after - before

  // Other physically distinct solutions of the same equations (nonlinear
  // problems can have several); the preferred one is `bodies`.
  std::vector<std::vector<MomentumBodyResult>> alternatives;
  std::vector<std::string> warnings;

  std::string BriefReport() const;
};

// Solves `problem`. Throws core::InputError (naming the problem's file and the
// `bodies` line) when it is under-determined, its unknowns are not determined
// by the equations (degenerate), a join names a body it does not have, or its
// equations are not finite (values beyond those LoadMomentumProblem accepts),
// and (options.Check()) for invalid options.
MomentumSolution SolveMomentum(const MomentumProblem& problem, const MomentumOptions& options = {});

// The solution as JSON (docs/momentum.md): degrees for headings, unit suffixes
// on every field.
std::string MomentumSolutionJson(const MomentumSolution& solution);

}  // namespace crashlab::estimation
