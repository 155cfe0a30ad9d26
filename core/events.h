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

// One contact episode between two vehicles, or between a vehicle and a wall.
//
// The episode runs from the first physics step with a contact impulse to the
// last. Its impulsive phase (the impact proper) is the opening run of steps
// whose contact force exceeds what floor traction alone could sustain; "before"
// is the state just before the episode, "after" the state at the end of the
// impulsive phase. Everything after that (vehicles pushing each other with their
// motors) is contact, not impact.
struct ContactEvent {
  std::vector<int> vehicles;           // one (wall contact) or two (a, b) vehicle indices
  int wall = -1;                       // wall segment index for a wall contact, else -1
  double t_s = 0.0;                    // start of contact
  double impact_end_s = 0.0;           // end of the impulsive phase
  double contact_end_s = 0.0;          // last step with contact
  std::vector<PlanarVelocity> before;  // per entry of `vehicles`
  std::vector<PlanarVelocity> after;
  std::vector<double> delta_v_mps;  // |v_after - v_before| of the centre of mass
  std::vector<double> pdof_rad;     // principal direction of force, vehicle frame:
                                    // direction the force comes from, 0 = frontal,
                                    // +90 deg = from the left, counter-clockwise
  double restitution = 0.0;         // -(normal closing speed after)/(before) at the contact point
  double impulse_ns = 0.0;          // |impulse| on the first vehicle over the impulsive phase
  double energy_lost_j = 0.0;       // kinetic energy (translation + rotation) before - after
  double point_m[2] = {0, 0};       // impulse-weighted contact point
  double normal[2] = {0, 0};  // unit normal, from vehicles[0] toward vehicles[1] (or the wall)
  double momentum_before_ns[2] = {0, 0};  // total linear momentum of the vehicles involved
  double momentum_after_ns[2] = {0, 0};
};

// events.json text: {"collisions": [...], "wall_contacts": [...]}.
std::string EventsJson(const std::vector<std::string>& vehicle_names,
                       const std::vector<ContactEvent>& collisions,
                       const std::vector<ContactEvent>& wall_contacts);

}  // namespace crashlab::core
