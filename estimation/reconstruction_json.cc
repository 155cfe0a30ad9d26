// reconstruction.json (docs/reconstruction.md), and the collision pulse's
// JSON that simulation_fit.json shares.
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "core/units.h"
#include "estimation/impact_json.h"
#include "estimation/reconstruction.h"

namespace crashlab::estimation {
using core::kDegPerRad;
namespace {

using Json = nlohmann::ordered_json;

Json Value(const std::optional<double>& v, double scale = 1.0) {
  return v && std::isfinite(*v) ? Json(*v * scale) : Json(nullptr);
}

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json StateJson(const MotionFit& fit, const MotionState& s) {
  Json j;
  j["model"] = MotionModelName(fit.model);
  j["t_s"] = s.t_s;
  j["x_m"] = s.x_m.value;
  j["y_m"] = s.y_m.value;
  j["speed_mps"] = s.speed_mps.value;
  j["heading_deg"] = s.heading_defined ? Json(s.heading_rad.value * kDegPerRad) : Json(nullptr);
  j["sigma"] = {{"x_m", Value(s.x_m.sigma)},
                {"y_m", Value(s.y_m.sigma)},
                {"xy_correlation", s.x_m.sigma && s.y_m.sigma ? Json(s.xy_correlation) : Json()},
                {"speed_mps", Value(s.speed_mps.sigma)},
                {"heading_deg", Value(s.heading_rad.sigma, kDegPerRad)}};
  Json interval;
  interval["confidence"] = s.confidence;
  if (s.speed_mps.sigma) interval["speed_mps"] = {s.speed_mps.lower, s.speed_mps.upper};
  if (s.heading_rad.sigma) {
    interval["heading_deg"] = {s.heading_rad.lower * kDegPerRad, s.heading_rad.upper * kDegPerRad};
  }
  j["interval"] = interval;
  j["vx_mps"] = s.vx_mps.value;
  j["vy_mps"] = s.vy_mps.value;
  j["points"] = fit.points;
  j["noise_sigma_m"] = fit.noise_sigma_m;
  if (fit.model == MotionModel::kBraitenberg) {
    // The fitted motors' supply voltage over the vehicle file's (battery charge).
    j["supply_scale"] = fit.state[3];
    j["sigma"]["supply_scale"] =
        fit.covariance_ok ? Json(std::sqrt(std::max(0.0, fit.covariance[21]))) : Json(nullptr);
  }
  return j;
}

// The constant-acceleration fit's acceleration: x, y and along the direction
// of travel at the window's reference time, with 1 sigma.
Json AccelerationJson(const MotionFit& fit) {
  if (!fit.fitted) return Json(nullptr);
  const auto& c = fit.covariance;
  const double ax = fit.state[4], ay = fit.state[5];
  const double vx = fit.state[2], vy = fit.state[3], speed = std::hypot(vx, vy);
  Json j;
  j["x_mps2"] = ax;
  j["y_mps2"] = ay;
  const double ux = speed > 0 ? vx / speed : 1.0, uy = speed > 0 ? vy / speed : 0.0;
  j["along_track_mps2"] = ax * ux + ay * uy;
  Json sigma = Json::object();
  if (fit.covariance_ok) {
    sigma["x_mps2"] = std::sqrt(std::max(0.0, c[4 * 6 + 4]));
    sigma["y_mps2"] = std::sqrt(std::max(0.0, c[5 * 6 + 5]));
    const double var = ux * ux * c[4 * 6 + 4] + 2 * ux * uy * c[4 * 6 + 5] + uy * uy * c[5 * 6 + 5];
    sigma["along_track_mps2"] = std::sqrt(std::max(0.0, var));
  }
  j["sigma"] = sigma;
  j["t_s"] = fit.t_ref_s;
  return j;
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
  Json dv, pdof, other, sdv, spdof, idv, ipdof;
  for (int k = 0; k < 2; ++k) {
    const std::string& n = p.vehicles[k];
    dv[n] = p.delta_v_mps[k].value;
    pdof[n] = p.pdof_rad[k].value * kDegPerRad;
    other[n] = p.other_impulse_ns[k];
    sdv[n] = Value(p.delta_v_mps[k].sigma);
    spdof[n] = Value(p.pdof_rad[k].sigma, kDegPerRad);
    idv[n] = {p.delta_v_mps[k].lower, p.delta_v_mps[k].upper};
    ipdof[n] = {p.pdof_rad[k].lower * kDegPerRad, p.pdof_rad[k].upper * kDegPerRad};
  }
  j["delta_v_mps"] = dv;
  j["pdof_deg"] = pdof;
  j["impulse_Ns"] = p.impulse_ns.value;
  j["restitution"] = p.restitution.value;
  j["restitution_fitted"] = p.restitution_fitted;
  j["energy_lost_J"] = p.energy_lost_j.value;
  j["other_impulse_Ns"] = other;
  j["sigma"] = {{"delta_v_mps", sdv},
                {"pdof_deg", spdof},
                {"impulse_Ns", Value(p.impulse_ns.sigma)},
                {"restitution", Value(p.restitution.sigma)},
                {"energy_lost_J", Value(p.energy_lost_j.sigma)}};
  j["interval_95"] = {{"delta_v_mps", idv},
                      {"pdof_deg", ipdof},
                      {"impulse_Ns", {p.impulse_ns.lower, p.impulse_ns.upper}},
                      {"restitution", {p.restitution.lower, p.restitution.upper}},
                      {"energy_lost_J", {p.energy_lost_j.lower, p.energy_lost_j.upper}}};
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
      jv["acceleration_mps2"] = AccelerationJson(v.initial_fit.constant_acceleration);
      jv["model_selection"] = v.initial_fit.selection_reason;
      vehicles[v.name] = jv;
      continue;
    }
    jv["model"] = MotionModelName(v.pre_fit.selected);
    jv["mass_kg"] = v.mass_kg;
    jv["initial"] = StateJson(v.initial_fit.Selected(), v.initial);
    jv["pre_impact"] = StateJson(v.pre_fit.Selected(), v.pre_impact);
    jv["post_impact"] = StateJson(v.post_fit.Selected(), v.post_impact);
    jv["model_selection"] = {{"initial", v.initial_fit.selection_reason},
                             {"pre_impact", v.pre_fit.selection_reason},
                             {"post_impact", v.post_fit.selection_reason}};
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
  Json ji;
  ji["t_s"] = im.t_s;
  ji["method"] = "kinematic windows";
  ji["includes"] =
      "velocity changes between the fits before and after the impact: over the post-impact "
      "window, so the drive and floor forces there are in them";
  ji["point_m"] = {im.point_m[0], im.point_m[1]};
  ji["normal"] = {im.normal[0], im.normal[1]};
  Json dv, pdof, dv_sigma;
  for (std::size_t i = 0; i < rec.vehicles.size(); ++i) {
    dv[rec.vehicles[i].name] = im.delta_v_mps[i].value;
    dv_sigma[rec.vehicles[i].name] = Value(im.delta_v_mps[i].sigma);
    pdof[rec.vehicles[i].name] = im.pdof_rad[i] * kDegPerRad;
  }
  ji["delta_v_mps"] = dv;
  ji["pdof_deg"] = pdof;
  ji["restitution"] = Number(im.restitution.value);
  ji["restitution_of_window"] = im.restitution_of_window;
  ji["energy_lost_J"] = im.energy_lost_j.value;
  ji["impulse_Ns"] = im.impulse_ns.value;
  ji["momentum_residual"] = im.momentum_residual_ns;
  ji["momentum_residual_relative"] = im.momentum_residual_relative;
  ji["momentum_before_Ns"] = {im.momentum_before_ns[0], im.momentum_before_ns[1]};
  ji["momentum_after_Ns"] = {im.momentum_after_ns[0], im.momentum_after_ns[1]};
  ji["momentum_change_relative"] = im.momentum_change_relative.value;
  ji["kinetic_energy_before_J"] = im.kinetic_before_j;
  ji["kinetic_energy_after_J"] = im.kinetic_after_j;
  ji["energy_lost_relative"] = Number(im.energy_lost_relative.value);
  ji["verdict"] = im.verdict;
  ji["verdict_momentum"] = im.momentum_verdict;
  ji["verdict_energy"] = im.energy_verdict;
  ji["sigma"] = {{"delta_v_mps", dv_sigma},
                 {"restitution", Value(im.restitution.sigma)},
                 {"energy_lost_J", Value(im.energy_lost_j.sigma)},
                 {"impulse_Ns", Value(im.impulse_ns.sigma)},
                 {"momentum_change_relative", Value(im.momentum_change_relative.sigma)},
                 {"energy_lost_relative", Value(im.energy_lost_relative.sigma)}};
  ji["detection"] = im.detection;
  if (!im.contact_point) {
    ji["contact_point"] = nullptr;
    ji["contact_point_note"] = im.contact_point_note;
  } else {
    const ContactPointImpact& cp = *im.contact_point;
    Json omega;
    for (std::size_t i = 0; i < rec.vehicles.size(); ++i) {
      omega[rec.vehicles[i].name] = {{"before", cp.omega_before[i].value * kDegPerRad},
                                     {"after", cp.omega_after[i].value * kDegPerRad}};
    }
    ji["contact_point"] = {
        {"model",
         "frictionless contact: the normal along the impulse, the lever arms from the "
         "angular impulse (headings)"},
        {"normal", {cp.normal[0], cp.normal[1]}},
        {"restitution", Number(cp.restitution.value)},
        {"energy_lost_J", Number(cp.energy_lost_j.value)},
        {"omega_dps", omega},
        {"sigma",
         {{"restitution", Value(cp.restitution.sigma)},
          {"energy_lost_J", Value(cp.energy_lost_j.sigma)}}}};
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
