#include "pipeline/homework_momentum.h"

#include <cmath>

namespace crashlab::pipeline {

homework::Outcome MomentumOutcome(const estimation::MomentumSolution& s) {
  homework::Outcome o;
  for (const estimation::MomentumBodyResult& r : s.bodies) {
    homework::BodyOutcome b;
    b.name = r.name;
    b.mass_kg = r.mass_kg;
    b.vx_before = r.before.speed_mps * std::cos(r.before.heading_rad);
    b.vy_before = r.before.speed_mps * std::sin(r.before.heading_rad);
    b.vx_after = r.after.speed_mps * std::cos(r.after.heading_rad);
    b.vy_after = r.after.speed_mps * std::sin(r.after.heading_rad);
    b.speed_before_sigma = r.before.speed_sigma_mps;
    b.heading_before_sigma = r.before.heading_sigma_rad;
    b.speed_after_sigma = r.after.speed_sigma_mps;
    b.heading_after_sigma = r.after.heading_sigma_rad;
    o.bodies.push_back(b);
  }
  o.energy_lost_j = homework::Valued{s.energy_lost_j, s.energy_lost_sigma_j};
  return o;
}

}  // namespace crashlab::pipeline
