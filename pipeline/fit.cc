#include "pipeline/fit.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "core/error.h"
#include "core/input_file.h"

namespace crashlab::pipeline {
namespace {

constexpr const char* kSimulationFitFile = "simulation_fit.json";

// The options of simulation in the loop that the flags set (the start speed
// model is the scenario's, below).
estimation::SimFitOptions SimFitOptionsOf(const SimulationFitOptions& args) {
  estimation::SimFitOptions options;
  options.fit_restitution = args.fit_restitution;
  options.fit_floor_friction = args.fit_friction;
  options.exposure_s = args.exposure_s;
  options.starts = args.starts;
  options.guess_before_s = args.guess_before_s;
  options.jobs = args.jobs;
  options.spare_threads = args.spare_threads;
  return options;
}

estimation::SimFitResult RunSimulationFit(const core::TracksFile& tracks,
                                          const core::Scenario& scenario,
                                          const SimulationFitOptions& args,
                                          const Progress& progress) {
  estimation::SimFitOptions options = SimFitOptionsOf(args);
  if (args.start_speed == "auto") {
    const bool all_cruising =
        std::all_of(scenario.vehicles.begin(), scenario.vehicles.end(),
                    [](const core::VehicleSpec& v) { return v.start.cruising; });
    options.start_speed =
        all_cruising ? estimation::StartSpeedModel::kCruising : estimation::StartSpeedModel::kFree;
  } else {
    options.start_speed = args.start_speed == "cruising" ? estimation::StartSpeedModel::kCruising
                                                         : estimation::StartSpeedModel::kFree;
  }
  if (progress) {
    options.progress = [&progress](int done, int total) {
      progress("simulation fit", done, total);
    };
  }
  return estimation::FitBySimulation(scenario, tracks.vehicles, tracks.source, options);
}

// Two discs whose centres met farther apart or closer than their stated
// diameters say (ImpactEstimate::contact_distance, the windows' paths
// bending) by more than 3 % and 2 sigma: simulation in the loop takes the
// measured distance, both diameters scaled by one factor, and the returned
// warning says so. Beyond 30 % it is more than a size misread (a wrong
// calibration, a tracker off the pucks): the sizes stay, and it warns.
std::optional<std::string> DiscsFromContact(const estimation::Reconstruction& rec,
                                            core::Scenario* scenario) {
  if (!rec.impact || !rec.impact->contact_distance || scenario->vehicles.size() != 2) {
    return std::nullopt;
  }
  core::VehicleSpec& a = scenario->vehicles[0];
  core::VehicleSpec& b = scenario->vehicles[1];
  if (a.body != core::BodyKind::kPuck || b.body != core::BodyKind::kPuck) return std::nullopt;
  const core::Estimate& d = rec.impact->contact_distance->distance_m;
  const double stated = 0.5 * (a.length_m + b.length_m);
  if (!d.sigma || std::abs(d.value - stated) <= std::max(0.03 * stated, 2.0 * *d.sigma)) {
    return std::nullopt;
  }
  const double ratio = d.value / stated;
  char text[640];
  const int n = std::snprintf(
      text, sizeof text,
      "'%s' and '%s' met with their centres %.4f +- %.4f m apart (where the kinematic windows' "
      "paths bend, at t=%.3f s), where their stated diameters (%.3f and %.3f m) give %.4f m "
      "(%+.0f %%): ",
      a.name.c_str(), b.name.c_str(), d.value, *d.sigma, rec.impact->contact_distance->t_s,
      a.length_m, b.length_m, stated, 100.0 * (ratio - 1.0));
  if (ratio < 0.7 || ratio > 1.3) {
    std::snprintf(text + n, sizeof text - n,
                  "more than a misread size; simulation in the loop keeps the stated sizes: check "
                  "diameter_m, the calibration, and whether the tracker follows the pucks "
                  "(--overlay)");
    return std::string(text);
  }
  for (core::VehicleSpec* v : {&a, &b}) {
    v->length_m *= ratio;
    v->width_m *= ratio;
  }
  std::snprintf(text + n, sizeof text - n,
                "simulation in the loop uses discs %.3f and %.3f m across (each diameter x%.3f), "
                "the distance at which they met; check diameter_m (a puck may look larger than "
                "the rim it strikes with)",
                a.length_m, b.length_m, ratio);
  return std::string(text);
}

// Why simulation in the loop cannot run on these tracks (empty: it can).
std::string SimulationFitObstacle(const core::TracksFile& tracks,
                                  const core::VehiclesFile& vehicles,
                                  const estimation::Reconstruction& reconstruction) {
  for (const core::VehicleSpec& v : vehicles.vehicles) {
    if (!v.passive() && !vehicles.scenario) {
      return "'" + v.name +
             "' is a robot in a vehicles-only file (simulating it needs a whole scenario: its "
             "motors, program, lights and floor)";
    }
  }
  if (!reconstruction.impact) return "no collision in the tracks";
  try {
    CheckTrackRowsForSimulation(tracks, "simulation in the loop");
  } catch (const core::InputError& e) {
    return e.message();
  }
  const std::vector<core::VehicleSpec>& simulated = vehicles.vehicles;
  if (tracks.vehicles.size() != simulated.size()) {
    return "the scenario has " + std::to_string(simulated.size()) + " vehicles, the tracks " +
           std::to_string(tracks.vehicles.size());
  }
  for (const estimation::VehicleTrack& t : tracks.vehicles) {
    if (std::none_of(simulated.begin(), simulated.end(),
                     [&](const core::VehicleSpec& v) { return v.name == t.name; })) {
      return "the scenario has no vehicle named '" + t.name + "'";
    }
  }
  return "";
}

}  // namespace

void SimulationFitOptions::Check() const {
  if (start_speed != "auto" && start_speed != "cruising" && start_speed != "free") {
    throw core::InputError("", 0, "--start-speed",
                           "expected auto, cruising or free, got '" + start_speed + "'");
  }
  if (!std::isfinite(exposure_s) || exposure_s < 0.0 || exposure_s > 1.0) {
    throw core::InputError("", 0, "--exposure-ms", "expected a finite time in [0, 1000] ms");
  }
  if (starts < 1 || starts > 20) throw core::InputError("", 0, "--starts", "expected 1-20");
  if (jobs < 0 || jobs > 256) throw core::InputError("", 0, "--jobs", "expected 0-256");
}

void FitOptions::Check() const {
  kinematic.Check();
  simulation.Check();
  if (simulation.enabled) SimFitOptionsOf(simulation).Check();
}

core::Scenario ScenarioForSimulationFit(const core::VehiclesFile& vehicles) {
  if (vehicles.scenario) return *vehicles.scenario;
  for (const core::VehicleSpec& v : vehicles.vehicles) {
    if (!v.passive()) {
      throw core::InputError(vehicles.path, v.source_line, "body",
                             "'" + v.name +
                                 "' is a robot: simulation in the loop needs a whole scenario "
                                 "(the robots' motors, controllers, lights and floor; see "
                                 "docs/scenario.md), or a puck or cart here");
    }
  }
  return core::PassiveScenario(vehicles, 1.0);  // the fit sets the duration from the tracks
}

std::vector<bool> MassesGiven(const core::VehiclesFile& file) {
  std::vector<bool> given(file.vehicles.size(), false);
  if (file.path.empty() || !std::filesystem::is_regular_file(file.path)) return given;
  const YAML::Node root = YAML::Load(core::ReadInputFile(file.path, "vehicles file"));
  const YAML::Node list = root["vehicles"];
  if (!list.IsSequence()) return given;
  for (std::size_t k = 0; k < file.vehicles.size(); ++k) {
    for (const YAML::Node& entry : list) {
      if (entry.IsMap() && entry["name"] &&
          entry["name"].as<std::string>() == file.vehicles[k].name) {
        given[k] = static_cast<bool>(entry["mass_kg"]);
      }
    }
  }
  return given;
}

void CheckTrackRowsForSimulation(const core::TracksFile& tracks, const std::string& what) {
  std::size_t rows = 0;
  for (const core::VehicleTrack& t : tracks.vehicles) rows += t.points.size();
  if (rows > kMaxSimulatedTrackRows) {
    throw core::InputError(tracks.source, 0, "",
                           std::to_string(rows) + " track rows: " + what + " takes at most " +
                               std::to_string(kMaxSimulatedTrackRows) +
                               " (every simulation is compared with every row); keep every "
                               "n-th row, or the seconds around the crash");
  }
}

FitOutput FitTracks(const core::TracksFile& tracks, const core::VehiclesFile& vehicles,
                    const FitOptions& options, core::OutputDir& out, const Progress& progress,
                    const std::vector<std::string>& tracking_warnings) {
  options.Check();
  const SimulationFitOptions& sim = options.simulation;
  if (sim.enabled && !sim.when_possible) ScenarioForSimulationFit(vehicles);
  if (sim.enabled && !sim.when_possible) {
    CheckTrackRowsForSimulation(tracks, "simulation in the loop");
  }
  // Everything is read and computed before anything is written. A whole
  // scenario also gives the Braitenberg model its lights and floor.
  const core::Scenario* world = vehicles.scenario ? &*vehicles.scenario : nullptr;
  FitOutput output;
  // Simulation in the loop fits the whole tracks, so it answers where a
  // kinematic window is too short to fit (the check then says why).
  estimation::ReconstructionOptions kinematic = options.kinematic;
  kinematic.impact_without_windows = sim.enabled;
  output.reconstruction =
      estimation::Reconstruct(tracks, vehicles.vehicles, vehicles.path, kinematic, world);
  auto& warnings = output.reconstruction.warnings;
  warnings.insert(warnings.begin(), tracking_warnings.begin(), tracking_warnings.end());
  if (sim.enabled && sim.when_possible) {
    output.simulation_skipped = SimulationFitObstacle(tracks, vehicles, output.reconstruction);
  }
  const std::string windows_missing =
      output.reconstruction.impact ? output.reconstruction.impact->windows_missing : "";
  if (!windows_missing.empty() && !output.simulation_skipped.empty()) {
    throw core::InputError(tracks.source, 0, "vehicle",
                           windows_missing +
                               "; simulation in the loop, which fits the whole tracks, cannot "
                               "answer instead: " +
                               output.simulation_skipped);
  }
  if (sim.enabled && output.simulation_skipped.empty()) {
    SimulationFitOptions fitted = sim;
    if (!vehicles.scenario) {
      // A vehicles-only file states no restitution, and its floor's friction
      // only where `floor: {friction: F}` says it.
      fitted.fit_restitution = true;
      fitted.fit_friction = fitted.fit_friction || !vehicles.floor_friction;
    }
    if (output.reconstruction.impact) fitted.guess_before_s = output.reconstruction.impact->t_s;
    core::Scenario scenario = ScenarioForSimulationFit(vehicles);
    if (const auto note = DiscsFromContact(output.reconstruction, &scenario)) {
      warnings.push_back(*note);
    }
    output.simulation = RunSimulationFit(tracks, scenario, fitted, progress);
    // The fitted simulation is the answer, unless it is one the vehicles
    // cannot have been.
    estimation::AdoptSimulationAnswer(*output.simulation, &output.reconstruction);
    if (!output.simulation->failure.empty()) {
      if (!windows_missing.empty()) {
        throw core::InputError(tracks.source, 0, "vehicle",
                               windows_missing +
                                   "; and simulation in the loop, which fits the "
                                   "whole tracks, failed: " +
                                   output.simulation->failure);
      }
      warnings.push_back("the simulation in the loop failed: " + output.simulation->failure +
                         "; the answer is the kinematic windows'");
    }
  }
  const std::vector<bool> given = MassesGiven(vehicles);
  for (std::size_t k = 0; k < vehicles.vehicles.size(); ++k) {
    char text[160];
    std::snprintf(text, sizeof text, "%s %.4g kg (%s)", vehicles.vehicles[k].name.c_str(),
                  vehicles.vehicles[k].mass_kg,
                  given[k] ? "the vehicles file" : "the default: the vehicles file gives none");
    output.masses.push_back(text);
  }
  out.Write("reconstruction.json", estimation::ReconstructionJson(output.reconstruction));
  out.Write("motion.csv", estimation::MotionCsv(output.reconstruction, tracks, options.kinematic));
  if (output.simulation) out.Write(kSimulationFitFile, estimation::SimFitJson(*output.simulation));
  return output;
}

FitOutput Fit(const std::string& tracks_path, const std::string& vehicles_path,
              const FitOptions& options, const std::string& out_path, const Progress& progress) {
  options.Check();
  const core::TracksFile tracks = core::LoadTracksCsv(tracks_path);
  const core::VehiclesFile vehicles = core::LoadVehiclesFile(vehicles_path);
  core::OutputDir out(out_path);
  FitOutput output = FitTracks(tracks, vehicles, options, out, progress);
  output.removed_stale = out.Commit({kSimulationFitFile});
  return output;
}

}  // namespace crashlab::pipeline
