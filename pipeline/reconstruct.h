// crashlab reconstruct: track the vehicles in footage, then fit the
// collision, into one output folder.
#pragma once

#include <optional>
#include <string>

#include "pipeline/fit.h"
#include "pipeline/progress.h"
#include "pipeline/report.h"
#include "pipeline/track.h"

namespace crashlab::pipeline {

struct ReconstructOptions {
  TrackOptions track;  // track.out is the output folder
  // Simulation in the loop by default, the restitution fitted, wherever it
  // can run (SimulationFitOptions::when_possible).
  FitOptions fit = [] {
    FitOptions f;
    f.simulation.enabled = f.simulation.when_possible = f.simulation.fit_restitution = true;
    return f;
  }();
  // Also write the folder's page, report.html (crashlab report), after the
  // outputs are in place.
  bool report = true;
  void Check() const;
};

struct ReconstructOutput {
  TrackOutput tracked;
  FitOutput fitted;
  std::optional<ReportOutput> report;  // the page, when written
  std::string report_error;            // why the page could not be written
};

// Tracks, fits and commits tracks.csv, reconstruction.json (and
// simulation_fit.json) together; then writes the page (options.report): a
// page that cannot be written is said (report_error), the outputs stay. Throws core::InputError for
// bad input (a vehicles-only file for simulation in the loop before tracking); nothing is written
// then.
ReconstructOutput Reconstruct(const ReconstructOptions& options, const Progress& progress);

// The same, staged into `out` (options.track.out unused) and not committed:
// for a caller that adds files of its own to the set (crashlab batch).
ReconstructOutput ReconstructInto(const ReconstructOptions& options, core::OutputDir& out,
                                  const Progress& progress);

}  // namespace crashlab::pipeline
