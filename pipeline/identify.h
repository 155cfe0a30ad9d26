// crashlab identify: which program is the robot running? Every hypothesis
// fitted to the robot's track (from tracks.csv, or tracked from footage
// first) under the scenario's lamps, ranked (identify.json). And crashlab
// experiment: where to put the lamp and the robot next so that the footage
// tells the hypotheses apart.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "estimation/experiment.h"
#include "estimation/identify.h"
#include "pipeline/progress.h"
#include "pipeline/track.h"

namespace crashlab::pipeline {

struct IdentifyOptions {
  // A tracks CSV (by its .csv extension), or footage, tracked first with
  // `track` (its vehicles file is the scenario).
  std::string input;
  TrackOptions track;
  std::string scenario;    // the lamps, floor and robots as staged
  std::string hypothesis;  // a student's hypothesis file (optional)
  estimation::IdentifyOptions fit;
  std::string out;
  // Throws core::InputError naming the flag for a missing or bad value.
  void Check() const;
};

struct IdentifyOutput {
  std::optional<TrackOutput> tracked;                       // from footage
  std::vector<estimation::Identification> identifications;  // per tracked vehicle
  std::vector<core::Light> lights;                          // the scenario's lamps
};

// Reads the scenario (it must have lamps) and the hypothesis, tracks the
// footage (or reads the tracks), identifies every tracked vehicle's program
// (its track up to any contact with another) and stages identify.json (and
// the tracking's files) in options.out, committed together. Throws
// core::InputError for bad input: nothing is written then.
IdentifyOutput Identify(const IdentifyOptions& options, const Progress& progress);

struct ExperimentOptions {
  std::string scenario;
  // Comma-separated: love, fear, aggression, explorer, none:PWM.
  std::string hypotheses = "love,fear,aggression,explorer";
  std::string vehicle;  // empty: the scenario's first
  estimation::ExperimentOptions design;
  std::string out;
  void Check() const;
};

// The hypotheses of a --hypotheses list; throws core::InputError naming
// `flag` for an unknown name or a bad PWM.
std::vector<estimation::ControllerHypothesis> ParseHypothesisList(const std::string& list,
                                                                  const std::string& flag);

// Designs the run (estimation::DesignExperiment) and stages scenario.yaml (the
// scenario with its lamp placed, the robots' programs left out: ready to
// stage and film, or, with a program written in, to render),
// experiment.json and experiment.svg (each hypothesis' predicted path) in
// options.out, committed together.
estimation::ExperimentDesign Experiment(const ExperimentOptions& options);

}  // namespace crashlab::pipeline
