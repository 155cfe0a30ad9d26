// crashlab fit: the collision reconstructed from tracks (reconstruction.json)
// and, on request, the simulation fitted to them (simulation_fit.json).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/output_dir.h"
#include "core/scenario.h"
#include "estimation/reconstruction.h"
#include "estimation/sim_fit.h"
#include "pipeline/progress.h"

namespace crashlab::pipeline {

// Simulation in the loop (estimation/sim_fit.h), off unless asked for.
struct SimulationFitOptions {
  bool enabled = false;
  // With `enabled`: run it only where it can (a whole scenario naming every
  // tracked vehicle, and an impact in the tracks), else skip it and say why
  // (FitOutput::simulation_skipped) instead of failing. `reconstruct`'s
  // default.
  bool when_possible = false;
  bool fit_restitution = false;
  bool fit_friction = false;
  // "auto": cruising when every vehicle of the scenario starts cruising
  // (`speed_mps: cruise`), else "free"; or "cruising".
  std::string start_speed = "auto";
  double exposure_s = 0.0;  // the camera's exposure, modelled as motion blur [s]
  int starts = 3;           // Levenberg-Marquardt starts
  // The impact the kinematic reconstruction found: the initial guess stays
  // before it (estimation::SimFitOptions). FitTracks sets it.
  std::optional<double> guess_before_s;
  // Threads for its simulations; 0: one per core (a batch, whose inputs run
  // side by side, gives 1). The result is the same for any number.
  int jobs = 0;
  // More threads to borrow while they are spare (a batch's, once it has no
  // input left for them); not owned, may be null.
  core::SpareThreads* spare_threads = nullptr;
  // Throws core::InputError naming the flag for a value out of range.
  void Check() const;
};

struct FitOptions {
  estimation::ReconstructionOptions kinematic;
  SimulationFitOptions simulation;
  // Throws core::InputError naming the option for a value out of range.
  void Check() const;
};

struct FitOutput {
  estimation::Reconstruction reconstruction;
  std::optional<estimation::SimFitResult> simulation;
  // Why simulation in the loop was not run although asked for where
  // possible (SimulationFitOptions::when_possible); empty otherwise.
  std::string simulation_skipped;
  // A previous run's simulation_fit.json removed (not of these tracks).
  std::vector<std::string> removed_stale;
  // Which mass each vehicle was given, and from where ("red 0.05 kg (the
  // vehicles file)").
  std::vector<std::string> masses;
};

// Whether each vehicle of `file` (in its order) has its mass_kg in the file;
// core::VehicleSpec keeps the value only, the default where none is given.
// False for a file not on disk (parsed from text).
std::vector<bool> MassesGiven(const core::VehiclesFile& file);

// Reconstructs the collision in `tracks` with the vehicles (masses, sizes)
// of `vehicles`, and with simulation in the loop the scenario there;
// computes everything, then stages reconstruction.json (and
// simulation_fit.json) in `out`. Throws core::InputError for bad input, a
// vehicles-only file for simulation in the loop included. `tracking_warnings`
// (what the tracker doubted) lead the reconstruction's warnings.
FitOutput FitTracks(const core::TracksFile& tracks, const core::VehiclesFile& vehicles,
                    const FitOptions& options, core::OutputDir& out, const Progress& progress,
                    const std::vector<std::string>& tracking_warnings = {});

// Reads the tracks file and the vehicles file, FitTracks into `out_path`,
// committed (removing a previous run's simulation_fit.json when none is
// written).
FitOutput Fit(const std::string& tracks_path, const std::string& vehicles_path,
              const FitOptions& options, const std::string& out_path, const Progress& progress);

// The scenario of `vehicles` for simulation in the loop: a whole scenario, or
// a vehicles-only file's passive bodies (core::PassiveScenario); throws
// core::InputError naming a robot of a vehicles-only file (its drive is not
// described).
core::Scenario ScenarioForSimulationFit(const core::VehiclesFile& vehicles);

// The most track rows (all vehicles) simulation in the loop and `identify`
// fit: each of their thousands of simulations is compared with every row,
// so more would run for many minutes (ten minutes of a 60 fps clip of two
// robots is 72000 rows).
inline constexpr std::size_t kMaxSimulatedTrackRows = 100000;

// Throws core::InputError naming the tracks file when it holds more than
// kMaxSimulatedTrackRows rows; `what` names the work ("simulation in the
// loop").
void CheckTrackRowsForSimulation(const core::TracksFile& tracks, const std::string& what);

}  // namespace crashlab::pipeline
