#include "sim/contact_episodes.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace crashlab::sim {
namespace {

double WrapPi(double a) { return std::remainder(a, 2.0 * M_PI); }

double KineticEnergy(double mass, double inertia, const core::PlanarVelocity& v) {
  return 0.5 * mass * (v.vx_mps * v.vx_mps + v.vy_mps * v.vy_mps) +
         0.5 * inertia * v.omega_radps * v.omega_radps;
}

}  // namespace

ContactEpisodes::ContactEpisodes(const Rules& rules, std::vector<double> masses_kg,
                                 std::vector<double> inertias_kgm2)
    : rules_(rules),
      pulse_gap_steps_(std::lround(rules.pulse_gap_s / rules.dt_s)),
      episode_gap_steps_(std::lround(rules.episode_gap_s / rules.dt_s)),
      mass_(std::move(masses_kg)),
      inertia_(std::move(inertias_kgm2)) {
  CRASHLAB_CHECK(mass_.size() == inertia_.size(), "one inertia per mass");
}

void ContactEpisodes::AddStep(long step, const std::vector<StepContact>& contacts,
                              const std::vector<core::PlanarVelocity>& before,
                              const std::vector<BodyState>& now,
                              const std::vector<std::array<double, 3>>& floor_force) {
  const double t_s = step * rules_.dt_s;
  for (const StepContact& c : contacts) {
    if (episodes_.count(c.key)) continue;
    Episode ep;
    ep.event.vehicles.push_back(c.key.first);
    if (c.key.second >= 0) {
      ep.event.vehicles.push_back(c.key.second);
    } else {
      ep.event.wall = -1 - c.key.second;
    }
    ep.event.t_s = t_s - rules_.dt_s;  // contact began during this step
    for (int v : ep.event.vehicles) {
      ep.event.before.push_back(before[v]);
      ep.heading_at_start.push_back(now[v].heading_rad);
      ep.centre_at_start.push_back({now[v].x_m, now[v].y_m});
    }
    ep.last_impulsive_step = step;  // the first contact step opens the pulse
    episodes_.emplace(c.key, std::move(ep));
  }

  for (auto& entry : episodes_) {
    // Not a structured binding: clang 14 cannot capture one in the lambda below.
    const std::pair<int, int>& key = entry.first;
    Episode& ep = entry.second;
    const std::vector<int>& members = ep.event.vehicles;
    Sums& run = ep.running;
    for (std::size_t k = 0; k < members.size(); ++k) {
      run.other[k][0] += floor_force[members[k]][0] * rules_.dt_s;
      run.other[k][1] += floor_force[members[k]][1] * rules_.dt_s;
    }
    const auto found = std::find_if(contacts.begin(), contacts.end(),
                                    [&](const StepContact& c) { return c.key == key; });
    const StepContact* c = found == contacts.end() ? nullptr : &*found;
    if (c != nullptr) {
      for (int i = 0; i < 2; ++i) {
        run.impulse[i] += c->impulse[i];
        run.angular[i] += c->angular[i];
        run.point_weighted[i] += c->point_weighted[i];
        run.normal_weighted[i] += c->normal_weighted[i];
      }
      run.weight += c->weight;
      ep.last_contact_step = step;
      ep.event.contact_end_s = t_s;
      ep.at_last_contact.clear();
      for (int v : members) ep.at_last_contact.push_back(now[v].velocity);
    }
    if (!ep.pulse_open) continue;
    const bool first = ep.pulse.weight == 0.0;
    const bool impulsive = c != nullptr && std::hypot(c->impulse[0], c->impulse[1]) >=
                                               rules_.pulse_force_n * rules_.dt_s;
    if (first || impulsive) {
      ep.pulse = run;
      ep.last_impulsive_step = step;
      ep.event.impact_end_s = t_s;
    } else if (step - ep.last_impulsive_step >= pulse_gap_steps_) {
      ep.pulse_open = false;
    }
  }

  for (auto it = episodes_.begin(); it != episodes_.end();) {
    if (step - it->second.last_contact_step > episode_gap_steps_) {
      Close(it->second);
      it = episodes_.erase(it);
    } else {
      ++it;
    }
  }
}

void ContactEpisodes::Close(Episode& ep) {
  core::ContactEvent& e = ep.event;
  const Sums& p = ep.pulse;
  const std::size_t n = e.vehicles.size();
  CRASHLAB_CHECK(p.weight > 0.0, "a pulse has a contact impulse");
  e.point_m[0] = p.point_weighted[0] / p.weight;
  e.point_m[1] = p.point_weighted[1] / p.weight;
  double nx = p.normal_weighted[0], ny = p.normal_weighted[1];
  if (std::hypot(nx, ny) < 1e-12) {  // opposite normals cancelled: use the impulse
    nx = -p.impulse[0];
    ny = -p.impulse[1];
  }
  const double nn = std::hypot(nx, ny);
  e.normal[0] = nn > 0 ? nx / nn : 1.0;
  e.normal[1] = nn > 0 ? ny / nn : 0.0;
  e.impulse_ns = std::hypot(p.impulse[0], p.impulse[1]);
  e.episode_impulse_ns = std::hypot(ep.running.impulse[0], ep.running.impulse[1]);

  double ke_before = 0.0, ke_after = 0.0;
  for (int c = 0; c < 2; ++c) e.momentum_before_ns[c] = e.momentum_after_ns[c] = 0.0;
  e.after.clear();
  for (std::size_t k = 0; k < n; ++k) {
    const int v = e.vehicles[k];
    const double m = mass_[v], inertia = inertia_[v];
    // The contact impulse on member k: +J on the first, -J on the second.
    const double sign = k == 0 ? 1.0 : -1.0;
    const double jx = sign * p.impulse[0], jy = sign * p.impulse[1];
    const core::PlanarVelocity& b = e.before[k];
    const core::PlanarVelocity a{b.vx_mps + jx / m, b.vy_mps + jy / m,
                                 b.omega_radps + p.angular[k] / inertia};
    e.after.push_back(a);
    e.delta_v_mps.push_back(std::hypot(jx, jy) / m);
    e.pdof_rad.push_back(WrapPi(std::atan2(-jy, -jx) - ep.heading_at_start[k]));
    e.other_impulse_ns.push_back(std::hypot(p.other[k][0], p.other[k][1]));
    const core::PlanarVelocity& last = ep.at_last_contact[k];
    e.episode_delta_v_mps.push_back(std::hypot(last.vx_mps - b.vx_mps, last.vy_mps - b.vy_mps));
    ke_before += KineticEnergy(m, inertia, b);
    ke_after += KineticEnergy(m, inertia, a);
    e.momentum_before_ns[0] += m * b.vx_mps;
    e.momentum_before_ns[1] += m * b.vy_mps;
    e.momentum_after_ns[0] += m * a.vx_mps;
    e.momentum_after_ns[1] += m * a.vy_mps;
  }
  e.energy_lost_j = ke_before - ke_after;

  // Normal velocity of the contact point on member k (a wall is at rest).
  auto normal_speed = [&](const std::vector<core::PlanarVelocity>& vel, std::size_t k) {
    const double rx = e.point_m[0] - ep.centre_at_start[k][0];
    const double ry = e.point_m[1] - ep.centre_at_start[k][1];
    const double px = vel[k].vx_mps - vel[k].omega_radps * ry;
    const double py = vel[k].vy_mps + vel[k].omega_radps * rx;
    return px * e.normal[0] + py * e.normal[1];
  };
  // Closing speed: the first member's point toward the second, minus the second's.
  auto closing = [&](const std::vector<core::PlanarVelocity>& vel) {
    double c = normal_speed(vel, 0);
    if (n == 2) c -= normal_speed(vel, 1);
    return c;
  };
  const double closing_before = closing(e.before);
  e.restitution = closing_before > 1e-9 ? std::max(0.0, -closing(e.after) / closing_before) : 0.0;
  (n == 2 ? collisions_ : wall_contacts_).push_back(e);
}

void ContactEpisodes::Finish(std::vector<core::ContactEvent>* collisions,
                             std::vector<core::ContactEvent>* wall_contacts) {
  for (auto& [key, ep] : episodes_) Close(ep);  // still in contact at the end
  episodes_.clear();
  auto by_time = [](const core::ContactEvent& a, const core::ContactEvent& b) {
    return a.t_s < b.t_s;
  };
  std::stable_sort(collisions_.begin(), collisions_.end(), by_time);
  std::stable_sort(wall_contacts_.begin(), wall_contacts_.end(), by_time);
  *collisions = std::move(collisions_);
  *wall_contacts = std::move(wall_contacts_);
}

}  // namespace crashlab::sim
