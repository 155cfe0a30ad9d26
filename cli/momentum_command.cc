#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "core/atomic_file.h"
#include "estimation/momentum.h"

namespace crashlab::cli {
namespace {

struct MomentumArgs {
  std::string problem;
  std::string out;
};

void RunMomentum(const MomentumArgs& args) {
  const estimation::MomentumProblem problem = estimation::LoadMomentumProblem(args.problem);
  const estimation::MomentumSolution solution = estimation::SolveMomentum(problem);
  const std::string json = estimation::MomentumSolutionJson(solution);
  if (!args.out.empty()) core::WriteFileAtomically(args.out, json);
  std::fwrite(json.data(), 1, json.size(), stdout);
  std::fprintf(stderr, "%s\n", solution.BriefReport().c_str());
  for (const auto& w : solution.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

}  // namespace

void AddMomentumCommand(CLI::App& app) {
  auto args = std::make_shared<MomentumArgs>();
  CLI::App* cmd = app.add_subcommand(
      "momentum",
      "Solve a 2D momentum-conservation problem (textbook or homework); print JSON with every "
      "body's speed and heading before and after, energy lost and residuals");
  cmd->add_option("problem", args->problem, "Problem file (YAML, see docs/momentum.md)")
      ->required();
  cmd->add_option("--out", args->out, "Also write the JSON to this file (atomically)");
  cmd->callback([args] { RunMomentum(*args); });
}

}  // namespace crashlab::cli
