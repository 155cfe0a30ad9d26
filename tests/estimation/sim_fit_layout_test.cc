// The simulation fit's parameter layout: every value where its name says.
#include "estimation/sim_fit_layout.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/scenario.h"

namespace crashlab::estimation::internal {
namespace {

core::Scenario TwoVehicles() {
  core::Scenario sc;
  sc.vehicles.resize(2);
  sc.vehicles[0].name = "red";
  sc.vehicles[1].name = "blue";
  sc.floor_friction = 0.7;
  sc.collision_restitution = 0.4;
  return sc;
}

TEST(SimFitLayout, BlocksHoldTheStartsThenTheScalars) {
  const ParameterLayout layout(2, /*cruising=*/false, /*fit_floor_friction=*/true,
                               /*fit_restitution=*/true);
  EXPECT_EQ(layout.BlockCount(), 4u);
  EXPECT_EQ(layout.ParameterCount(), 10u);
  EXPECT_EQ(layout.BlockOf(SceneScalar::kFloorFriction), 2u);
  EXPECT_EQ(layout.BlockOf(SceneScalar::kRestitution), 3u);
  const core::Scenario sc = TwoVehicles();
  ParameterBlocks p = layout.Blocks({{1, 2, 0.5, 0.3}, {-1, -2, 1.5, 0.2}}, sc);
  EXPECT_EQ(layout.Scalar(p, SceneScalar::kFloorFriction), 0.7);
  EXPECT_EQ(layout.Scalar(p, SceneScalar::kRestitution), 0.4);
  EXPECT_EQ(p[1][ParameterLayout::kHeading], 1.5);
  VehicleStart s = layout.Start(p, 1);
  EXPECT_EQ(s.y_m, -2.0);
  s.drive = 0.25;
  layout.SetStart(&p, 1, s);
  EXPECT_EQ(p[1][ParameterLayout::kDrive], 0.25);
  layout.SetScalar(&p, SceneScalar::kRestitution, 1.5);  // beyond its range

  std::vector<const double*> ptrs;
  for (const auto& b : p) ptrs.push_back(b.data());
  const core::Scenario applied = layout.Apply(sc, ptrs.data());
  EXPECT_EQ(applied.vehicles[0].start.x_m, 1.0);
  EXPECT_EQ(applied.vehicles[1].start.heading_rad, 1.5);
  EXPECT_EQ(applied.vehicles[1].start.speed_mps, 0.25);
  EXPECT_FALSE(applied.vehicles[1].start.cruising);
  EXPECT_EQ(applied.floor_friction, 0.7);
  EXPECT_EQ(applied.collision_restitution, 1.0);  // clamped to [0, 1]
}

TEST(SimFitLayout, CruisingDriveIsTheSupplyVoltage) {
  const ParameterLayout layout(2, /*cruising=*/true, false, /*fit_restitution=*/true);
  EXPECT_FALSE(layout.Fits(SceneScalar::kFloorFriction));
  EXPECT_EQ(layout.BlockOf(SceneScalar::kRestitution), 2u);
  const core::Scenario sc = TwoVehicles();
  const ParameterBlocks p = layout.Blocks({{0, 0, 0, 5.5}, {0, 0, 0, 0.01}}, sc);
  std::vector<const double*> ptrs;
  for (const auto& b : p) ptrs.push_back(b.data());
  const core::Scenario applied = layout.Apply(sc, ptrs.data());
  EXPECT_TRUE(applied.vehicles[0].start.cruising);
  EXPECT_EQ(applied.vehicles[0].motor.supply_v, 5.5);
  EXPECT_EQ(applied.vehicles[1].motor.supply_v, 0.1);  // at least 0.1 V
  EXPECT_EQ(applied.vehicles[0].start.speed_mps, sc.vehicles[0].start.speed_mps);

  // Secants: four per vehicle, then the restitution's within its range.
  const std::vector<ParameterLayout::Secant> columns = layout.Secants(p);
  ASSERT_EQ(columns.size(), 9u);
  EXPECT_DOUBLE_EQ(columns[3].step, 0.055);  // 1 % of 5.5 V
  EXPECT_EQ(columns[7].step, 1e-3);          // at least 1e-3
  EXPECT_EQ(columns[8].block, 2u);
  EXPECT_EQ(columns[8].upper, 1.0);
}

}  // namespace
}  // namespace crashlab::estimation::internal
