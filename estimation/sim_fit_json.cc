// simulation_fit.json (docs/reconstruction.md).
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/estimate.h"
#include "core/units.h"
#include "estimation/impact_json.h"
#include "estimation/sim_fit.h"

namespace crashlab::estimation {

std::string SimFitJson(const SimFitResult& fit) {
  nlohmann::ordered_json j;
  auto est = [](const Estimate& e, double scale) { return core::EstimateJson(e, scale); };
  j["t0_s"] = fit.t0_s;
  for (const auto& v : fit.vehicles) {
    auto& o = j["vehicles"][v.name];
    o["x_m"] = est(v.x_m, 1.0);
    o["y_m"] = est(v.y_m, 1.0);
    o["heading_deg"] = est(v.heading_rad, core::kDegPerRad);
    o["speed_mps"] = est(v.speed_mps, 1.0);
    if (v.supply_v) o["supply_v"] = est(*v.supply_v, 1.0);
    o["first_seen_s"] = v.first_seen_s;
  }
  if (fit.restitution) j["restitution"] = est(*fit.restitution, 1.0);
  if (fit.impact_restitution) j["impact_restitution"] = est(*fit.impact_restitution, 1.0);
  if (fit.impact) j["impact"] = CollisionPulseToJson(*fit.impact);
  if (fit.restitution_sigma_bound) j["restitution_sigma_bound"] = *fit.restitution_sigma_bound;
  auto profile = [](const std::vector<std::pair<double, double>>& pts) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& [value, rise] : pts) a.push_back({value, rise});
    return a;
  };
  if (!fit.restitution_profile.empty()) {
    j["restitution_profile"] = profile(fit.restitution_profile);
  }
  if (!fit.floor_friction_profile.empty()) {
    j["floor_friction_profile"] = profile(fit.floor_friction_profile);
  }
  if (fit.floor_friction) j["floor_friction"] = est(*fit.floor_friction, 1.0);
  if (fit.floor_friction_sigma_bound) {
    j["floor_friction_sigma_bound"] = *fit.floor_friction_sigma_bound;
  }
  j["rms_residual_m"] = fit.rms_residual_m;
  j["rms_residual_whole_m"] = fit.rms_residual_whole_m;
  j["residual_correlation_factor"] = fit.residual_correlation_factor;
  j["observations"] = fit.observations;
  j["simulations"] = fit.simulations;
  j["warnings"] = fit.warnings;
  return j.dump(2) + "\n";
}

}  // namespace crashlab::estimation
