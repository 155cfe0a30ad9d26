// Internal to estimation/ (sim_fit*.cc): the parameters of simulation in the
// loop, by name. Ceres sees them as blocks of doubles (p[block][index]); this
// layout is the one place that knows which block and index hold which
// vehicle's start or which scalar of the scenario, their ranges, names and
// scales.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/scenario.h"

namespace crashlab::estimation::internal {

// A vehicle's start as the fit varies it (at the first observation).
struct VehicleStart {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  // The start speed [m/s] (StartSpeedModel::kFree), or the motors' supply
  // voltage [V] (kCruising: the robot starts at the cruising speed of that
  // supply).
  double drive = 0.0;
};

// The scalars of the scenario that the fit may vary besides the starts.
enum class SceneScalar { kFloorFriction, kRestitution };

// Values of every parameter in Ceres' layout: a block of four per vehicle
// (ParameterLayout::VehicleIndex), then a block of one per fitted scalar.
using ParameterBlocks = std::vector<std::vector<double>>;

// Parameter blocks copied into one buffer, in block order, for Ceres. Ceres
// orders a problem's blocks by their addresses (the solver's default
// elimination ordering, the covariance's columns), and separately allocated
// blocks lie wherever the heap puts them: their order, and the last digits
// of every fitted sigma, varied from run to run.
class ContiguousBlocks {
 public:
  explicit ContiguousBlocks(const ParameterBlocks& blocks);
  const std::vector<double*>& pointers() const { return pointers_; }
  // The values back into `blocks` (of the same shape).
  void CopyTo(ParameterBlocks* blocks) const;

 private:
  std::vector<double> values_;
  std::vector<double*> pointers_;
};

class ParameterLayout {
 public:
  // The order of a vehicle block's values.
  enum VehicleIndex : std::size_t { kX = 0, kY = 1, kHeading = 2, kDrive = 3 };
  static constexpr std::size_t kVehicleBlockSize = 4;

  // `vehicles` starts; the drive is a supply voltage when `cruising`. The
  // fitted scalars follow the vehicles, floor friction before restitution.
  ParameterLayout(std::size_t vehicles, bool cruising, bool fit_floor_friction,
                  bool fit_restitution);

  std::size_t vehicles() const { return vehicles_; }
  bool cruising() const { return cruising_; }
  const std::vector<SceneScalar>& scalars() const { return scalars_; }
  bool Fits(SceneScalar s) const;
  std::size_t BlockOf(SceneScalar s) const;  // of a fitted scalar
  std::size_t BlockCount() const { return vehicles_ + scalars_.size(); }
  std::size_t ParameterCount() const { return kVehicleBlockSize * vehicles_ + scalars_.size(); }

  // "floor friction" / "restitution", as warnings name them; the short name
  // ("friction") where a profile reports a better solution.
  static const char* Name(SceneScalar s);
  static const char* ShortName(SceneScalar s);
  // A scalar's range: [0, 2] for the floor friction, [0, 1] for the
  // restitution.
  static double Lower(SceneScalar s);
  static double Upper(SceneScalar s);
  // The accuracy a user grades a scalar against (95 %): 0.05 for the
  // restitution, 0.1 for the floor friction. A Cramer-Rao bound over half
  // of it makes the scalar weakly determined.
  static double Tolerance(SceneScalar s);

  // The blocks with the given starts and the scenario's own values of the
  // fitted scalars.
  ParameterBlocks Blocks(const std::vector<VehicleStart>& starts,
                         const core::Scenario& scenario) const;
  VehicleStart Start(const ParameterBlocks& p, std::size_t vehicle) const;
  void SetStart(ParameterBlocks* p, std::size_t vehicle, const VehicleStart& start) const;
  double Scalar(const ParameterBlocks& p, SceneScalar s) const;
  void SetScalar(ParameterBlocks* p, SceneScalar s, double value) const;

  // `base` with the parameters in place (`p` as Ceres passes them, p[block]):
  // each start (cruising: with a supply of at least 0.1 V), each fitted scalar
  // clamped to its range.
  core::Scenario Apply(const core::Scenario& base, double const* const* p) const;

  // One column of a secant Jacobian: the parameter (block, index), its step,
  // and the range the step stays in.
  struct Secant {
    std::size_t block, index;
    double step, lower, upper;
  };
  // A column per parameter, in block order, at `at`: 0.5 mm for a position,
  // 0.1 degree for a heading, 1 % of a drive (at least 1e-3), 0.05 of a
  // scalar within its range.
  std::vector<Secant> Secants(const ParameterBlocks& at) const;

 private:
  std::size_t vehicles_;
  bool cruising_;
  std::vector<SceneScalar> scalars_;
};

}  // namespace crashlab::estimation::internal
