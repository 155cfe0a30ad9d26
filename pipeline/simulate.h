// crashlab simulate: a scenario through the Bullet simulation, written as
// trajectory.csv, events.json and scenario.resolved.yaml.
#pragma once

#include <string>
#include <vector>

#include "core/output_dir.h"
#include "core/scenario.h"
#include "sim/simulation.h"

namespace crashlab::pipeline {

struct SimulateOptions {
  std::string scenario;  // scenario file (docs/scenario.md)
  std::string out;       // output folder
  // Throws core::InputError naming the field for a missing value.
  void Check() const;
};

struct SimulateOutput {
  core::Scenario scenario;
  std::vector<std::string> names;  // the vehicles', in the scenario's order
  sim::SimResult result;
};

// Simulates `scenario` and throws core::InputError (naming `source`) if the
// simulation diverged: a state that is not finite, from values that are in
// range one by one but not together (a heavy robot on tiny wheels).
sim::SimResult SimulateChecked(const core::Scenario& scenario, const std::string& source);

// The files of a simulation, staged into `out` under `prefix` ("" or a
// subfolder, "render/").
void WriteSimulation(const core::Scenario& scenario, const sim::SimResult& result,
                     core::OutputDir& out, const std::string& prefix = "");

// Loads, simulates, writes and commits. Throws core::InputError for bad input,
// before anything is written.
SimulateOutput Simulate(const SimulateOptions& options);

}  // namespace crashlab::pipeline
