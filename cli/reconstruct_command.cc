// crashlab reconstruct: track the vehicles in footage, then fit the collision.
#include <memory>

#include "cli/commands.h"
#include "cli/fitting.h"
#include "cli/tracking.h"
#include "estimation/reconstruction.h"
#include "video/tracker.h"

namespace crashlab::cli {
namespace {

struct ReconstructArgs {
  TrackArgs track;
  FittingArgs fit;
};

void RunReconstruct(const ReconstructArgs& a) {
  // A vehicles-only file fails simulation in the loop: say so before tracking.
  if (a.fit.simulation.enabled) LoadScenarioForSimulationFit(a.track.vehicles);
  const TrackingOutput tracked = RunTracking(a.track);
  const estimation::TracksFile tracks = estimation::ParseTracksCsv(
      video::TracksCsv(tracked.names, tracked.result), a.track.out + "/tracks.csv");
  RunFitting(tracks, a.track.vehicles, a.fit, a.track.out, a.track.quiet);
}

}  // namespace

void AddReconstructCommand(CLI::App& app) {
  auto a = std::make_shared<ReconstructArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reconstruct",
      "Track the vehicles in footage (every option of 'track'), then reconstruct the collision "
      "(every option of 'fit'); write tracks.csv and reconstruction.json (and "
      "simulation_fit.json with --simulation-fit)");
  AddTrackOptions(cmd, a->track);
  AddFitOptions(cmd, a->fit);
  cmd->callback([a] { RunReconstruct(*a); });
}

}  // namespace crashlab::cli
