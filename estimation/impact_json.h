// The JSON of a collision pulse estimate, shared by reconstruction.json and
// simulation_fit.json (docs/reconstruction.md).
#pragma once

#include <nlohmann/json.hpp>

#include "estimation/reconstruction.h"

namespace crashlab::estimation {

// {t_s, method, includes, delta_v_mps: {NAME}, pdof_deg: {NAME}, impulse_Ns,
//  restitution, restitution_fitted, energy_lost_J, other_impulse_Ns: {NAME},
//  sigma: {...}, interval_95: {...}}
nlohmann::ordered_json CollisionPulseToJson(const CollisionPulseEstimate& pulse);

}  // namespace crashlab::estimation
