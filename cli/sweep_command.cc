// crashlab sweep SCENARIO --vary FIELD=LOW:HIGH ... --draws N --seed S --out DIR
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/progress.h"
#include "pipeline/sweep.h"

namespace crashlab::cli {

void AddSweepCommand(CLI::App& app) {
  struct Args {
    pipeline::SweepOptions options;
    std::vector<std::string> vary;
    std::string shard;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  pipeline::SweepOptions& o = a->options;
  CLI::App* cmd = AddSubcommand(app, "sweep");
  cmd->add_option("scenario", o.scenario, "Scenario file (YAML, see docs/scenario.md)")->required();
  cmd->add_option("--vary", a->vary,
                  "FIELD=LOW:HIGH (uniform; integers where the field is one) or FIELD=A,B,... "
                  "(one of them), FIELD a dotted path of the scenario with every default filled "
                  "in: collision.restitution, vehicles.red.start.speed_mps, "
                  "vehicles[1].mass_kg (repeat for more fields)")
      ->required();
  cmd->add_option("--draws", o.draws, "Draws, each simulated (1-100000)")->default_val(100);
  cmd->add_option("--seed", o.seed, "Seed of the draws' values (draw d: the stream (seed, d))")
      ->default_val(1);
  cmd->add_option("--out", o.out, "Output folder: sweep.csv, sweep.json, report.html")->required();
  cmd->add_option("--jobs,-j", o.jobs,
                  "Draws side by side (default 0: one per core); the bytes are the same for any");
  cmd->add_option(
      "--shard", a->shard,
      "K/N: only every N-th draw, from the K-th ('crashlab merge' joins the N folders)");
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->callback([a] {
    for (const std::string& v : a->vary) a->options.vary.push_back(pipeline::ParseVary(v));
    if (!a->shard.empty()) a->options.shard = pipeline::ParseShard(a->shard);
    pipeline::SweepOutput output;
    {
      ProgressBars bars(a->quiet);
      output = pipeline::Sweep(a->options, bars.Callback());
    }
    if (a->quiet) return;
    std::printf("%d draw(s) of %d here (shard %s): %d collided, %d failed\n", output.draws_here,
                a->options.draws, a->options.shard.Text().c_str(), output.collided, output.failed);
    std::printf("wrote %s/{sweep.csv, sweep.json, report.html}\n", a->options.out.c_str());
  });
}

}  // namespace crashlab::cli
