#include "pipeline/reconstruct.h"

#include "core/error.h"

namespace crashlab::pipeline {

void ReconstructOptions::Check() const {
  track.Check();
  fit.Check();
}

ReconstructOutput Reconstruct(const ReconstructOptions& options, const Progress& progress) {
  options.Check();
  const core::VehiclesFile vehicles = core::LoadVehiclesFile(options.track.vehicles);
  // A vehicles-only file fails simulation in the loop: say so before tracking.
  const SimulationFitOptions& sim = options.fit.simulation;
  if (sim.enabled && !sim.when_possible) ScenarioForSimulationFit(vehicles);
  core::OutputDir out(options.track.out);
  ReconstructOutput output;
  output.tracked = TrackClip(options.track, vehicles, out, progress);
  if (output.tracked.result.summary.truncated) {
    throw core::InputError(options.track.video, 0, "",
                           output.tracked.result.summary.truncation +
                               "; nothing written ('crashlab track --keep-truncated' keeps the "
                               "tracks up to the failure, for 'crashlab fit')");
  }
  output.fitted = FitTracks(output.tracked.tracks, vehicles, options.fit, out, progress);
  output.fitted.removed_stale = out.Commit({"simulation_fit.json"});
  return output;
}

}  // namespace crashlab::pipeline
