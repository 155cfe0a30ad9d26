#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "core/atomic_file.h"
#include "core/events.h"
#include "core/scenario.h"
#include "core/trajectory.h"
#include "sim/simulation.h"

namespace crashlab::cli {
namespace {

struct SimulateArgs {
  std::string scenario;
  std::string out;
  bool quiet = false;
};

void RunSimulate(const SimulateArgs& args) {
  // Everything is validated and computed before the first byte is written.
  const core::Scenario scenario = core::LoadScenario(args.scenario);
  const sim::SimResult result = sim::Simulate(scenario);
  std::vector<std::string> names;
  for (const auto& v : scenario.vehicles) names.push_back(v.name);
  const std::string csv = core::TrajectoryCsv(names, result.trajectory);
  const std::string events = core::EventsJson(names, result.collisions, result.wall_contacts);
  const std::string resolved = core::ScenarioToYaml(scenario);

  const std::filesystem::path out(args.out);
  core::WriteFileAtomically(out / "trajectory.csv", csv);
  core::WriteFileAtomically(out / "events.json", events);
  core::WriteFileAtomically(out / "scenario.resolved.yaml", resolved);

  if (args.quiet) return;
  std::printf("%s: %s\n", scenario.name.c_str(), result.summary.BriefReport().c_str());
  for (const auto& e : result.collisions) {
    const auto& a = names[e.vehicles[0]];
    const auto& b = names[e.vehicles[1]];
    std::printf(
        "  collision %s-%s at t=%.3f s: impulse %.4f N s, restitution %.3f, energy lost %.4f J, "
        "dv %s %.3f m/s, %s %.3f m/s\n",
        a.c_str(), b.c_str(), e.t_s, e.impulse_ns, e.restitution, e.energy_lost_j, a.c_str(),
        e.delta_v_mps[0], b.c_str(), e.delta_v_mps[1]);
  }
  for (const auto& e : result.wall_contacts) {
    std::printf("  wall contact %s-wall[%d] at t=%.3f s: impulse %.4f N s, restitution %.3f\n",
                names[e.vehicles[0]].c_str(), e.wall, e.t_s, e.impulse_ns, e.restitution);
  }
  std::printf("wrote %s/{trajectory.csv, events.json, scenario.resolved.yaml}\n",
              out.string().c_str());
}

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd =
      app.add_subcommand("simulate",
                         "Simulate a scenario with Bullet; write trajectory.csv, events.json and "
                         "scenario.resolved.yaml");
  cmd->add_option("scenario", args->scenario, "Scenario file (YAML, see docs/scenario.md)")
      ->required();
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->required();
  cmd->add_flag("--quiet,-q", args->quiet, "Print nothing on success");
  cmd->callback([args] { RunSimulate(*args); });
}

}  // namespace crashlab::cli
