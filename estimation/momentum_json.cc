// The solution of a momentum problem as JSON (docs/momentum.md).
#include <nlohmann/json.hpp>

#include "core/estimate.h"
#include "estimation/estimate.h"
#include "estimation/momentum.h"
#include "estimation/momentum_model.h"

namespace crashlab::estimation {
namespace {

using internal::kDegPerRad;
// The two-sided 95 % point of the normal distribution: the linearised
// sigmas' interval.
using core::kZ95;

nlohmann::ordered_json VelocityJson(const MomentumVelocity& v) {
  nlohmann::ordered_json j;
  j["speed_mps"] = core::EstimateJson(MakeEstimate(v.speed_mps, v.speed_sigma_mps, kZ95));
  j["heading_deg"] =
      core::EstimateJson(MakeEstimate(v.heading_rad, v.heading_sigma_rad, kZ95), kDegPerRad);
  nlohmann::ordered_json solved = nlohmann::ordered_json::array();
  if (v.speed_solved) solved.push_back("speed_mps");
  if (v.heading_solved) solved.push_back("heading_deg");
  j["solved"] = solved;
  return j;
}

nlohmann::ordered_json BodiesJson(const std::vector<MomentumBodyResult>& bodies) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& b : bodies) {
    nlohmann::ordered_json j;
    j["name"] = b.name;
    j["mass_kg"] = b.mass_kg;
    j["before"] = VelocityJson(b.before);
    j["after"] = VelocityJson(b.after);
    list.push_back(j);
  }
  return list;
}

}  // namespace

std::string MomentumSolutionJson(const MomentumSolution& s) {
  nlohmann::ordered_json j;
  j["determination"] = s.determination;
  j["unknowns"] = s.unknowns;
  j["equations"] = s.equations;
  j["one_dimensional"] = s.one_dimensional;
  j["elastic"] = s.elastic;
  j["bodies"] = BodiesJson(s.bodies);
  j["energy_before_J"] = s.energy_before_j;
  j["energy_after_J"] = s.energy_after_j;
  j["energy_lost_J"] =
      core::EstimateJson(MakeEstimate(s.energy_lost_j, s.energy_lost_sigma_j, kZ95));
  j["momentum_residual"] = {{"x_kg_mps", s.momentum_residual_x_kg_mps},
                            {"y_kg_mps", s.momentum_residual_y_kg_mps},
                            {"norm_kg_mps", s.momentum_residual_kg_mps},
                            {"relative", s.momentum_residual_relative}};
  if (s.energy_residual_j) j["energy_residual_J"] = *s.energy_residual_j;
  nlohmann::ordered_json alternatives = nlohmann::ordered_json::array();
  for (const auto& a : s.alternatives) alternatives.push_back(BodiesJson(a));
  j["alternatives"] = alternatives;
  j["warnings"] = s.warnings;
  return j.dump(2) + "\n";
}

}  // namespace crashlab::estimation
