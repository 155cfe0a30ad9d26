#include "pipeline/simulate.h"

#include <cmath>

#include "core/error.h"
#include "core/events.h"
#include "core/output_dir.h"
#include "core/trajectory.h"

namespace crashlab::pipeline {

void SimulateOptions::Check() const {
  if (scenario.empty()) throw core::InputError("", 0, "scenario", "give a scenario file");
  core::CheckOutputFolder(out);
}

sim::SimResult SimulateChecked(const core::Scenario& scenario, const std::string& source) {
  sim::SimResult result = sim::Simulate(scenario);
  for (const core::TrajectorySample& s : result.trajectory) {
    if (!std::isfinite(s.x_m) || !std::isfinite(s.y_m) || !std::isfinite(s.heading_rad) ||
        !std::isfinite(s.vx_mps) || !std::isfinite(s.vy_mps) || !std::isfinite(s.omega_radps) ||
        std::abs(s.x_m) > 1e6 || std::abs(s.y_m) > 1e6) {
      throw core::InputError(
          source, scenario.vehicles[static_cast<std::size_t>(s.vehicle)].source_line,
          "vehicles[" + std::to_string(s.vehicle) + "]",
          "the simulation diverged at t = " + std::to_string(s.t_s) + " s (vehicle '" +
              scenario.vehicles[static_cast<std::size_t>(s.vehicle)].name +
              "' left the floor or its state is not finite): its mass, size, motor and wheel "
              "values do not make a robot that Bullet can simulate");
    }
  }
  return result;
}

void WriteSimulation(const core::Scenario& scenario, const sim::SimResult& result,
                     core::OutputDir& out, const std::string& prefix) {
  std::vector<std::string> names;
  for (const auto& v : scenario.vehicles) names.push_back(v.name);
  out.Write(prefix + "trajectory.csv", core::TrajectoryCsv(names, result.trajectory));
  out.Write(prefix + "events.json",
            core::EventsJson(names, result.collisions, result.wall_contacts));
  core::Scenario resolved = scenario;
  sim::ResolveStaging(&resolved);  // `pwm: auto` written as the PWM it solved
  out.Write(prefix + "scenario.resolved.yaml", core::ScenarioToYaml(resolved));
}

SimulateOutput Simulate(const SimulateOptions& options) {
  options.Check();
  core::OutputDir out(options.out);
  SimulateOutput output;
  output.scenario = core::LoadScenario(options.scenario);
  output.result = SimulateChecked(output.scenario, options.scenario);
  for (const auto& v : output.scenario.vehicles) output.names.push_back(v.name);
  WriteSimulation(output.scenario, output.result, out);
  out.Commit();
  return output;
}

}  // namespace crashlab::pipeline
