// A collision's outcome (each body's velocity just before and just after,
// and what the source measured of the impact) and the key value of a
// question asked of it: "car2.velocity_after", "energy_lost", ... with the
// slips that the problem itself suggests (momentum of one body only, kinetic
// energy with the speed not squared). docs/homework.md lists the quantities.
//
// Whoever has a solved problem (a momentum problem, a simulation, a
// reconstruction) fills an Outcome; Evaluate gives the KeyValue that
// GradeAnswer (homework/grading.h) grades an answer against.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "homework/grading.h"

namespace crashlab::homework {

struct Valued {
  double value = 0.0;
  std::optional<double> sigma;
};

// One body's velocities just before and just after the collision (SI, world
// frame) and their 1-sigmas where the source has them.
struct BodyOutcome {
  std::string name;
  double mass_kg = 0.0;
  double vx_before = 0.0, vy_before = 0.0, vx_after = 0.0, vy_after = 0.0;
  std::optional<double> speed_before_sigma, heading_before_sigma;
  std::optional<double> speed_after_sigma, heading_after_sigma;
  std::optional<double> delta_v_sigma;
  std::optional<double> delta_v;  // where the source measures it (else |v after - v before|)
  std::string controller;         // scenarios: the program's name
};

struct Outcome {
  std::vector<BodyOutcome> bodies;
  std::optional<double> impact_t_s;  // where the source has one
  // Where the source measures them; else impulse and energy lost are
  // computed from the bodies (restitution is then undefined).
  std::optional<Valued> impulse_ns, restitution, energy_lost_j;
};

// The dimension and default unit ("m/s", "deg", "J", "kg m/s", "N s", "") of
// a quantity, or nullopt and `*why` for one that is not known.
std::optional<std::pair<Dimension, std::string>> QuantityDimension(const std::string& quantity,
                                                                   std::string* why);

// The key value of `quantity` in `outcome`, in `unit` (the quantity's
// default when empty), or nullopt and `*why` (an unknown quantity, a body the
// outcome does not have, the heading of a body at rest, a restitution the
// source does not define).
std::optional<KeyValue> Evaluate(const Outcome& outcome, const std::string& quantity,
                                 const std::string& unit, std::string* why);

}  // namespace crashlab::homework
