// reconstruction.json (docs/reconstruction.md), and the collision pulse's
// JSON that simulation_fit.json shares.
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "core/estimate.h"
#include "core/units.h"
#include "estimation/impact_json.h"
#include "estimation/reconstruction.h"

namespace crashlab::estimation {
using core::kDegPerRad;
namespace {

using Json = nlohmann::ordered_json;

Json StateJson(const MotionFit& fit, const MotionState& s) {
  Json j;
  j["model"] = MotionModelName(fit.model);
  j["t_s"] = s.t_s;
  j["x_m"] = core::EstimateJson(s.x_m);
  j["y_m"] = core::EstimateJson(s.y_m);
  j["xy_correlation"] = s.x_m.sigma && s.y_m.sigma ? Json(s.xy_correlation) : Json();
  j["speed_mps"] = core::EstimateJson(s.speed_mps);
  j["heading_deg"] =
      s.heading_defined ? core::EstimateJson(s.heading_rad, kDegPerRad) : Json(nullptr);
  j["vx_mps"] = core::EstimateJson(s.vx_mps);
  j["vy_mps"] = core::EstimateJson(s.vy_mps);
  j["points"] = fit.points;
  j["noise_sigma_m"] = fit.noise_sigma_m;
  if (fit.model == MotionModel::kBraitenberg) {
    // The fitted motors' supply voltage over the vehicle file's (battery charge).
    const std::optional<double> sigma =
        fit.covariance_ok ? std::optional<double>(std::sqrt(std::max(0.0, fit.covariance[21])))
                          : std::nullopt;
    j["supply_scale"] =
        core::EstimateJson(MakeEstimate(fit.state[3], sigma, TwoSidedZ(s.confidence)));
  }
  return j;
}

// A state of the fitted simulation (simulation in the loop): no window, no
// model of its own; its positions at the impact are the windows' where they
// are fitted, else the simulation's (no sigma).
Json SimulatedStateJson(const MotionState& s) {
  Json j;
  j["model"] = "simulation in the loop";
  j["t_s"] = s.t_s;
  j["x_m"] = core::EstimateJson(s.x_m);
  j["y_m"] = core::EstimateJson(s.y_m);
  j["speed_mps"] = core::EstimateJson(s.speed_mps);
  j["heading_deg"] = core::EstimateJson(s.heading_rad, kDegPerRad);
  j["vx_mps"] = core::EstimateJson(s.vx_mps);
  j["vy_mps"] = core::EstimateJson(s.vy_mps);
  if (!s.warnings.empty()) j["notes"] = s.warnings;
  return j;
}

// The constant-acceleration fit's acceleration: x, y and along the direction
// of travel at the window's reference time, each an estimate.
Json AccelerationJson(const MotionFit& fit, double z) {
  if (!fit.fitted) return Json(nullptr);
  const AccelerationEstimate a = AccelerationOf(fit, z);
  Json j;
  j["x_mps2"] = core::EstimateJson(a.x_mps2);
  j["y_mps2"] = core::EstimateJson(a.y_mps2);
  j["along_track_mps2"] = core::EstimateJson(a.along_track_mps2);
  j["t_s"] = fit.t_ref_s;
  return j;
}

// The kinematic windows' verdicts: their own, kept where a pulse answers.
void WindowVerdicts(const ImpactEstimate& im, Json* ji) {
  const bool kept = im.pulse.has_value();
  (*ji)["verdict"] = kept ? im.window_verdict : im.verdict;
  (*ji)["verdict_momentum"] = kept ? im.window_momentum_verdict : im.momentum_verdict;
  (*ji)["verdict_energy"] = kept ? im.window_energy_verdict : im.energy_verdict;
}

// The kinematic windows' impact block (docs/reconstruction.md).
Json WindowImpactJson(const Reconstruction& rec) {
  const ImpactEstimate& im = *rec.impact;
  Json ji;
  ji["t_s"] = im.t_s;
  ji["method"] = "kinematic windows";
  ji["includes"] =
      "velocity changes between the fits before and after the impact: over the post-impact "
      "window, so the drive and floor forces there are in them";
  ji["point_m"] = {im.point_m[0], im.point_m[1]};
  ji["normal"] = {im.normal[0], im.normal[1]};
  Json dv, pdof;
  for (std::size_t i = 0; i < rec.vehicles.size(); ++i) {
    dv[rec.vehicles[i].name] = core::EstimateJson(im.delta_v_mps[i]);
    pdof[rec.vehicles[i].name] = im.pdof_rad[i] * kDegPerRad;
  }
  ji["delta_v_mps"] = dv;
  ji["pdof_deg"] = pdof;
  ji["restitution"] = core::EstimateJson(im.restitution);
  ji["restitution_of_window"] = im.restitution_of_window;
  ji["energy_lost_J"] = core::EstimateJson(im.energy_lost_j);
  ji["impulse_Ns"] = core::EstimateJson(im.impulse_ns);
  ji["momentum_residual"] = im.momentum_residual_ns;
  ji["momentum_residual_relative"] = im.momentum_residual_relative;
  ji["momentum_before_Ns"] = {im.momentum_before_ns[0], im.momentum_before_ns[1]};
  ji["momentum_after_Ns"] = {im.momentum_after_ns[0], im.momentum_after_ns[1]};
  ji["momentum_change_relative"] = core::EstimateJson(im.momentum_change_relative);
  ji["angular_momentum"] = {{"about_m", {im.about_m[0], im.about_m[1]}},
                            {"about", im.about},
                            {"unit", "kg m^2/s, counter-clockwise positive"},
                            {"before", core::EstimateJson(im.angular_momentum_before)},
                            {"after", core::EstimateJson(im.angular_momentum_after)},
                            {"change", core::EstimateJson(im.angular_momentum_change)}};
  ji["kinetic_energy_before_J"] = im.kinetic_before_j;
  ji["kinetic_energy_after_J"] = im.kinetic_after_j;
  ji["energy_lost_relative"] = core::EstimateJson(im.energy_lost_relative);
  WindowVerdicts(im, &ji);
  ji["detection"] = im.detection;
  if (im.contact_distance) {
    ji["contact_distance_m"] = core::EstimateJson(im.contact_distance->distance_m);
    ji["contact_t_s"] = im.contact_distance->t_s;
  } else {
    ji["contact_distance_m"] = nullptr;
  }
  if (!im.contact_point) {
    ji["contact_point"] = nullptr;
    ji["contact_point_note"] = im.contact_point_note;
  } else {
    const ContactPointImpact& cp = *im.contact_point;
    Json omega;
    for (std::size_t i = 0; i < rec.vehicles.size(); ++i) {
      omega[rec.vehicles[i].name] = {{"before", core::EstimateJson(cp.omega_before[i], kDegPerRad)},
                                     {"after", core::EstimateJson(cp.omega_after[i], kDegPerRad)}};
    }
    ji["contact_point"] = {
        {"model",
         "frictionless contact: the normal along the impulse, the lever arms from the "
         "angular impulse (headings)"},
        {"normal", {cp.normal[0], cp.normal[1]}},
        {"restitution", core::EstimateJson(cp.restitution)},
        {"energy_lost_J", core::EstimateJson(cp.energy_lost_j)},
        {"omega_dps", omega}};
  }
  return ji;
}

}  // namespace

Json CollisionPulseToJson(const CollisionPulseEstimate& p) {
  Json j;
  j["t_s"] = p.t_s;
  j["method"] = "simulation in the loop";
  j["includes"] =
      "the collision pulse of the simulation fitted to the tracks: the contact impulse alone "
      "(events.json's definition), not the drive and floor forces during it (other_impulse_Ns) "
      "nor the pushing afterwards";
  Json dv, pdof, other, before, after;
  for (int k = 0; k < 2; ++k) {
    const std::string& n = p.vehicles[k];
    dv[n] = core::EstimateJson(p.delta_v_mps[k]);
    pdof[n] = core::EstimateJson(p.pdof_rad[k], kDegPerRad);
    other[n] = p.other_impulse_ns[k];
    before[n] = {{"speed_mps", core::EstimateJson(p.speed_before_mps[k])},
                 {"heading_deg", core::EstimateJson(p.heading_before_rad[k], kDegPerRad)}};
    after[n] = {{"speed_mps", core::EstimateJson(p.speed_after_mps[k])},
                {"heading_deg", core::EstimateJson(p.heading_after_rad[k], kDegPerRad)}};
  }
  j["before"] = before;
  j["after"] = after;
  j["delta_v_mps"] = dv;
  j["pdof_deg"] = pdof;
  j["impulse_Ns"] = core::EstimateJson(p.impulse_ns);
  j["restitution"] = core::EstimateJson(p.restitution);
  j["restitution_fitted"] = p.restitution_fitted;
  j["energy_lost_J"] = core::EstimateJson(p.energy_lost_j);
  // Translational, m v^2 / 2 of the centres: what a worksheet computes.
  j["kinetic_energy_before_J"] = core::EstimateJson(p.kinetic_before_j);
  j["kinetic_energy_after_J"] = core::EstimateJson(p.kinetic_after_j);
  j["kinetic_energy_lost_relative"] = core::EstimateJson(p.kinetic_lost_relative);
  j["other_impulse_Ns"] = other;
  return j;
}

std::string ReconstructionJson(const Reconstruction& rec) {
  Json j;
  Json vehicles = Json::object();
  for (const auto& v : rec.vehicles) {
    Json jv;
    if (!rec.impact) {
      jv["model"] = MotionModelName(v.initial_fit.selected);
      jv["mass_kg"] = v.mass_kg;
      jv["start"] = StateJson(v.initial_fit.Selected(), v.initial);
      jv["end"] = StateJson(v.initial_fit.Selected(), v.final);
      jv["acceleration_mps2"] =
          AccelerationJson(v.initial_fit.constant_acceleration, TwoSidedZ(v.initial.confidence));
      jv["model_selection"] = v.initial_fit.selection_reason;
      vehicles[v.name] = jv;
      continue;
    }
    const bool windows = rec.impact->windows_missing.empty();
    Json window_fit;
    if (windows) {
      window_fit["model"] = MotionModelName(v.pre_fit.selected);
      window_fit["initial"] = StateJson(v.initial_fit.Selected(), v.initial);
      window_fit["pre_impact"] = StateJson(v.pre_fit.Selected(), v.pre_impact);
      window_fit["post_impact"] = StateJson(v.post_fit.Selected(), v.post_impact);
      window_fit["model_selection"] = {{"initial", v.initial_fit.selection_reason},
                                       {"pre_impact", v.pre_fit.selection_reason},
                                       {"post_impact", v.post_fit.selection_reason}};
    } else {
      window_fit = {{"model", nullptr}, {"not_fitted", rec.impact->windows_missing}};
    }
    if (v.simulated) {
      // The simulation's states are the answer; the windows' the check beside it.
      jv["model"] = "simulation in the loop";
      jv["mass_kg"] = v.mass_kg;
      jv["initial"] = SimulatedStateJson(v.simulated->initial);
      jv["pre_impact"] = SimulatedStateJson(v.simulated->pre_impact);
      jv["post_impact"] = SimulatedStateJson(v.simulated->post_impact);
      window_fit.erase("model");
      jv["window_fit"] = window_fit;
    } else {
      jv = Json{{"model", window_fit["model"]}, {"mass_kg", v.mass_kg}};
      jv.update(window_fit);
    }
    vehicles[v.name] = jv;
  }
  j["vehicles"] = vehicles;
  if (!rec.impact) {
    j["impact"] = nullptr;
    j["no_impact_reason"] = rec.no_impact_reason;
    j["warnings"] = rec.warnings;
    return j.dump(2) + "\n";
  }
  const ImpactEstimate& im = *rec.impact;
  Json ji = im.windows_missing.empty() ? WindowImpactJson(rec) : Json();
  if (!im.windows_missing.empty()) {
    ji["t_s"] = im.t_s;
    ji["method"] = "kinematic windows";
    ji["not_fitted"] = im.windows_missing;
    WindowVerdicts(im, &ji);
    ji["detection"] = im.detection;
  }
  if (im.pulse) {
    // The simulation's pulse is the impact; the windows' numbers stay beside it.
    Json pulse = CollisionPulseToJson(*im.pulse);
    pulse["window_average"] = ji;
    pulse["verdict"] = im.verdict;
    pulse["verdict_momentum"] = im.momentum_verdict;
    pulse["verdict_energy"] = im.energy_verdict;
    j["impact"] = pulse;
  } else {
    j["impact"] = ji;
  }
  j["warnings"] = rec.warnings;
  return j.dump(2) + "\n";
}

}  // namespace crashlab::estimation
