#include "core/events.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/units.h"

namespace crashlab::core {
namespace {

using Json = nlohmann::ordered_json;

// Rounds to a fixed number of decimals so the file reads well and is stable.
double R(double v, int decimals = 6) {
  const double scale = std::pow(10.0, decimals);
  const double r = std::round(v * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

Json Velocity(const PlanarVelocity& v) {
  return Json{{"vx_mps", R(v.vx_mps)},
              {"vy_mps", R(v.vy_mps)},
              {"omega_dps", R(v.omega_radps * kDegPerRad, 4)}};
}

Json EventToJson(const std::vector<std::string>& names, const ContactEvent& e) {
  Json j;
  j["t_s"] = R(e.t_s);
  Json vehicles = Json::array();
  for (int v : e.vehicles) vehicles.push_back(names.at(v));
  j["vehicles"] = vehicles;
  if (e.wall >= 0) j["wall"] = e.wall;
  j["impact_end_s"] = R(e.impact_end_s);
  j["contact_end_s"] = R(e.contact_end_s);
  Json before = Json::object(), after = Json::object(), dv = Json::object(), pdof = Json::object(),
       other = Json::object(), episode_dv = Json::object();
  for (std::size_t i = 0; i < e.vehicles.size(); ++i) {
    const std::string& n = names.at(e.vehicles[i]);
    before[n] = Velocity(e.before[i]);
    after[n] = Velocity(e.after[i]);
    dv[n] = R(e.delta_v_mps[i]);
    pdof[n] = R(e.pdof_rad[i] * kDegPerRad, 3);
    other[n] = R(e.other_impulse_ns[i], 7);
    episode_dv[n] = R(e.episode_delta_v_mps[i]);
  }
  j["before"] = before;
  j["after"] = after;
  j["delta_v_mps"] = dv;
  j["pdof_deg"] = pdof;
  j["restitution"] = R(e.restitution, 5);
  j["impulse_Ns"] = R(e.impulse_ns, 7);
  j["energy_lost_J"] = R(e.energy_lost_j, 7);
  j["point_m"] = {R(e.point_m[0]), R(e.point_m[1])};
  j["normal"] = {R(e.normal[0]), R(e.normal[1])};
  j["momentum_before_Ns"] = {R(e.momentum_before_ns[0], 7), R(e.momentum_before_ns[1], 7)};
  j["momentum_after_Ns"] = {R(e.momentum_after_ns[0], 7), R(e.momentum_after_ns[1], 7)};
  j["other_impulse_Ns"] = other;
  j["episode"] = Json{{"end_s", R(e.contact_end_s)},
                      {"impulse_Ns", R(e.episode_impulse_ns, 7)},
                      {"delta_v_mps", episode_dv}};
  return j;
}

}  // namespace

std::string EventsJson(const std::vector<std::string>& names,
                       const std::vector<ContactEvent>& collisions,
                       const std::vector<ContactEvent>& wall_contacts) {
  Json root;
  root["collisions"] = Json::array();
  for (const auto& e : collisions) root["collisions"].push_back(EventToJson(names, e));
  root["wall_contacts"] = Json::array();
  for (const auto& e : wall_contacts) root["wall_contacts"].push_back(EventToJson(names, e));
  return root.dump(2) + "\n";
}

}  // namespace crashlab::core
