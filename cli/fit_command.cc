#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/fitting.h"
#include "cli/progress.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/scenario.h"
#include "estimation/reconstruction.h"
#include "estimation/sim_fit.h"

namespace crashlab::cli {
namespace {

struct FitArgs {
  std::string tracks;
  std::string vehicles;
  std::string out;
  bool quiet = false;
  FittingArgs fitting;
};

void RunFit(const FitArgs& args) {
  const estimation::TracksFile tracks = estimation::LoadTracksCsv(args.tracks);
  RunFitting(tracks, args.vehicles, args.fitting, args.out, args.quiet);
}

// The options of simulation in the loop that the flags set.
estimation::SimFitOptions SimFitOptionsOf(const SimulationFitArgs& args) {
  estimation::SimFitOptions options;
  options.fit_restitution = args.fit_restitution;
  options.fit_floor_friction = args.fit_friction;
  options.exposure_s = args.exposure_s;
  options.starts = args.starts;
  return options;
}

// Simulation in the loop with `args` on the scenario at `path`.
estimation::SimFitResult RunSimulationFit(const estimation::TracksFile& tracks,
                                          const std::string& path, const SimulationFitArgs& args,
                                          bool quiet) {
  const core::Scenario scenario = LoadScenarioForSimulationFit(path);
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
  ProgressBar bar("simulation fit");
  if (!quiet) options.progress = [&bar](int done, int total) { bar.Update(done, total); };
  return estimation::FitBySimulation(scenario, tracks.vehicles, tracks.source, options);
}

}  // namespace

core::Scenario LoadScenarioForSimulationFit(const std::string& path) {
  try {
    return core::LoadScenario(path);
  } catch (const core::InputError& e) {
    throw core::InputError(e.file(), e.line(), e.field(),
                           e.message() +
                               " (simulation in the loop needs a whole scenario: the robots' "
                               "motors, controllers, lights and floor; see docs/scenario.md)");
  }
}

void AddFitOptions(CLI::App* cmd, FittingArgs& args) {
  estimation::ReconstructionOptions& o = args.kinematic;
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
  SimulationFitArgs& s = args.simulation;
  CLI::Option* sim = cmd->add_flag(
      "--simulation-fit", s.enabled,
      "Also fit by simulation in the loop: refine each robot's start pose and speed so that the "
      "Bullet simulation of the --vehicles scenario reproduces the tracks; writes "
      "simulation_fit.json (thousands of simulations: 10-60 s)");
  cmd->add_flag("--fit-restitution", s.fit_restitution,
                "Simulation fit: also fit the restitution between the vehicles")
      ->needs(sim);
  cmd->add_flag("--fit-friction", s.fit_friction, "Simulation fit: also fit the floor friction")
      ->needs(sim);
  cmd->add_option("--start-speed", s.start_speed,
                  "Simulation fit: 'cruising' (filmed already running: fit each motor's supply "
                  "voltage), 'free' (fit the start speed), or 'auto' (cruising if the scenario "
                  "starts every robot at `speed_mps: cruise`)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "cruising", "free"}))
      ->needs(sim);
  cmd->add_option_function<double>(
         "--exposure-ms", [&s](double ms) { s.exposure_s = 1e-3 * ms; },
         "Simulation fit: the camera's exposure time, modelled as motion blur (crashlab "
         "render's default is 8.333) [ms]; 0: instants")
      ->default_str("0")
      ->check(CLI::Range(0.0, 1000.0))
      ->needs(sim);
  cmd->add_option("--starts", s.starts,
                  "Simulation fit: Levenberg-Marquardt starts against local minima")
      ->capture_default_str()
      ->check(CLI::Range(1, 20))
      ->needs(sim);
}

FittingOutput RunFitting(const estimation::TracksFile& tracks, const std::string& vehicles_path,
                         const FittingArgs& args, const std::filesystem::path& out, bool quiet) {
  // Every option is checked before any work.
  args.kinematic.Check();
  if (args.simulation.enabled) SimFitOptionsOf(args.simulation).Check();
  // Everything is read and computed before anything is written.
  // A whole scenario also gives the Braitenberg model its lights and floor.
  const std::optional<core::Scenario> world = core::LoadIfWholeScenario(vehicles_path);
  const std::vector<core::VehicleSpec> vehicles =
      world ? world->vehicles : core::LoadVehicles(vehicles_path);
  FittingOutput output{estimation::Reconstruct(tracks, vehicles, vehicles_path, args.kinematic,
                                               world ? &*world : nullptr),
                       std::nullopt};
  if (args.simulation.enabled) {
    output.simulation = RunSimulationFit(tracks, vehicles_path, args.simulation, quiet);
  }
  core::WriteFileAtomically(out / "reconstruction.json",
                            estimation::ReconstructionJson(output.reconstruction));
  const std::filesystem::path sim_fit_path = out / "simulation_fit.json";
  bool removed_stale = false;
  if (output.simulation) {
    core::WriteFileAtomically(sim_fit_path, estimation::SimFitJson(*output.simulation));
  } else {
    // A previous run's would sit beside this reconstruction as if it were of
    // these tracks.
    std::error_code ec;
    removed_stale = std::filesystem::remove(sim_fit_path, ec);
    if (ec) {
      std::fprintf(stderr,
                   "crashlab: warning: a previous run's %s is left: cannot remove it (%s)\n",
                   sim_fit_path.string().c_str(), ec.message().c_str());
    }
  }
  if (quiet) return output;
  if (removed_stale) {
    std::printf("removed %s: a previous run's simulation fit, not of these tracks\n",
                sim_fit_path.string().c_str());
  }
  const estimation::Reconstruction& rec = output.reconstruction;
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
  if (output.simulation) {
    const estimation::SimFitResult& sf = *output.simulation;
    std::printf("simulation in the loop (%d simulations): rms residual %.3f mm over %d points\n",
                sf.simulations, 1e3 * sf.rms_residual_m, sf.observations);
    for (const auto& v : sf.vehicles) {
      std::printf("  %s at t=%.3f s: speed %.4f +- %.4f m/s, heading %.3f +- %.3f deg\n",
                  v.name.c_str(), sf.t0_s, v.speed_mps.value, v.speed_mps.sigma.value_or(NAN),
                  v.heading_rad.value * 180 / M_PI, v.heading_rad.sigma.value_or(NAN) * 180 / M_PI);
    }
    if (sf.impact_restitution) {
      const estimation::Estimate& e = *sf.impact_restitution;
      std::printf("  restitution at the impact %.3f, 95 %% [%.3f, %.3f]", e.value, e.lower,
                  e.upper);
      if (sf.restitution_sigma_bound) {
        std::printf("; Cramer-Rao bound on its sigma %.3f (at the noise the fit assumes)",
                    *sf.restitution_sigma_bound);
      }
      std::printf("\n");
    }
    if (sf.floor_friction) {
      const estimation::Estimate& e = *sf.floor_friction;
      std::printf("  floor friction %.3f, 95 %% [%.3f, %.3f]\n", e.value, e.lower, e.upper);
    }
    for (const auto& w : sf.warnings)
      std::fprintf(stderr, "warning (simulation fit): %s\n", w.c_str());
    std::printf("wrote %s\n", (out / "simulation_fit.json").string().c_str());
  }
  return output;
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
  AddFitOptions(cmd, args->fitting);
  cmd->callback([args] { RunFit(*args); });
}

}  // namespace crashlab::cli
