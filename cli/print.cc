#include "cli/print.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/units.h"
#include "estimation/verdict.h"

namespace crashlab::cli {
namespace {

// "0.2530 +- 0.0021" with the decimals sigma supports (two significant
// digits of it), or the value alone without a sigma.
std::string PlusMinus(const estimation::Estimate& e, double scale = 1.0) {
  char text[96];
  if (!std::isfinite(e.value)) return "undefined";
  if (e.sigma && *e.sigma > 0) {
    const double sigma = *e.sigma * scale;
    const int decimals = std::clamp(1 - static_cast<int>(std::floor(std::log10(sigma))), 0, 6);
    std::snprintf(text, sizeof(text), "%.*f +- %.*f", decimals, e.value * scale, decimals, sigma);
  } else {
    std::snprintf(text, sizeof(text), "%.4g", e.value * scale);
  }
  return text;
}

// "restitution 0.56 +- 0.05", or, where its 95 % interval spans most of
// [0, 1], "restitution not determined by this clip: anything from a to b
// fits" (estimation/verdict.h).
std::string Restitution(const estimation::Estimate& e) {
  if (!std::isfinite(e.value) || estimation::RestitutionDetermined(e)) {
    return "restitution " + PlusMinus(e);
  }
  return estimation::RestitutionSentence(e);
}

std::string Heading(const estimation::MotionState& s) {
  return s.heading_defined ? PlusMinus(s.heading_rad, core::kDegPerRad) + " deg"
                           : std::string("undefined (at rest)");
}

void PrintMotion(const estimation::Reconstruction& rec) {
  std::printf("no impact: %s; motion fits only\n", rec.no_impact_reason.c_str());
  for (const auto& v : rec.vehicles) {
    std::printf("  %s (%s): start %s m/s at %s, end %s m/s at %s\n", v.name.c_str(),
                estimation::MotionModelName(v.initial_fit.selected),
                PlusMinus(v.initial.speed_mps).c_str(), Heading(v.initial).c_str(),
                PlusMinus(v.final.speed_mps).c_str(), Heading(v.final).c_str());
    const estimation::MotionFit& ca = v.initial_fit.constant_acceleration;
    if (ca.fitted && ca.covariance_ok) {
      const double vx = ca.state[2], vy = ca.state[3], speed = std::hypot(vx, vy);
      const double ux = speed > 0 ? vx / speed : 1.0, uy = speed > 0 ? vy / speed : 0.0;
      const auto& c = ca.covariance;
      estimation::Estimate a;
      a.value = ca.state[4] * ux + ca.state[5] * uy;
      a.sigma = std::sqrt(std::max(
          0.0, ux * ux * c[4 * 6 + 4] + 2 * ux * uy * c[4 * 6 + 5] + uy * uy * c[5 * 6 + 5]));
      std::printf("    acceleration along the track %s m/s^2 (constant-acceleration fit)\n",
                  PlusMinus(a).c_str());
    }
  }
}

void PrintImpact(const estimation::Reconstruction& rec) {
  const estimation::ImpactEstimate& im = *rec.impact;
  std::printf("impact at t=%.3f s\n", im.t_s);
  for (std::size_t i = 0; i < rec.vehicles.size(); ++i) {
    const auto& v = rec.vehicles[i];
    std::printf("  %s (%s): before %s m/s at %s; after %s m/s at %s\n", v.name.c_str(),
                estimation::MotionModelName(v.pre_fit.selected),
                PlusMinus(v.pre_impact.speed_mps).c_str(), Heading(v.pre_impact).c_str(),
                PlusMinus(v.post_impact.speed_mps).c_str(), Heading(v.post_impact).c_str());
    std::printf("    delta-v %s m/s, PDOF %.0f deg\n", PlusMinus(im.delta_v_mps[i]).c_str(),
                im.pdof_rad[i] * core::kDegPerRad);
  }
  std::printf("  momentum before (%.4f, %.4f) N s, after (%.4f, %.4f) N s: change %s %%\n",
              im.momentum_before_ns[0], im.momentum_before_ns[1], im.momentum_after_ns[0],
              im.momentum_after_ns[1], PlusMinus(im.momentum_change_relative, 100.0).c_str());
  std::printf("  kinetic energy before %.4f J, after %.4f J: %s %% lost\n", im.kinetic_before_j,
              im.kinetic_after_j, PlusMinus(im.energy_lost_relative, 100.0).c_str());
  std::printf("  impulse %s N s, %s%s\n", PlusMinus(im.impulse_ns).c_str(),
              Restitution(im.restitution).c_str(),
              im.restitution_of_window ? " (of the post-impact window, not a rebound)" : "");
  if (im.contact_point) {
    const estimation::ContactPointImpact& cp = *im.contact_point;
    std::printf(
        "  at the contact point (rotation from the headings; normal along the impulse): "
        "restitution %s, energy lost %s J\n",
        PlusMinus(cp.restitution).c_str(), PlusMinus(cp.energy_lost_j).c_str());
  }
  std::printf("  verdict: %s\n", im.verdict.c_str());
  if (!im.pulse) return;
  const estimation::CollisionPulseEstimate& p = *im.pulse;
  std::printf(
      "impact as the fitted simulation has it (its collision pulse: the contact impulse alone, "
      "at t=%.3f s):\n",
      p.t_s);
  for (int k = 0; k < 2; ++k) {
    std::printf("  %s: delta-v %s m/s, PDOF %s deg (floor and drive during the pulse %.4f N s)\n",
                p.vehicles[k].c_str(), PlusMinus(p.delta_v_mps[k]).c_str(),
                PlusMinus(p.pdof_rad[k], core::kDegPerRad).c_str(), p.other_impulse_ns[k]);
  }
  std::printf("  impulse %s N s, %s (%s), energy lost %s J\n", PlusMinus(p.impulse_ns).c_str(),
              Restitution(p.restitution).c_str(),
              p.restitution_fitted ? "fitted" : "the scenario's, assumed",
              PlusMinus(p.energy_lost_j).c_str());
}

void PrintSimulationFit(const estimation::SimFitResult& sf, const std::string& out) {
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

}  // namespace

void PrintFit(const pipeline::FitOutput& output, const std::string& out) {
  for (const std::string& s : output.removed_stale) {
    std::printf("removed %s: a previous run's simulation fit, not of these tracks\n",
                (std::filesystem::path(out) / s).string().c_str());
  }
  const estimation::Reconstruction& rec = output.reconstruction;
  for (const std::string& m : output.masses) std::printf("mass: %s\n", m.c_str());
  if (!rec.impact) PrintMotion(rec);
  if (rec.impact) PrintImpact(rec);
  for (const auto& w : rec.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::printf("wrote %s (and motion.csv, for a spreadsheet)\n",
              (std::filesystem::path(out) / "reconstruction.json").string().c_str());
  if (!output.simulation_skipped.empty()) {
    std::printf("simulation in the loop skipped: %s\n", output.simulation_skipped.c_str());
  }
  if (!output.simulation) return;
  PrintSimulationFit(*output.simulation, out);
}

}  // namespace crashlab::cli
