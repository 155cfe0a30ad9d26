// The planar rigid-body impact at the contact point, from the tracks alone:
// each vehicle's angular velocity before and after from straight-line fits
// of its heading, and the contact point's lever arms from the angular
// impulse. For a frictionless contact the impulse acts along the contact
// normal, so the normal is the impulse's direction and each lever arm's
// component across it is I Δω / |J|: Newton's restitution at the contact
// point, rotation included, needs no geometry (Brach's planar impact with
// the tangential impulse zero). docs/reconstruction.md.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "core/tracks.h"
#include "estimation/estimate.h"

namespace crashlab::estimation {

// dθ/dt from a least-squares line through the heading column's values in
// [from_s, to_s] (unwrapped; a body axis only, not a direction of travel),
// with its 1-sigma from the scatter; none with fewer than 3 headings.
std::optional<Estimate> FitAngularRate(const core::VehicleTrack& track, double from_s, double to_s,
                                       double z);

struct ContactPointImpact {
  std::array<double, 2> normal{};  // along the impulse on the second vehicle, unit
  Estimate restitution;            // -(normal closing speed after)/(before) at the contact point
  Estimate energy_lost_j;          // translation and rotation
  std::array<Estimate, 2> omega_before, omega_after;  // [rad/s], per vehicle
};

// The velocities {va, vb, va', vb'} (x, y each) with their 8x8 covariance
// (row-major), the masses and inertias (about the centres, z), and the
// angular rates. None when the impulse is too small to give a direction.
std::optional<ContactPointImpact> ContactPointImpactOf(const std::array<double, 8>& velocities,
                                                       const std::array<double, 64>& covariance,
                                                       const std::array<double, 2>& masses,
                                                       const std::array<double, 2>& inertias,
                                                       const std::array<Estimate, 2>& omega_before,
                                                       const std::array<Estimate, 2>& omega_after,
                                                       double z);

}  // namespace crashlab::estimation
