#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/fitting.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/scenario.h"
#include "estimation/reconstruction.h"

namespace crashlab::cli {
namespace {

struct FitArgs {
  std::string tracks;
  std::string vehicles;
  std::string out;
  bool quiet = false;
  estimation::ReconstructionOptions options;
};

void RunFit(const FitArgs& args) {
  // Everything is read and computed before anything is written.
  const estimation::TracksFile tracks = estimation::LoadTracksCsv(args.tracks);
  RunFitting(tracks, args.vehicles, args.options, args.out, args.quiet);
}

}  // namespace

void AddFitOptions(CLI::App* cmd, estimation::ReconstructionOptions& o) {
  cmd->add_option("--pre-window-s", o.pre_window_s, "Fit window before the impact [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--post-window-s", o.post_window_s, "Fit window after the impact [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--exclude-s", o.exclude_s,
                  "Leave out points this close to the impact (blurred frames) [s]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--noise-sigma-m", o.fit.noise_sigma_m,
                  "Position noise per axis [m]; 0 estimates it from the residuals")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

estimation::Reconstruction RunFitting(const estimation::TracksFile& tracks,
                                      const std::string& vehicles_path,
                                      const estimation::ReconstructionOptions& options,
                                      const std::filesystem::path& out, bool quiet) {
  if (const std::string e = options.Check(); !e.empty()) {
    throw core::InputError("", 0, "fit options", e);
  }
  const std::vector<core::VehicleSpec> vehicles = core::LoadVehicles(vehicles_path);
  const estimation::Reconstruction rec =
      estimation::Reconstruct(tracks, vehicles, vehicles_path, options);
  core::WriteFileAtomically(out / "reconstruction.json", estimation::ReconstructionJson(rec));
  if (quiet) return rec;
  const auto& im = rec.impact;
  std::printf(
      "impact at t=%.3f s: impulse %.4f N s, restitution %.3f, energy lost %.4f J, "
      "momentum residual %.1f%% of the impulse\n",
      im.t_s, im.impulse_ns.value, im.restitution.value, im.energy_lost_j.value,
      100.0 * im.momentum_residual_relative);
  for (std::size_t i = 0; i < rec.vehicles.size(); ++i) {
    const auto& v = rec.vehicles[i];
    std::printf("  %s: %s, before %.3f m/s, after %.3f m/s, dv %.3f m/s\n", v.name.c_str(),
                estimation::MotionModelName(v.pre_fit.selected), v.pre_impact.speed_mps.value,
                v.post_impact.speed_mps.value, im.delta_v_mps[i].value);
  }
  for (const auto& w : rec.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::printf("wrote %s\n", (out / "reconstruction.json").string().c_str());
  return rec;
}

void AddFitCommand(CLI::App& app) {
  auto args = std::make_shared<FitArgs>();
  CLI::App* cmd = app.add_subcommand(
      "fit",
      "Reconstruct a two-vehicle collision from tracks (trajectory.csv or tracks.csv): impact "
      "time, speeds and headings before and after, delta-v, restitution; write "
      "reconstruction.json");
  cmd->add_option("tracks", args->tracks, "Tracks CSV with columns t_s,vehicle,x_m,y_m (by name)")
      ->required();
  cmd->add_option("--vehicles", args->vehicles,
                  "Scenario or vehicles-only YAML with the vehicles' names, masses and sizes")
      ->required();
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->required();
  cmd->add_flag("--quiet,-q", args->quiet, "Print nothing on success");
  AddFitOptions(cmd, args->options);
  cmd->callback([args] { RunFit(*args); });
}

}  // namespace crashlab::cli
