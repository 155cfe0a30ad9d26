// PrintSimulation: apart from the other printers, so that the `crashlab`
// executable, which runs only `simulate`, links no estimation (Ceres).
#include <cmath>
#include <cstdio>

#include "cli/print.h"

namespace crashlab::cli {

void PrintStaging(const std::vector<sim::StagingNote>& staging) {
  for (const sim::StagingNote& n : staging) {
    if (!n.warning) std::printf("  %s: %s\n", n.vehicle.c_str(), n.text.c_str());
  }
  for (const sim::StagingNote& n : staging) {
    if (n.warning) std::fprintf(stderr, "warning: %s %s\n", n.vehicle.c_str(), n.text.c_str());
  }
}

void PrintSimulation(const pipeline::SimulateOutput& output) {
  const std::vector<std::string>& names = output.names;
  const sim::SimResult& result = output.result;
  std::printf("%s: %s\n", output.scenario.name.c_str(), result.summary.BriefReport().c_str());
  PrintStaging(result.staging);
  for (const auto& e : result.collisions) {
    const auto& a = names[e.vehicles[0]];
    const auto& b = names[e.vehicles[1]];
    std::printf(
        "  collision %s-%s at t=%.3f s: impulse %.4f N s, restitution %.3f, energy lost %.4f J, "
        "dv %s %.3f m/s, %s %.3f m/s\n",
        a.c_str(), b.c_str(), e.t_s, e.impulse_ns, e.restitution, e.energy_lost_j, a.c_str(),
        e.delta_v_mps[0], b.c_str(), e.delta_v_mps[1]);
    std::printf("    speed at the impact: %s %.3f m/s, %s %.3f m/s\n", a.c_str(),
                std::hypot(e.before[0].vx_mps, e.before[0].vy_mps), b.c_str(),
                std::hypot(e.before[1].vx_mps, e.before[1].vy_mps));
  }
  for (const auto& e : result.wall_contacts) {
    std::printf("  wall contact %s-wall[%d] at t=%.3f s: impulse %.4f N s, restitution %.3f\n",
                names[e.vehicles[0]].c_str(), e.wall, e.t_s, e.impulse_ns, e.restitution);
  }
}

}  // namespace crashlab::cli
