// crashlab simulate SCENARIO --out DIR
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/print.h"
#include "pipeline/simulate.h"

namespace crashlab::cli {

void AddSimulateCommand(CLI::App& app) {
  struct Args {
    pipeline::SimulateOptions options;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = AddSubcommand(app, "simulate");
  cmd->add_option("scenario", a->options.scenario, "Scenario file (YAML, see docs/scenario.md)")
      ->required();
  cmd->add_option("--out", a->options.out, "Output directory (created if missing)")->required();
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->callback([a] {
    const pipeline::SimulateOutput output = pipeline::Simulate(a->options);
    if (a->quiet) return;
    PrintSimulation(output);
    std::printf("wrote %s/{trajectory.csv, events.json, scenario.resolved.yaml}\n",
                a->options.out.c_str());
  });
}

}  // namespace crashlab::cli
