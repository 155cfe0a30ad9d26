// Designing the next experiment: where to put the lamp so that footage of
// the robot tells the hypotheses about its program apart. For each candidate
// lamp position (a grid over the arena) each hypothesis' path is predicted
// by the Braitenberg model, and the candidate is scored by how far apart the
// paths are relative to the tracking noise, for the pair of hypotheses that
// stay closest even when each may adjust its motors' supply scale to mimic
// the other:
//   D = min over ordered pairs (i, j) of min over scale_j of
//       sum over frames |p_i(t) - p_j(t; scale_j)|^2 / (2 sigma^2),
// the expected log-likelihood ratio one run gives against the hypothesis
// nearest the truth (Box and Hill's criterion for Gaussian errors with the
// rival's nuisance parameter fitted). A run with D >= ln(99 (H - 1)) takes a
// truth's weight to 0.99 among H hypotheses.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "estimation/identify.h"

namespace crashlab::estimation {

struct ExperimentOptions {
  double noise_sigma_m = 0.0005;  // the tracking noise expected, per axis [m]
  double fps = 30.0;              // frames filmed per second
  double duration_s = 0.0;        // of the run; 0: the scenario's
  // Candidate lamp positions: a grid of this spacing over the arena (the
  // walls' extent, else 1.2 m around the robot's start), never within
  // 0.15 m of the start.
  double grid_m = 0.2;
  double arena_half_m = 1.2;
  void Check() const;
};

struct ExperimentCandidate {
  double lamp_x_m = 0.0, lamp_y_m = 0.0;
  double discrimination = 0.0;  // D above
  std::string closest_pair;     // "love / explorer": the pair that sets D
};

struct ExperimentDesign {
  core::Scenario scenario;  // the base scenario with its first lamp moved to the best candidate
  std::string vehicle;
  std::vector<ControllerHypothesis> hypotheses;
  ExperimentCandidate best;
  ExperimentCandidate current;                  // the base scenario's own lamp, for comparison
  std::vector<ExperimentCandidate> candidates;  // every one scored, in grid order
  // Each hypothesis' predicted path in the best design, at the frames:
  // {x, y} per frame.
  std::vector<std::vector<std::array<double, 2>>> paths;
  double frame_dt_s = 0.0;
  double runs_to_099 = 0.0;  // ln(99 (H - 1)) / D: runs expected to reach a weight of 0.99
};

// Throws core::InputError for a scenario without lamps or without the
// vehicle, fewer than two hypotheses, or a custom one (its gains are what a
// run would measure, not a story to rule out).
ExperimentDesign DesignExperiment(const core::Scenario& base, const std::string& vehicle,
                                  const std::vector<ControllerHypothesis>& hypotheses,
                                  const ExperimentOptions& options = {});

// One predicted path: `vehicle` of `world` under `controller` from its start
// (cruising), sampled every dt for duration_s; supply scale applied.
std::vector<std::array<double, 2>> PredictPath(const core::Scenario& world,
                                               const core::VehicleSpec& vehicle,
                                               const core::ControllerSpec& controller, double scale,
                                               double dt_s, double duration_s);

// experiment.json (docs/identify.md). Its figure, experiment.svg, is drawn
// by pipeline/ (report/hypothesis_paths.h).
std::string ExperimentJson(const ExperimentDesign& design);

}  // namespace crashlab::estimation
