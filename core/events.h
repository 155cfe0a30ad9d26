// Contact events: what happened at each impact (events.json). docs/formats.md
// documents the file.
#pragma once

#include <string>
#include <vector>

namespace crashlab::core {

// A vehicle's planar rigid-body velocity, world frame.
struct PlanarVelocity {
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double omega_radps = 0.0;
};

// One contact episode between two vehicles, or between a vehicle and a wall
// (sim/contact_episodes.h has the rules, docs/formats.md the file).
//
// The episode runs from the first physics step with a contact impulse until
// the pair has been apart for 50 ms. Its collision pulse is the impact proper:
// from first contact to the last step whose contact force exceeds what floor
// traction and motors could push with, quiet gaps of up to 10 ms bridged (a
// second strike of a body the first set rotating is the same collision).
// "before" is the state just before contact; "after", Δv, PDOF, restitution
// and energy are the collision's alone: the contact impulse over the pulse
// added to "before", so the drive and floor forces during the pulse (their
// impulse is other_impulse_ns) and the pushing afterwards (episode_*) are not
// in them.
struct ContactEvent {
  std::vector<int> vehicles;                // one (wall contact) or two (a, b) vehicle indices
  int wall = -1;                            // wall segment index for a wall contact, else -1
  double t_s = 0.0;                         // start of contact
  double impact_end_s = 0.0;                // end of the collision pulse
  double contact_end_s = 0.0;               // last step with contact
  std::vector<PlanarVelocity> before;       // per entry of `vehicles`
  std::vector<PlanarVelocity> after;        // before + the collision pulse's change
  std::vector<double> delta_v_mps;          // |pulse impulse| / mass
  std::vector<double> other_impulse_ns;     // |floor + drive impulse| over the pulse
  double episode_impulse_ns = 0.0;          // |contact impulse| over the whole episode
  std::vector<double> episode_delta_v_mps;  // |v(contact end) - v(before)|, all forces
  std::vector<double> pdof_rad;             // principal direction of force, vehicle frame:
                                            // direction the force comes from, 0 = frontal,
                                            // +90 deg = from the left, counter-clockwise
  double restitution = 0.0;    // -(normal closing speed after)/(before) at the contact point
  double impulse_ns = 0.0;     // |contact impulse| on the first vehicle over the pulse
  double energy_lost_j = 0.0;  // kinetic energy (translation + rotation) before - after
  double point_m[2] = {0, 0};  // impulse-weighted contact point
  double normal[2] = {0, 0};   // unit normal, from vehicles[0] toward vehicles[1] (or the wall)
  double momentum_before_ns[2] = {0, 0};  // total linear momentum of the vehicles involved
  double momentum_after_ns[2] = {0, 0};
};

// events.json text: {"collisions": [...], "wall_contacts": [...]}.
std::string EventsJson(const std::vector<std::string>& vehicle_names,
                       const std::vector<ContactEvent>& collisions,
                       const std::vector<ContactEvent>& wall_contacts);

}  // namespace crashlab::core
