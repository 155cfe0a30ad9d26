#include "pipeline/reconstruct.h"

#include <cstdio>

#include "core/error.h"

namespace crashlab::pipeline {
namespace {

// The vehicles' masses: the vehicles file's where it gives one; else, with
// --trk-mass-unit, the Tracker project's track of the vehicle's name; else
// the default. A project's masses have no unit unless it names one (the
// tethered clip's are 1.0 and 1.35), so they are never taken as kg
// silently. `masses` says which was used, and from where.
core::VehiclesFile WithProjectMasses(const core::VehiclesFile& file, const TrackOutput& tracked,
                                     const std::string& mass_unit,
                                     std::vector<std::string>* masses) {
  core::VehiclesFile used = file;
  const std::vector<bool> given = MassesGiven(file);
  for (std::size_t k = 0; k < used.vehicles.size(); ++k) {
    core::VehicleSpec& v = used.vehicles[k];
    const std::optional<double> raw =
        k < tracked.trk_mass.size() ? tracked.trk_mass[k] : std::nullopt;
    const std::optional<double> kg =
        k < tracked.trk_mass_kg.size() ? tracked.trk_mass_kg[k] : std::nullopt;
    char text[320];
    if (given[k]) {
      std::snprintf(text, sizeof text, "%s %.4g kg (the vehicles file%s)", v.name.c_str(),
                    v.mass_kg, raw ? "; it wins over the Tracker project's" : "");
    } else if (kg) {
      v.mass_kg = *kg;
      if (used.scenario) used.scenario->vehicles[k].mass_kg = *kg;
      std::snprintf(text, sizeof text,
                    "%s %.4g kg (the Tracker project's %.4g, --trk-mass-unit %s)", v.name.c_str(),
                    *kg, raw.value_or(*kg), mass_unit.c_str());
    } else if (raw) {
      // A file that names a unit may name Tracker's default, not a choice.
      const std::string unit = tracked.trk_mass_unit.empty()
                                   ? "has no unit"
                                   : "is in '" + tracked.trk_mass_unit +
                                         "' by its file, Tracker's default whether chosen or not";
      std::snprintf(text, sizeof text,
                    "%s %.4g kg (the default: the vehicles file gives none; the Tracker project's "
                    "%.4g %s: --trk-mass-unit g|kg uses it)",
                    v.name.c_str(), v.mass_kg, *raw, unit.c_str());
    } else {
      std::snprintf(text, sizeof text, "%s %.4g kg (the default: the vehicles file gives none)",
                    v.name.c_str(), v.mass_kg);
    }
    masses->push_back(text);
  }
  return used;
}

}  // namespace

void ReconstructOptions::Check() const {
  track.Check();
  fit.Check();
}

ReconstructOutput ReconstructInto(const ReconstructOptions& options, core::OutputDir& out,
                                  const Progress& progress) {
  options.Check();
  const core::VehiclesFile vehicles = core::LoadVehiclesFile(options.track.vehicles);
  // A vehicles-only file fails simulation in the loop: say so before tracking.
  const SimulationFitOptions& sim = options.fit.simulation;
  if (sim.enabled && !sim.when_possible) ScenarioForSimulationFit(vehicles);
  ReconstructOutput output;
  output.tracked = TrackClip(options.track, vehicles, out, progress);
  if (output.tracked.result.summary.truncated) {
    throw core::InputError(options.track.video, 0, "",
                           output.tracked.result.summary.truncation +
                               "; nothing written ('crashlab track --keep-truncated' keeps the "
                               "tracks up to the failure, for 'crashlab fit')");
  }
  std::vector<std::string> masses;
  const core::VehiclesFile used =
      WithProjectMasses(vehicles, output.tracked, options.track.trk_mass_unit, &masses);
  // What the tracker doubted is part of the answer's warnings too.
  output.fitted =
      FitTracks(output.tracked.tracks, used, options.fit, out, progress, output.tracked.warnings);
  output.fitted.masses = masses;
  return output;
}

ReconstructOutput Reconstruct(const ReconstructOptions& options, const Progress& progress) {
  options.Check();
  core::OutputDir out(options.track.out);
  ReconstructOutput output = ReconstructInto(options, out, progress);
  // A page of a previous run is stale when none is written now.
  std::vector<std::string> stale = {"simulation_fit.json"};
  if (!options.report) stale.push_back("report.html");
  output.fitted.removed_stale = out.Commit(stale);
  if (options.report) {
    ReportOptions report;
    report.folder = options.track.out;
    try {
      output.report = Report(report);
    } catch (const core::InputError& e) {
      output.report_error = e.what();
    }
  }
  return output;
}

}  // namespace crashlab::pipeline
