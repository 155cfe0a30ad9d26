// crashlab fit TRACKS.csv --vehicles FILE --out DIR, and the fit options
// that `reconstruct` shares.
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/print.h"
#include "cli/progress.h"
#include "pipeline/fit.h"

namespace crashlab::cli {

void AddFitOptions(CLI::App* cmd, pipeline::FitOptions& options) {
  estimation::ReconstructionOptions& o = options.kinematic;
  cmd->add_option("--pre-window-s", o.pre_window_s, "Fit window before the impact [s]")
      ->capture_default_str()
      ->check(FiniteRange(1e-3, 60.0));
  cmd->add_option("--post-window-s", o.post_window_s, "Fit window after the impact [s]")
      ->capture_default_str()
      ->check(FiniteRange(1e-3, 60.0));
  cmd->add_option("--exclude-s", o.exclude_s,
                  "Leave out points this close to the impact (blurred frames) [s]")
      ->capture_default_str()
      ->check(FiniteRange(0.0, 10.0));
  cmd->add_option("--noise-sigma-m", o.fit.noise_sigma_m,
                  "Position noise per axis [m]; 0 estimates it from the residuals")
      ->capture_default_str()
      ->check(FiniteRange(0.0, 1.0));
  cmd->add_option_function<std::string>(
         "--about",
         [&o](const std::string& text) {
           double x = 0.0, y = 0.0;
           char rest = 0;
           if (std::sscanf(text.c_str(), "%lf,%lf%c", &x, &y, &rest) != 2 || !std::isfinite(x) ||
               !std::isfinite(y)) {
             throw CLI::ValidationError(
                 "--about", "expected X,Y in metres (e.g. 0.2,-0.1), got '" + text + "'");
           }
           o.about_m = std::array<double, 2>{x, y};
         },
         "The point the pair's angular momentum is taken about, X,Y in the tracks' floor frame [m] "
         "(default: their centre of mass at the impact)")
      ->type_name("X,Y");
  pipeline::SimulationFitOptions& s = options.simulation;
  // `reconstruct` runs simulation in the loop by default (where it can);
  // `fit` when asked.
  const bool by_default = s.enabled;
  CLI::Option* sim = nullptr;
  if (by_default) {
    CLI::Option* skip = cmd->add_flag_callback(
        "--no-simulation-fit", [&s] { s.enabled = false; },
        "Skip simulation in the loop (run by default when --vehicles is a whole scenario and the "
        "tracks collide: a few seconds; it writes simulation_fit.json)");
    cmd->add_flag_callback(
           "--simulation-fit", [&s] { s.when_possible = false; },
           "Require simulation in the loop: fail (exit 2) where it cannot run instead of "
           "skipping it")
        ->excludes(skip);
    cmd->add_flag_callback(
        "--no-fit-restitution", [&s] { s.fit_restitution = false; },
        "Simulation fit: hold the restitution at the scenario's instead of fitting it");
  } else {
    sim = cmd->add_flag(
        "--simulation-fit", s.enabled,
        "Also fit by simulation in the loop: refine each robot's start pose and speed so that "
        "the Bullet simulation of the --vehicles scenario reproduces the tracks; writes "
        "simulation_fit.json (a few seconds on two cores)");
    cmd->add_flag("--fit-restitution", s.fit_restitution,
                  "Simulation fit: also fit the restitution between the vehicles")
        ->needs(sim);
  }
  auto needs_sim = [sim](CLI::Option* flag) { return sim ? flag->needs(sim) : flag; };
  needs_sim(cmd->add_flag("--fit-friction", s.fit_friction,
                          "Simulation fit: also fit the floor friction"));
  needs_sim(cmd->add_option("--start-speed", s.start_speed,
                            "Simulation fit: 'cruising' (filmed already running: fit each motor's "
                            "supply voltage), 'free' (fit the start speed), or 'auto' (cruising if "
                            "the scenario starts every robot at `speed_mps: cruise`)")
                ->capture_default_str()
                ->check(CLI::IsMember({"auto", "cruising", "free"})));
  needs_sim(cmd->add_option_function<double>(
                   "--exposure-ms", [&s](double ms) { s.exposure_s = 1e-3 * ms; },
                   "Simulation fit: the camera's exposure time, modelled as motion blur (crashlab "
                   "render's default is 8.333) [ms]; 0: instants")
                ->default_str("0")
                ->check(FiniteRange(0.0, 1000.0)));
  needs_sim(cmd->add_option("--starts", s.starts,
                            "Simulation fit: Levenberg-Marquardt starts against local minima")
                ->capture_default_str()
                ->check(CLI::Range(1, 20)));
}

void AddFitCommand(CLI::App& app) {
  struct Args {
    std::string tracks;
    std::string vehicles;
    std::string out;
    bool quiet = false;
    pipeline::FitOptions options;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = AddSubcommand(app, "fit");
  cmd->add_option("tracks", a->tracks, "Tracks CSV with columns t_s,vehicle,x_m,y_m (by name)")
      ->required();
  cmd->add_option("--vehicles", a->vehicles,
                  "Scenario or vehicles-only YAML with the vehicles' names, masses and sizes")
      ->required();
  cmd->add_option("--out", a->out, "Output directory (created if missing)")->required();
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  AddFitOptions(cmd, a->options);
  cmd->callback([a] {
    pipeline::FitOutput output;
    {
      ProgressBars bars(a->quiet);
      output = pipeline::Fit(a->tracks, a->vehicles, a->options, a->out, bars.Callback());
    }
    if (!a->quiet) PrintFit(output, a->out);
  });
}

}  // namespace crashlab::cli
