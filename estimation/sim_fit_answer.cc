// The fitted simulation as the reconstruction's answer (sim_fit.h:
// AdoptSimulationAnswer): its states in the MotionState form the kinematic
// windows' have, so every reader of a reconstruction (reconstruction.json,
// batch.csv, the homework check, the page) takes the same answer.
#include <cmath>
#include <string>

#include "estimation/sim_fit.h"

namespace crashlab::estimation {
namespace {

// A speed and a direction of travel with their sigmas, as a state: the
// velocity's components and their covariance from the two taken as
// independent (the pulse carries no correlation between them).
MotionState FromSpeedHeading(double t_s, const Estimate& speed, const Estimate& heading, double z) {
  MotionState m;
  m.t_s = t_s;
  m.speed_mps = speed;
  m.heading_rad = heading;
  const double c = std::cos(heading.value), s = std::sin(heading.value), v = speed.value;
  if (speed.sigma && heading.sigma) {
    const double sv = *speed.sigma, sh = *heading.sigma;
    // J = d(vx, vy)/d(v, h) = [[c, -v s], [s, v c]]; cov = J diag(sv^2, sh^2) J^T.
    const double xx = c * c * sv * sv + v * v * s * s * sh * sh;
    const double yy = s * s * sv * sv + v * v * c * c * sh * sh;
    const double xy = c * s * (sv * sv - v * v * sh * sh);
    m.vx_mps = core::MakeEstimate(v * c, std::sqrt(xx), z);
    m.vy_mps = core::MakeEstimate(v * s, std::sqrt(yy), z);
    m.velocity_covariance = {xx, xy, xy, yy};
  } else {
    m.vx_mps = core::MakeEstimate(v * c, std::nullopt, z);
    m.vy_mps = core::MakeEstimate(v * s, std::nullopt, z);
  }
  return m;
}

MotionState Start(const SimFitVehicle& fv, double t0_s, double z) {
  if (!fv.at_first_seen) {
    MotionState m = FromSpeedHeading(t0_s, fv.speed_mps, fv.heading_rad, z);
    m.x_m = fv.x_m;
    m.y_m = fv.y_m;
    return m;
  }
  // Not seen at t0_s: where it is first seen, the simulation's values alone.
  const core::TrajectorySample& s = *fv.at_first_seen;
  const double speed = std::hypot(s.vx_mps, s.vy_mps);
  MotionState m =
      FromSpeedHeading(s.t_s, core::MakeEstimate(speed, std::nullopt, z),
                       core::MakeEstimate(std::atan2(s.vy_mps, s.vx_mps), std::nullopt, z), z);
  m.x_m = core::MakeEstimate(s.x_m, std::nullopt, z);
  m.y_m = core::MakeEstimate(s.y_m, std::nullopt, z);
  m.warnings.push_back(
      "first tracked after the clip's start: the fitted simulation's state where it is first "
      "seen, without sigmas");
  return m;
}

}  // namespace

void AdoptSimulationAnswer(const SimFitResult& fit, Reconstruction* rec) {
  if (!fit.failure.empty() || !rec->impact || !fit.impact) return;
  const CollisionPulseEstimate& p = *fit.impact;
  AnswerByPulse(p, &*rec->impact);
  const bool windows = rec->impact->windows_missing.empty();
  for (VehicleReconstruction& v : rec->vehicles) {
    const int k = p.vehicles[0] == v.name ? 0 : p.vehicles[1] == v.name ? 1 : -1;
    const SimFitVehicle* fv = nullptr;
    for (const SimFitVehicle& f : fit.vehicles) {
      if (f.name == v.name) fv = &f;
    }
    if (k < 0 || fv == nullptr) continue;
    const double z = TwoSidedZ(v.pre_impact.confidence);
    VehicleReconstruction::Simulated s;
    s.initial = Start(*fv, fit.t0_s, z);
    s.pre_impact = FromSpeedHeading(p.t_s, p.speed_before_mps[k], p.heading_before_rad[k], z);
    s.post_impact = FromSpeedHeading(p.t_s, p.speed_after_mps[k], p.heading_after_rad[k], z);
    for (MotionState* m : {&s.pre_impact, &s.post_impact}) {
      if (windows) {
        m->x_m = v.pre_impact.x_m;
        m->y_m = v.pre_impact.y_m;
        m->xy_correlation = v.pre_impact.xy_correlation;
      } else if (fv->at_impact) {
        m->x_m = core::MakeEstimate(fv->at_impact->x_m, std::nullopt, z);
        m->y_m = core::MakeEstimate(fv->at_impact->y_m, std::nullopt, z);
      }
    }
    v.simulated = s;
  }
}

}  // namespace crashlab::estimation
