// How far apart two vehicles' centres were when they met, from the kinematic
// windows alone: the stated sizes take no part. A collision bends each
// centre's path at the moment of contact, so each vehicle's pre- and
// post-impact lines meet there; the one time at which both pairs of lines
// come closest (least squares) is the contact, and the pre-impact lines'
// positions then are the centres at contact. For two discs the distance is
// the sum of their radii: it checks the vehicles file's diameters, and
// simulation in the loop takes it where they disagree (pipeline/fit.cc).
#pragma once

#include <optional>

#include "estimation/motion_fit.h"

namespace crashlab::estimation {

struct ContactDistance {
  double t_s = 0.0;  // the contact, where the lines bend [s]
  Estimate distance_m;
};

// From each vehicle's states just before and just after the impact (the
// windows' fits at one time); its sigma propagated from the states' sigmas
// (positions and velocities, taken as independent); `z` for the interval.
// None where the states carry no sigmas or the velocities barely change (no
// bend to find).
std::optional<ContactDistance> ContactDistanceOf(const MotionState& pre_a,
                                                 const MotionState& post_a,
                                                 const MotionState& pre_b,
                                                 const MotionState& post_b, double z);

}  // namespace crashlab::estimation
