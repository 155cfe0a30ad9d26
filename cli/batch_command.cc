// crashlab batch INPUT --out DIR and crashlab merge DIR... --out DIR.
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/progress.h"
#include "pipeline/batch.h"
#include "pipeline/merge.h"

namespace crashlab::cli {
namespace {

// The batch table on the terminal: a line per input of this shard.
void PrintBatch(const pipeline::BatchOutput& output, const std::string& out) {
  const std::vector<std::string>& c = pipeline::BatchColumns();
  auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(c.begin(), c.end(), name) - c.begin());
  };
  auto pair = [&](const pipeline::BatchRow& r, const char* a, const char* b) {
    return r[col(a)].empty() && r[col(b)].empty() ? std::string("-")
                                                  : r[col(a)] + " / " + r[col(b)];
  };
  std::printf("%-24s %-7s %-22s %-22s %s\n", "input", "status", "speed before [m/s]",
              "delta-v [m/s]", "verdict (momentum, energy) or message");
  for (const pipeline::BatchRow& r : output.rows) {
    const bool ok = r[col("status")] == "ok";
    const std::string verdict = !ok ? "exit " + r[col("exit_code")] + ": " + r[col("message")]
                                : r[col("verdict_momentum")].empty()
                                    ? r[col("verdict")]
                                    : r[col("verdict_momentum")] + ", " + r[col("verdict_energy")];
    std::printf("%-24s %-7s %-22s %-22s %s\n", r[col("input")].c_str(), r[col("status")].c_str(),
                pair(r, "speed_before_1_mps", "speed_before_2_mps").c_str(),
                pair(r, "delta_v_1_mps", "delta_v_2_mps").c_str(), verdict.c_str());
  }
  std::printf("%zu input(s) here of %zu: %d ran, %d reused (finished before), %d failed\n",
              output.here.size(), output.inputs.size(), output.ran, output.reused, output.failed);
  std::printf("wrote %s/{batch.csv, batch.json, report.html} and a sub-folder per finished input\n",
              out.c_str());
}

}  // namespace

void AddBatchCommand(CLI::App& app) {
  struct Args {
    pipeline::BatchOptions options;
    std::string shard;
    bool no_simulation_fit = false;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  pipeline::BatchOptions& o = a->options;
  CLI::App* cmd = AddSubcommand(app, "batch");
  cmd->add_option("input", o.input,
                  "A folder (its clips: video files, .trz bundles, folders of a rendered "
                  "footage.mp4; with --simulate its .yaml scenarios) or a CSV list, a row per "
                  "input (docs/formats.md#batch-list)")
      ->required();
  cmd->add_option("--out", o.out,
                  "Output folder: batch.csv, batch.json, report.html and a sub-folder per input")
      ->required();
  cmd->add_flag("--simulate", o.simulate,
                "Simulate every scenario (.yaml) of the folder instead of reconstructing clips");
  cmd->add_option("--vehicles", o.vehicles,
                  "Vehicles or scenario file for every clip (default: a rendered clip's "
                  "scenario.resolved.yaml; a list's 'vehicles' column wins)");
  cmd->add_option("--camera", o.camera,
                  "camera.yaml for every clip (default: a rendered clip's own; a list's "
                  "'camera' column wins)");
  cmd->add_option("--trk-unit", o.trk_unit, "Tracker projects' length unit where they name none");
  cmd->add_option("--mode", o.mode, "Tracking mode: auto, color, aruco, motion or appearance")
      ->default_str("auto");
  cmd->add_flag("--no-simulation-fit", a->no_simulation_fit,
                "Skip simulation in the loop (run by default where a whole scenario is given)");
  cmd->add_option("--jobs,-j", o.jobs,
                  "Threads in all (default 0: one per core): inputs side by side, one's "
                  "simulation fit on those left over; the bytes written are the same for any");
  cmd->add_option("--shard", a->shard,
                  "K/N: run only every N-th input, from the K-th (one machine's part; "
                  "'crashlab merge' joins the N folders)");
  cmd->add_flag("--redo", o.redo,
                "Run every input again (by default a finished input, whose sub-folder holds its "
                "batch_input.json of the same options, is reused)");
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->callback([a] {
    if (!a->shard.empty()) a->options.shard = pipeline::ParseShard(a->shard);
    a->options.simulation_fit = !a->no_simulation_fit;
    pipeline::BatchOutput output;
    {
      ProgressBars bars(a->quiet);
      output = pipeline::Batch(a->options, bars.Callback());
    }
    if (!a->quiet) PrintBatch(output, a->options.out);
  });
}

void AddMergeCommand(CLI::App& app) {
  auto o = std::make_shared<pipeline::MergeOptions>();
  CLI::App* cmd = AddSubcommand(app, "merge");
  cmd->add_option("folders", o->folders,
                  "The shard folders of one batch (the --out of each 'crashlab batch --shard "
                  "K/N'), all N of them, in any order")
      ->required();
  cmd->add_option("--out", o->out, "The merged folder: what one machine's batch writes")
      ->required();
  cmd->callback([o] {
    const pipeline::MergeOutput m = pipeline::Merge(*o);
    if (m.kind == "sweep") {
      std::printf("merged %d shard(s) of a sweep: %d draw(s), %d failed\n", m.shards, m.inputs,
                  m.failed);
      std::printf("wrote %s/{sweep.csv, sweep.json, report.html}\n", o->out.c_str());
      return;
    }
    std::printf(
        "merged %d shard(s) of a %s batch: %d input(s), %d finished, %d failed, %d "
        "file(s)\n",
        m.shards, m.kind.c_str(), m.inputs, m.ok, m.failed, m.files);
    std::printf(
        "wrote %s/{batch.csv, batch.json, report.html} and a sub-folder per finished input\n",
        o->out.c_str());
  });
}

}  // namespace crashlab::cli
