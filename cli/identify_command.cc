// crashlab identify INPUT --scenario FILE --out DIR: which program is the
// robot running?
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/print.h"
#include "cli/progress.h"
#include "core/estimate.h"
#include "pipeline/identify.h"

namespace crashlab::cli {
namespace {

// A number as a person reads it (no exponent); "unbounded" if infinite.
std::string Readable(double x) {
  return std::isfinite(x) ? core::FormatGrouped(x) : std::string("unbounded");
}

// How many runs a lamp needs for a weight of 0.99 on the truth, in words.
std::string RunsText(double runs) {
  if (!std::isfinite(runs)) return "no number of runs tells them apart";
  if (runs <= 1.0) return "one run already gives a weight of 0.99 on the truth";
  return "about " + Readable(std::ceil(runs)) + " runs to a weight of 0.99 on the truth";
}

void PrintIdentification(const estimation::Identification& id) {
  std::fputs(id.BriefReport().c_str(), stdout);
  for (const std::string& w : id.warnings) {
    std::fprintf(stderr, "warning (%s): %s\n", id.vehicle.c_str(), w.c_str());
  }
}

}  // namespace

void AddIdentifyCommand(CLI::App& app) {
  struct Args {
    pipeline::IdentifyOptions options;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  pipeline::IdentifyOptions& o = a->options;
  CLI::App* cmd = AddSubcommand(app, "identify");
  cmd->add_option("input", o.input,
                  "The robot's tracks (tracks.csv, by its extension), or footage to track first "
                  "(every option of 'track'; the scenario is its vehicles file)")
      ->required();
  cmd->add_option("--scenario", o.scenario,
                  "The scenario as the footage was staged: lamps, floor, the robots' hardware "
                  "(their controller fields are ignored)")
      ->required();
  cmd->add_option("--out", o.out, "Output directory (created if missing)")->required();
  cmd->add_option("--hypothesis", o.hypothesis,
                  "A student's hypothesis: YAML with `controller:` in the scenario's syntax (and "
                  "`pwm:`, or `gains:` and `bias:`), optionally `name:`");
  cmd->add_option("--noise-sigma-m", o.fit.noise_sigma_m,
                  "Position noise per axis [m]; 0 estimates it from the residuals")
      ->capture_default_str()
      ->check(FiniteRange(0.0, 1.0));
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  AddTrackOptions(cmd, o.track, /*with_io=*/false);
  cmd->callback([a] {
    pipeline::IdentifyOutput output;
    {
      ProgressBars bars(a->quiet);
      output = pipeline::Identify(a->options, bars.Callback());
    }
    if (output.tracked) {
      PrintTrack(*output.tracked, a->options.input, a->options.out, a->options.track.overlay,
                 a->options.track.trk_out, a->quiet);
    }
    if (a->quiet) return;
    for (const auto& id : output.identifications) PrintIdentification(id);
    std::printf("wrote %s\n",
                (std::filesystem::path(a->options.out) / "identify.json").string().c_str());
  });
}

void AddExperimentCommand(CLI::App& app) {
  struct Args {
    pipeline::ExperimentOptions options;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  pipeline::ExperimentOptions& o = a->options;
  CLI::App* cmd = AddSubcommand(app, "experiment");
  cmd->add_option("--scenario", o.scenario,
                  "The scenario to improve: its robot, its start, its first lamp (moved)")
      ->required();
  cmd->add_option("--hypotheses", o.hypotheses,
                  "The controllers to tell apart, comma-separated: love, fear, aggression, "
                  "explorer, none:PWM")
      ->capture_default_str();
  cmd->add_option("--vehicle", o.vehicle, "The robot under test (default: the scenario's first)");
  cmd->add_option("--out", o.out, "Output directory (created if missing)")->required();
  cmd->add_option("--noise-sigma-m", o.design.noise_sigma_m,
                  "Tracking noise expected, per axis [m]")
      ->capture_default_str()
      ->check(FiniteRange(1e-7, 1.0));
  cmd->add_option("--fps", o.design.fps, "Frames filmed per second")
      ->capture_default_str()
      ->check(FiniteRange(1.0, 1000.0));
  cmd->add_option("--duration-s", o.design.duration_s, "Length of the run [s]; 0: the scenario's")
      ->capture_default_str()
      ->check(FiniteRange(0.0, 120.0));
  cmd->add_option("--grid-m", o.design.grid_m, "Spacing of the candidate lamp positions [m]")
      ->capture_default_str()
      ->check(FiniteRange(0.02, 2.0));
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->callback([a] {
    const estimation::ExperimentDesign d = pipeline::Experiment(a->options);
    if (a->quiet) return;
    std::printf("%zu lamp positions scored for %s\n", d.candidates.size(), d.vehicle.c_str());
    // Runs scale as 1 / D: the scenario's lamp's from the best one's.
    const double current_runs =
        d.current.discrimination > 0.0
            ? d.runs_to_099 * d.best.discrimination / d.current.discrimination
            : std::numeric_limits<double>::infinity();
    std::printf("  the scenario's lamp (%.2f, %.2f) m: discrimination %s (closest: %s); %s\n",
                d.current.lamp_x_m, d.current.lamp_y_m, Readable(d.current.discrimination).c_str(),
                d.current.closest_pair.c_str(), RunsText(current_runs).c_str());
    std::printf("  best: lamp at (%.2f, %.2f) m: discrimination %s (closest: %s); %s\n",
                d.best.lamp_x_m, d.best.lamp_y_m, Readable(d.best.discrimination).c_str(),
                d.best.closest_pair.c_str(), RunsText(d.runs_to_099).c_str());
    const std::filesystem::path out(a->options.out);
    std::printf("wrote %s/{scenario.yaml, experiment.json, experiment.svg}\n",
                out.string().c_str());
  });
}

}  // namespace crashlab::cli
