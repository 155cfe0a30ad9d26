#include "estimation/sim_fit_layout.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/units.h"

namespace crashlab::estimation::internal {

ContiguousBlocks::ContiguousBlocks(const ParameterBlocks& blocks) {
  std::vector<std::size_t> offsets;
  for (const std::vector<double>& b : blocks) {
    offsets.push_back(values_.size());
    values_.insert(values_.end(), b.begin(), b.end());
  }
  for (std::size_t offset : offsets) pointers_.push_back(values_.data() + offset);
}

void ContiguousBlocks::CopyTo(ParameterBlocks* blocks) const {
  for (std::size_t k = 0; k < blocks->size(); ++k) {
    std::copy(pointers_[k], pointers_[k] + (*blocks)[k].size(), (*blocks)[k].begin());
  }
}

ParameterLayout::ParameterLayout(std::size_t vehicles, bool cruising, bool fit_floor_friction,
                                 bool fit_restitution)
    : vehicles_(vehicles), cruising_(cruising) {
  if (fit_floor_friction) scalars_.push_back(SceneScalar::kFloorFriction);
  if (fit_restitution) scalars_.push_back(SceneScalar::kRestitution);
}

bool ParameterLayout::Fits(SceneScalar s) const {
  return std::find(scalars_.begin(), scalars_.end(), s) != scalars_.end();
}

std::size_t ParameterLayout::BlockOf(SceneScalar s) const {
  const auto it = std::find(scalars_.begin(), scalars_.end(), s);
  CRASHLAB_CHECK(it != scalars_.end(), "a scalar the fit does not vary");
  return vehicles_ + static_cast<std::size_t>(it - scalars_.begin());
}

const char* ParameterLayout::Name(SceneScalar s) {
  return s == SceneScalar::kFloorFriction ? "floor friction" : "restitution";
}

const char* ParameterLayout::ShortName(SceneScalar s) {
  return s == SceneScalar::kFloorFriction ? "friction" : "restitution";
}

double ParameterLayout::Lower(SceneScalar) { return 0.0; }

double ParameterLayout::Tolerance(SceneScalar s) {
  return s == SceneScalar::kRestitution ? 0.05 : 0.1;
}

double ParameterLayout::Upper(SceneScalar s) {
  return s == SceneScalar::kFloorFriction ? 2.0 : 1.0;
}

ParameterBlocks ParameterLayout::Blocks(const std::vector<VehicleStart>& starts,
                                        const core::Scenario& scenario) const {
  ParameterBlocks p(vehicles_, std::vector<double>(kVehicleBlockSize));
  for (std::size_t v = 0; v < vehicles_; ++v) SetStart(&p, v, starts[v]);
  for (SceneScalar s : scalars_) {
    p.push_back({s == SceneScalar::kFloorFriction ? scenario.floor_friction
                                                  : scenario.collision_restitution});
  }
  return p;
}

VehicleStart ParameterLayout::Start(const ParameterBlocks& p, std::size_t vehicle) const {
  const std::vector<double>& b = p[vehicle];
  return {b[kX], b[kY], b[kHeading], b[kDrive]};
}

void ParameterLayout::SetStart(ParameterBlocks* p, std::size_t vehicle,
                               const VehicleStart& start) const {
  std::vector<double>& b = (*p)[vehicle];
  b[kX] = start.x_m;
  b[kY] = start.y_m;
  b[kHeading] = start.heading_rad;
  b[kDrive] = start.drive;
}

double ParameterLayout::Scalar(const ParameterBlocks& p, SceneScalar s) const {
  return p[BlockOf(s)][0];
}

void ParameterLayout::SetScalar(ParameterBlocks* p, SceneScalar s, double value) const {
  (*p)[BlockOf(s)][0] = value;
}

core::Scenario ParameterLayout::Apply(const core::Scenario& base, double const* const* p) const {
  core::Scenario sc = base;
  for (std::size_t v = 0; v < vehicles_; ++v) {
    core::StartState& s = sc.vehicles[v].start;
    s.x_m = p[v][kX];
    s.y_m = p[v][kY];
    s.heading_rad = p[v][kHeading];
    if (cruising_) {
      s.cruising = true;
      sc.vehicles[v].motor.supply_v = std::max(0.1, p[v][kDrive]);
    } else {
      s.cruising = false;
      s.speed_mps = p[v][kDrive];
    }
  }
  for (SceneScalar s : scalars_) {
    const double value = std::clamp(p[BlockOf(s)][0], Lower(s), Upper(s));
    (s == SceneScalar::kFloorFriction ? sc.floor_friction : sc.collision_restitution) = value;
  }
  return sc;
}

std::vector<ParameterLayout::Secant> ParameterLayout::Secants(const ParameterBlocks& at) const {
  std::vector<Secant> columns;
  for (std::size_t v = 0; v < vehicles_; ++v) {
    columns.push_back({v, kX, 5e-4, -1e300, 1e300});
    columns.push_back({v, kY, 5e-4, -1e300, 1e300});
    columns.push_back({v, kHeading, core::RadFromDeg(0.1), -1e300, 1e300});
    columns.push_back({v, kDrive, std::max(1e-3, 0.01 * std::abs(at[v][kDrive])), -1e300, 1e300});
  }
  for (SceneScalar s : scalars_) columns.push_back({BlockOf(s), 0, 0.05, Lower(s), Upper(s)});
  return columns;
}

}  // namespace crashlab::estimation::internal
