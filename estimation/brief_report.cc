// The results' BriefReport(): what `crashlab fit`, `reconstruct`, `identify`
// and the demo print of a reconstruction, a simulation fit and an
// identification (Ceres' Summary::BriefReport: the result formats itself,
// cli/ prints it).
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

#include "core/estimate.h"
#include "core/units.h"
#include "estimation/identify.h"
#include "estimation/reconstruction.h"
#include "estimation/sim_fit.h"
#include "estimation/verdict.h"

namespace crashlab::estimation {
namespace {

// printf into a std::string.
std::string Format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* fmt, ...) {
  va_list args, again;
  va_start(args, fmt);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, args);
  va_end(args);
  std::string s(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  std::vsnprintf(s.data(), s.size() + 1, fmt, again);
  va_end(again);
  return s;
}

// "0.2530 +- 0.0021": the terminal's estimate (core::FormatEstimate, ASCII).
std::string PlusMinus(const Estimate& e, double scale = 1.0) {
  return core::FormatEstimate(e, scale, -1, /*ascii=*/true);
}

std::string Heading(const MotionState& s) {
  return s.heading_defined ? PlusMinus(s.heading_rad, core::kDegPerRad) + " deg"
                           : std::string("undefined (at rest)");
}

std::string MotionReport(const Reconstruction& rec) {
  std::string s = Format("no impact: %s; motion fits only\n", rec.no_impact_reason.c_str());
  for (const auto& v : rec.vehicles) {
    s += Format("  %s (%s): start %s m/s at %s, end %s m/s at %s\n", v.name.c_str(),
                MotionModelName(v.initial_fit.selected), PlusMinus(v.initial.speed_mps).c_str(),
                Heading(v.initial).c_str(), PlusMinus(v.final.speed_mps).c_str(),
                Heading(v.final).c_str());
    const MotionFit& ca = v.initial_fit.constant_acceleration;
    if (ca.fitted && ca.covariance_ok) {
      const AccelerationEstimate a = AccelerationOf(ca, TwoSidedZ(v.initial.confidence));
      s += Format("    acceleration along the track %s m/s^2 (constant-acceleration fit)\n",
                  PlusMinus(a.along_track_mps2).c_str());
    }
  }
  return s;
}

// "restitution 0.56 +- 0.05", or, where its 95 % interval spans most of
// [0, 1], "restitution not determined by this clip: anything from a to b
// fits" (estimation/verdict.h).
std::string Restitution(const Estimate& e) {
  if (!std::isfinite(e.value) || RestitutionDetermined(e)) return "restitution " + PlusMinus(e);
  return RestitutionSentence(e);
}

std::string PulseReport(const CollisionPulseEstimate& p) {
  std::string s = Format(
      "the answer: the impact as the simulation fitted in the loop has it (its collision pulse, "
      "the contact impulse alone, at t=%.3f s):\n",
      p.t_s);
  for (int k = 0; k < 2; ++k) {
    s += Format("  %s: before %s m/s at %s deg; after %s m/s at %s deg\n", p.vehicles[k].c_str(),
                PlusMinus(p.speed_before_mps[k]).c_str(),
                PlusMinus(p.heading_before_rad[k], core::kDegPerRad).c_str(),
                PlusMinus(p.speed_after_mps[k]).c_str(),
                PlusMinus(p.heading_after_rad[k], core::kDegPerRad).c_str());
    s += Format("    delta-v %s m/s, PDOF %s deg (floor and drive during the pulse %.4f N s)\n",
                PlusMinus(p.delta_v_mps[k]).c_str(),
                PlusMinus(p.pdof_rad[k], core::kDegPerRad).c_str(), p.other_impulse_ns[k]);
  }
  s += Format("  impulse %s N s, %s (%s), energy lost %s J\n", PlusMinus(p.impulse_ns).c_str(),
              Restitution(p.restitution).c_str(),
              p.restitution_fitted ? "fitted" : "the scenario's, assumed",
              PlusMinus(p.energy_lost_j).c_str());
  s += Format("  kinetic energy (m v^2 / 2 of the centres) before %s J, after %s J: %s %% lost\n",
              PlusMinus(p.kinetic_before_j).c_str(), PlusMinus(p.kinetic_after_j).c_str(),
              PlusMinus(p.kinetic_lost_relative, 100.0).c_str());
  return s;
}

std::string ImpactReport(const Reconstruction& rec) {
  const ImpactEstimate& im = *rec.impact;
  // With simulation in the loop, its pulse is the answer and the kinematic
  // windows the check beside it (docs/reconstruction.md).
  std::string s = im.pulse ? PulseReport(*im.pulse) : "";
  s += Format(im.pulse ? "the check beside it, the kinematic windows: impact at t=%.3f s\n"
                       : "impact at t=%.3f s\n",
              im.t_s);
  if (!im.windows_missing.empty()) {
    return s + Format("  not fitted: %s\n  verdict: %s\n", im.windows_missing.c_str(),
                      im.verdict.c_str());
  }
  for (std::size_t i = 0; i < rec.vehicles.size(); ++i) {
    const auto& v = rec.vehicles[i];
    s += Format("  %s (%s): before %s m/s at %s; after %s m/s at %s\n", v.name.c_str(),
                MotionModelName(v.pre_fit.selected), PlusMinus(v.pre_impact.speed_mps).c_str(),
                Heading(v.pre_impact).c_str(), PlusMinus(v.post_impact.speed_mps).c_str(),
                Heading(v.post_impact).c_str());
    s += Format("    delta-v %s m/s, PDOF %.0f deg\n", PlusMinus(im.delta_v_mps[i]).c_str(),
                core::DegFromRad(im.pdof_rad[i]));
  }
  s += Format("  momentum before (%.4f, %.4f) N s, after (%.4f, %.4f) N s: change %s %%\n",
              im.momentum_before_ns[0], im.momentum_before_ns[1], im.momentum_after_ns[0],
              im.momentum_after_ns[1], PlusMinus(im.momentum_change_relative, 100.0).c_str());
  s += Format(
      "  angular momentum about (%.3f, %.3f) m (%s): before %s, after %s kg m^2/s: "
      "change %s\n",
      im.about_m[0], im.about_m[1], im.about.c_str(), PlusMinus(im.angular_momentum_before).c_str(),
      PlusMinus(im.angular_momentum_after).c_str(), PlusMinus(im.angular_momentum_change).c_str());
  s += Format("  kinetic energy before %.4f J, after %.4f J: %s %% lost\n", im.kinetic_before_j,
              im.kinetic_after_j, PlusMinus(im.energy_lost_relative, 100.0).c_str());
  s += Format("  impulse %s N s, %s%s\n", PlusMinus(im.impulse_ns).c_str(),
              Restitution(im.restitution).c_str(),
              im.restitution_of_window ? " (of the post-impact window, not a rebound)" : "");
  if (im.contact_point) {
    const ContactPointImpact& cp = *im.contact_point;
    s += Format(
        "  at the contact point (rotation from the headings; normal along the impulse): "
        "restitution %s, energy lost %s J\n",
        PlusMinus(cp.restitution).c_str(), PlusMinus(cp.energy_lost_j).c_str());
  }
  s += Format("  verdict: %s\n", im.verdict.c_str());
  return s;
}

// "0.312, 95 % [0.301, 0.325]".
std::string WithInterval(const Estimate& e) {
  return Format("%.3f, 95 %% [%.3f, %.3f]", e.value, e.lower, e.upper);
}

// " (extrapolated: first tracked at t=0.133 s, there 0.488 m/s at 12.3 deg)"
// for a vehicle first tracked after the fit's start, else "".
std::string FirstSeen(const SimFitVehicle& v, double t0_s) {
  if (v.first_seen_s - t0_s <= 0.07) return "";
  if (!v.at_first_seen) return Format(" (extrapolated: first tracked at t=%.3f s)", v.first_seen_s);
  const core::TrajectorySample& s = *v.at_first_seen;
  return Format(" (extrapolated: first tracked at t=%.3f s, there %.3f m/s at %.1f deg)",
                v.first_seen_s, std::hypot(s.vx_mps, s.vy_mps),
                core::DegFromRad(std::atan2(s.vy_mps, s.vx_mps)));
}

}  // namespace

std::string Reconstruction::BriefReport() const {
  return impact ? ImpactReport(*this) : MotionReport(*this);
}

std::string SimFitResult::BriefReport() const {
  std::string s =
      Format("simulation in the loop (%d simulations): rms residual %.3f mm over %d points\n",
             simulations, 1e3 * rms_residual_m, observations);
  for (const auto& v : vehicles) {
    s += Format("  %s at t=%.3f s: speed %s m/s, heading %s deg%s\n", v.name.c_str(), t0_s,
                PlusMinus(v.speed_mps).c_str(), PlusMinus(v.heading_rad, core::kDegPerRad).c_str(),
                FirstSeen(v, t0_s).c_str());
  }
  if (impact_restitution) {
    s += "  restitution at the impact " + WithInterval(*impact_restitution);
    if (restitution_sigma_bound) {
      s += Format("; Cramer-Rao bound on its sigma %.3f (at the noise the fit assumes)",
                  *restitution_sigma_bound);
    }
    s += "\n";
  }
  if (floor_friction) s += "  floor friction " + WithInterval(*floor_friction) + "\n";
  // What a vehicles-only file's bodies were simulated as (docs/scenario.md).
  std::string bodies;
  for (const core::VehicleSpec& v : fitted.vehicles) {
    if (v.body == core::BodyKind::kPuck) {
      bodies += Format("%s%s a puck (a disc %.3f m across)", bodies.empty() ? "" : ", ",
                       v.name.c_str(), v.length_m);
    } else if (v.body == core::BodyKind::kCart) {
      bodies += Format("%s%s a cart (a box %.3f x %.3f m)", bodies.empty() ? "" : ", ",
                       v.name.c_str(), v.length_m, v.width_m);
    }
  }
  if (!bodies.empty()) s += "  simulated as free bodies: " + bodies + "\n";
  return s;
}

std::string Identification::BriefReport() const {
  std::string s = Format("%s: %d points, %.2f to %.2f s; noise %.2f mm\n", vehicle.c_str(), points,
                         t0_s, t1_s, 1e3 * noise_sigma_m);
  s += Format("  %-12s %7s %10s %9s\n", "controller", "weight", "BIC", "rms [mm]");
  for (const HypothesisFit& f : ranking) {
    if (!f.fitted) {
      s += Format("  %-12s not fitted: %s\n", f.hypothesis.label.c_str(),
                  f.not_fitted_reason.c_str());
      continue;
    }
    s += Format("  %-12s %7.3f %10s %9.3f%s\n", f.hypothesis.label.c_str(), f.weight,
                core::FormatGrouped(f.bic, 4).c_str(), 1e3 * f.rms_residual_m,
                f.hypothesis.student ? "   (your hypothesis)" : "");
  }
  if (ranking.empty()) return s;
  const HypothesisFit& b = best();
  s += Format("  best: %s (weight %.3f)", b.hypothesis.label.c_str(), b.weight);
  // The values after the start pose (x, y, heading): what tells the programs apart.
  for (std::size_t j = 3; j < b.values.size(); ++j) {
    s += (j == 3 ? ": " : ", ") + b.values[j].first + " " + PlusMinus(b.values[j].second);
  }
  s += "\n";
  for (const HypothesisFit& f : ranking) {
    if (!f.hypothesis.student) continue;
    s += Format(
        "  your hypothesis %s: weight %.3f, rms residual %.3f mm, fails most at t = "
        "%.2f s near (%.3f, %.3f) m (%.2f mm off)\n",
        f.hypothesis.label.c_str(), f.weight, 1e3 * f.rms_residual_m, f.worst_t_s, f.worst_x_m,
        f.worst_y_m, 1e3 * f.worst_residual_m);
  }
  if (student_against_custom) s += "  " + student_against_custom->verdict + "\n";
  if (against_custom) s += "  " + against_custom->verdict + "\n";
  return s;
}

}  // namespace crashlab::estimation
