#include "cli/print.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/units.h"

namespace crashlab::cli {

void PrintFit(const pipeline::FitOutput& output, const std::string& out) {
  for (const std::string& s : output.removed_stale) {
    std::printf("removed %s: a previous run's simulation fit, not of these tracks\n",
                (std::filesystem::path(out) / s).string().c_str());
  }
  const estimation::Reconstruction& rec = output.reconstruction;
  const auto& im = rec.impact;
  std::printf(
      "impact at t=%.3f s: impulse %.4f N s, restitution %.3f, energy lost %.4f J, "
      "momentum residual %.1f%% of the impulse\n",
      im.t_s, im.impulse_ns.value, im.restitution.value, im.energy_lost_j.value,
      100.0 * im.momentum_residual_relative);
  for (std::size_t i = 0; i < rec.vehicles.size(); ++i) {
    const auto& v = rec.vehicles[i];
    std::printf("  %s: %s, before %.3f m/s, after %.3f m/s, dv %.3f m/s\n", v.name.c_str(),
                estimation::MotionModelName(v.pre_fit.selected), v.pre_impact.speed_mps.value,
                v.post_impact.speed_mps.value, im.delta_v_mps[i].value);
  }
  for (const auto& w : rec.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::printf("wrote %s\n", (std::filesystem::path(out) / "reconstruction.json").string().c_str());
  if (!output.simulation) return;
  const estimation::SimFitResult& sf = *output.simulation;
  std::printf("simulation in the loop (%d simulations): rms residual %.3f mm over %d points\n",
              sf.simulations, 1e3 * sf.rms_residual_m, sf.observations);
  for (const auto& v : sf.vehicles) {
    std::printf("  %s at t=%.3f s: speed %.4f +- %.4f m/s, heading %.3f +- %.3f deg\n",
                v.name.c_str(), sf.t0_s, v.speed_mps.value, v.speed_mps.sigma.value_or(NAN),
                core::DegFromRad(v.heading_rad.value),
                core::DegFromRad(v.heading_rad.sigma.value_or(NAN)));
  }
  if (sf.impact_restitution) {
    const estimation::Estimate& e = *sf.impact_restitution;
    std::printf("  restitution at the impact %.3f, 95 %% [%.3f, %.3f]", e.value, e.lower, e.upper);
    if (sf.restitution_sigma_bound) {
      std::printf("; Cramer-Rao bound on its sigma %.3f (at the noise the fit assumes)",
                  *sf.restitution_sigma_bound);
    }
    std::printf("\n");
  }
  if (sf.floor_friction) {
    const estimation::Estimate& e = *sf.floor_friction;
    std::printf("  floor friction %.3f, 95 %% [%.3f, %.3f]\n", e.value, e.lower, e.upper);
  }
  for (const auto& w : sf.warnings) {
    std::fprintf(stderr, "warning (simulation fit): %s\n", w.c_str());
  }
  std::printf("wrote %s\n", (std::filesystem::path(out) / "simulation_fit.json").string().c_str());
}

}  // namespace crashlab::cli
