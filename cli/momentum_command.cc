// crashlab momentum PROBLEM.yaml [--out FILE]
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "pipeline/momentum.h"

namespace crashlab::cli {

void AddMomentumCommand(CLI::App& app) {
  struct Args {
    std::string problem;
    std::string out;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = AddSubcommand(app, "momentum");
  cmd->add_option("problem", a->problem, "Problem file (YAML, see docs/momentum.md)")->required();
  cmd->add_option("--out", a->out, "Also write the JSON to this file (atomically)");
  cmd->callback([a] {
    const pipeline::MomentumOutput output = pipeline::Momentum(a->problem, a->out);
    std::fwrite(output.json.data(), 1, output.json.size(), stdout);
    std::fprintf(stderr, "%s\n", output.solution.BriefReport().c_str());
    for (const auto& w : output.solution.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  });
}

}  // namespace crashlab::cli
