// Contact episodes and their collision pulse: what events.json reports.
//
// An episode runs from the first physics step with a contact impulse between
// a pair (two vehicles, or a vehicle and a wall) until they have been apart
// for kEpisodeGapS. Its collision pulse is the impact proper: from first
// contact to the last step whose contact force is impulsive (above a force no
// drive or floor push reaches, see Rules), with quiet steps of up to
// Rules::pulse_gap_s bridged, since a body rotated by the first strike can
// strike again a few milliseconds later within the same collision.
//
// The pulse's numbers are the collision's alone: the contact impulse J
// integrated over the pulse, Δv = J / m, the angular impulse about each centre
// of mass, and "after" = before + the collision's change, so that drive and
// floor forces during the pulse do not leak into them. Those forces' impulse
// over the same interval is reported beside it (ContactEvent::other_impulse_ns),
// and the whole episode's totals, pushing included, separately.
#pragma once

#include <array>
#include <map>
#include <utility>
#include <vector>

#include "core/events.h"

namespace crashlab::sim {

// One pair's contact during one physics step. key: (vehicle, other vehicle)
// with the lower index first, or (vehicle, -1 - wall index).
struct StepContact {
  std::pair<int, int> key;
  double impulse[2] = {0, 0};          // on key.first (world frame)
  double angular[2] = {0, 0};          // angular impulse (z) about each member's centre of mass
  double point_weighted[2] = {0, 0};   // Σ normal impulse × contact point
  double normal_weighted[2] = {0, 0};  // Σ normal impulse × normal (first toward second)
  double weight = 0.0;                 // Σ normal impulse
};

// A vehicle at the end of a physics step.
struct BodyState {
  core::PlanarVelocity velocity;
  double x_m = 0.0, y_m = 0.0;  // centre of mass
  double heading_rad = 0.0;
};

class ContactEpisodes {
 public:
  struct Rules {
    double dt_s = 1e-3;
    // A step's contact is impulsive when its force exceeds this [N].
    double pulse_force_n = 1.0;
    double pulse_gap_s = 0.01;    // quiet time that ends a pulse
    double episode_gap_s = 0.05;  // time apart that ends an episode
  };
  ContactEpisodes(const Rules& rules, std::vector<double> masses_kg,
                  std::vector<double> inertias_kgm2);

  // True while an episode is open: AddStep then needs every step.
  bool Busy() const { return !episodes_.empty(); }

  // After physics step `step` (1-based: it ends at step × dt): the step's
  // contacts, every vehicle's velocity before the step and state after it,
  // and the floor's force (tyres, drive, rolling resistance) on each during it.
  void AddStep(long step, const std::vector<StepContact>& contacts,
               const std::vector<core::PlanarVelocity>& before, const std::vector<BodyState>& now,
               const std::vector<std::array<double, 3>>& floor_force);

  // Closes the episodes still open; the events, each kind in time order.
  void Finish(std::vector<core::ContactEvent>* collisions,
              std::vector<core::ContactEvent>* wall_contacts);

 private:
  // Integrals since the episode's first contact.
  struct Sums {
    double impulse[2] = {0, 0};
    double angular[2] = {0, 0};
    double point_weighted[2] = {0, 0};
    double normal_weighted[2] = {0, 0};
    double weight = 0.0;
    double other[2][2] = {{0, 0}, {0, 0}};  // floor force impulse, per member
  };
  struct Episode {
    core::ContactEvent event;
    std::vector<double> heading_at_start;
    std::vector<std::array<double, 2>> centre_at_start;
    Sums running, pulse;
    bool pulse_open = true;
    long last_contact_step = 0, last_impulsive_step = 0;
    std::vector<core::PlanarVelocity> at_last_contact;
  };
  void Close(Episode& ep);

  Rules rules_;
  long pulse_gap_steps_ = 0, episode_gap_steps_ = 0;
  std::vector<double> mass_, inertia_;
  std::map<std::pair<int, int>, Episode> episodes_;
  std::vector<core::ContactEvent> collisions_, wall_contacts_;
};

}  // namespace crashlab::sim
