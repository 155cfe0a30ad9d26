// Which program is this robot running? Each hypothesis about the sketch that
// links the robot's two light sensors to its two motors (the named
// controllers, `none` at a fitted constant PWM, the general `custom` map with
// fitted gains and bias, or a student's own) is fitted to the robot's whole
// observed track through the Braitenberg model (estimation/
// braitenberg_dynamics.h: the robot's motors, wheels and sensors under the
// scenario's lamps, differentiated automatically), and the hypotheses are
// ranked by BIC with evidence weights that sum to 1.
//
// The statistics (docs/identify.md):
// - residuals are positions, over each point's sigma_m where every point has
//   one; the noise is then scaled by the reduced chi-square of the
//   best-fitting hypothesis (never below 1 with sigmas, never below
//   noise_floor_m without), and inflated by (1 + rho) / (1 - rho) for the
//   lag-one correlation rho of its residuals: neighbouring frames of a track
//   do not carry independent information, and the smooth model's own errors
//   drift slowly;
// - BIC = chi2 + k ln(n_eff), n_eff the residual count over that inflation;
//   weight = exp(-BIC / 2), normalised;
// - a tie: hypotheses other than `custom` whose chi-squares lie within
//   tie_chi2 of the best of them. They explain the footage equally (a robot
//   driving straight in the dark under love and explorer);
// - the likelihood-ratio test of the best hypothesis other than `custom`
//   against `custom`, which nests every named controller: chi-square on the
//   difference of their parameter counts.
//
// Time: the fit's t = 0 is the track's first point; the robot is taken to be
// cruising there (already running when the clip starts).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "core/tracks.h"
#include "estimation/estimate.h"

namespace crashlab::estimation {

struct ControllerHypothesis {
  std::string label;  // "love", ..., or a student's name for it
  core::ControllerSpec controller;
  // none: its PWM fitted; custom: its gains and bias fitted (the supply
  // scale is then held at 1: it multiplies every command alike). Otherwise
  // the controller as given, with the motors' supply scale fitted.
  bool fit_program = false;
  // The student's own hypothesis (--hypothesis): tested against custom too.
  bool student = false;
};

// love, fear, aggression, explorer, none (PWM fitted) and custom (gains and
// bias fitted), in that order.
std::vector<ControllerHypothesis> StandardHypotheses();

struct IdentifyOptions {
  // Position noise of points without a sigma_m [m]; 0: estimated.
  double noise_sigma_m = 0.0;
  // The least noise assumed when estimated: the smooth model's own error
  // against the robot (integer PWM, ADC noise) over a 10 s track [m].
  double noise_floor_m = 0.0003;
  // The smooth model's own error against the robot (per axis, added to the
  // noise in quadrature) [m]: on noise-free simulated 10 s tracks the true
  // controller's fit leaves 0.1-0.2 mm rms, which the general map, with
  // more freedom, can partly absorb.
  double model_error_m = 0.0002;
  // Hypotheses within this much chi-square of the best are tied.
  double tie_chi2 = 4.0;
  int max_iterations = 100;  // Levenberg-Marquardt iterations per stage
  // Throws core::InputError naming the field for a value out of range.
  void Check() const;
};

struct HypothesisFit {
  ControllerHypothesis hypothesis;
  bool fitted = false;
  std::string not_fitted_reason;
  int parameters = 0;     // k: pose, and the supply scale or the program's
  double chi2 = 0.0;      // at the noise the ranking assumes, as ranked (see command_gap_pwm)
  double fit_chi2 = 0.0;  // of its own residuals: chi2 before that
  double bic = 0.0;
  double weight = 0.0;
  double rms_residual_m = 0.0;
  // {name, estimate}: x_m, y_m, heading_deg (at the first point), then
  // supply_scale, or pwm, or g_left_from_left, g_left_from_right,
  // g_right_from_left, g_right_from_right, bias_left, bias_right. Without a
  // covariance (a parameter the track does not determine) no sigma.
  std::vector<std::pair<std::string, Estimate>> values;
  // The parameters of `values` the fit left at a bound of their range (the
  // supply scale at 10): the track asks for more than the hypothesis allows.
  std::vector<std::string> at_bound;
  // Where it fails most: the point of the largest residual.
  double worst_t_s = 0.0, worst_x_m = 0.0, worst_y_m = 0.0, worst_residual_m = 0.0;
  // Its prediction with the fitted parameters at the times of the points
  // fitted (t0_s to t1_s): where the robot would be [s, m, m]. Empty when
  // not fitted.
  std::vector<double> path_t_s, path_x_m, path_y_m;
};

struct LikelihoodRatioTest {
  std::string simple;  // the best hypothesis other than custom
  double statistic = 0.0;
  int dof = 0;
  double p_value = 1.0;
  std::string verdict;
};

struct Identification {
  std::string vehicle;
  int points = 0;
  double t0_s = 0.0, t1_s = 0.0;  // the part of the track fitted
  double noise_sigma_m = 0.0;  // the noise estimated (without the model's error or the inflation)
  double correlation_factor = 1.0;
  std::vector<HypothesisFit> ranking;  // by BIC, best first; unfitted ones last
  std::vector<std::string> ties;       // labels tied with the best (empty: no tie)
  std::optional<LikelihoodRatioTest> against_custom;
  std::optional<LikelihoodRatioTest> student_against_custom;  // with a student's hypothesis
  // Along custom's fitted path: the largest difference between its motor
  // commands and those of the best other hypothesis (times its supply
  // scale) [PWM counts]. Within 5: custom is that story, whatever its gains
  // (a map saturated along the path leaves them undetermined), and its
  // better fit the smooth model's own error: it is ranked with that story's
  // chi-square (its fit_chi2 keeps its own).
  double command_gap_pwm = 1e300;
  std::vector<std::string> warnings;
  const HypothesisFit& best() const { return ranking.front(); }

  // What a person reads on the terminal ("\n"-terminated lines): the
  // ranking (weight, BIC, residual), the best hypothesis' fitted values with
  // their sigmas, the student's hypothesis, the tests' verdicts. Not the
  // warnings.
  std::string BriefReport() const;
};

// Identifies the program of `world`'s vehicle named track.name from `track`
// (its lamps, floor and hardware are the model). Throws core::InputError
// (naming `source`) for a vehicle the scenario does not have, a world
// without lamps, fewer than 10 points, or invalid options.
Identification IdentifyController(const core::Scenario& world, const core::VehicleTrack& track,
                                  const std::string& source,
                                  const std::vector<ControllerHypothesis>& hypotheses,
                                  const IdentifyOptions& options = {});

// identify.json (docs/identify.md), with the lamps of the world they were
// identified in (so that the folder's page can draw them).
std::string IdentifyJson(const std::vector<Identification>& identifications,
                         const std::vector<core::Light>& lights);

}  // namespace crashlab::estimation
