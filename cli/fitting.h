// The collision fit shared by `crashlab fit`, `crashlab reconstruct` and
// `crashlab demo`: its options, and a run that writes reconstruction.json
// (and, with simulation in the loop, simulation_fit.json).
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>

#include "core/scenario.h"
#include "estimation/reconstruction.h"
#include "estimation/sim_fit.h"

namespace crashlab::cli {

// Simulation in the loop (estimation/sim_fit.h), off unless asked for.
struct SimulationFitArgs {
  bool enabled = false;
  bool fit_restitution = false;
  bool fit_friction = false;
  // "auto": cruising when every vehicle of the scenario starts cruising
  // (`speed_mps: cruise`), else free.
  std::string start_speed = "auto";
  double exposure_s = 0.0;  // --exposure-ms
  int starts = 3;
};

struct FittingArgs {
  estimation::ReconstructionOptions kinematic;
  SimulationFitArgs simulation;
};

// Registers the options of `crashlab fit` (fit windows, noise, simulation in
// the loop) on `cmd`.
void AddFitOptions(CLI::App* cmd, FittingArgs& args);

struct FittingOutput {
  estimation::Reconstruction reconstruction;
  std::optional<estimation::SimFitResult> simulation;
};

// The scenario at `path` for simulation in the loop; its InputError says
// that a whole scenario is needed (not a vehicles-only file).
core::Scenario LoadScenarioForSimulationFit(const std::string& path);

// Reconstructs the collision in `tracks` with the vehicles (masses, sizes)
// of `vehicles_path`, and with simulation in the loop the scenario there;
// computes everything, then writes out/reconstruction.json (and
// out/simulation_fit.json) and prints a summary unless quiet. Throws
// core::InputError for bad input, before anything is written.
FittingOutput RunFitting(const estimation::TracksFile& tracks, const std::string& vehicles_path,
                         const FittingArgs& args, const std::filesystem::path& out, bool quiet);

}  // namespace crashlab::cli
