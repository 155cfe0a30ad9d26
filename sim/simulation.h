// Simulating a scenario: two (or more) Braitenberg vehicles on a floor, their
// motors, sensors and Arduino controllers, and every contact between them.
//
// How the robot is modelled (docs/simulation.md has the reasoning):
//  - Each vehicle is one Bullet rigid body (a box, the chassis) constrained to
//    planar motion: x, y and yaw. Vehicle-vehicle and vehicle-wall contacts are
//    Bullet's, with the scenario's restitution and friction for each pair.
//  - The floor acts through a tyre-force model at each wheel's contact point
//    (regularised Coulomb friction on the slip between tyre and floor, plus
//    rolling resistance) and at the caster, as vehicle simulators do; the wheel
//    spin is a state of its own, driven by the DC motor, so wheels slip when
//    the vehicles push each other and stall when blocked.
//  - Normal loads are static (weight shared by axle and caster by moment
//    balance): the robots do not pitch, roll or leave the floor.
//  - The controller runs at its own rate, reading the sensors (with the other
//    vehicle able to shadow a light: a Bullet ray test) and writing PWM.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/events.h"
#include "core/scenario.h"
#include "core/trajectory.h"
#include "sim/staging.h"

namespace crashlab::sim {

struct SimOptions {
  // Collect trajectory samples at the scenario's output rate. Off for callers
  // that only want the contact events (it is cheap either way).
  bool record_trajectory = true;

  // Record the floor's force and torque on every vehicle at every physics step
  // (SimResult::floor_forces). For replaying a run in bare Bullet, as the
  // simulation benchmark does to compare like with like.
  bool record_floor_forces = false;

  // Throws core::InputError naming the field for an invalid value (two flags:
  // every value is valid).
  void Check() const {}
};

struct SimSummary {
  long steps = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;  // not deterministic; never written to an output file
  int collisions = 0;
  int wall_contacts = 0;

  std::string BriefReport() const;
};

struct SimResult {
  std::vector<core::TrajectorySample> trajectory;  // time-major, vehicles in scenario order
  std::vector<core::ContactEvent> collisions;      // vehicle-vehicle, in time order
  std::vector<core::ContactEvent> wall_contacts;   // vehicle-wall, in time order
  // With SimOptions::record_floor_forces: per step, per vehicle, {fx_n, fy_n, torque_nm}.
  std::vector<std::array<double, 3>> floor_forces;
  // What `pwm: auto` chose, and the start speeds the motors will not hold
  // (ResolveStaging).
  std::vector<StagingNote> staging;
  SimSummary summary;
};

// Runs the scenario from t = 0 to its duration, its `pwm: auto` solved first
// (ResolveStaging). Deterministic: the same scenario (including its seed)
// gives bit-identical results.
SimResult Simulate(const core::Scenario& scenario, const SimOptions& options = {});

}  // namespace crashlab::sim
