#include "sim/staging.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "sim/simulation.h"
#include "sim_fixtures.h"

namespace crashlab::sim {
namespace {

using testing::Scene;
using testing::Vehicle;

// The speed the simulator settles at with both motors on one PWM, 2 s in.
double SimulatedSteadySpeed(const core::Scenario& sc) {
  const SimResult r = Simulate(sc);
  const core::TrajectorySample& last = r.trajectory.back();
  return std::hypot(last.vx_mps, last.vy_mps);
}

// The closed form (motor torque = rolling resistance, tyres slipping as
// cruising needs) against the simulator itself, across the PWM range: the
// same physics, so to 0.1 % (the simulator's integration and its slip
// regularisation).
TEST(Staging, SteadySpeedMatchesTheSimulator) {
  for (int pwm : {60, 128, 200, 255}) {
    core::Scenario sc = Scene(2.0);
    sc.vehicles.push_back(Vehicle("red", 0, 0, 0, 0.0, core::ControllerKind::kNone, pwm));
    const double held = SteadySpeedAtPwm(sc.vehicles[0], pwm, sc.floor_friction);
    EXPECT_NEAR(SimulatedSteadySpeed(sc), held, 1e-3 * held) << "pwm " << pwm;
  }
}

// The issue's own case: speed 0.4 with pwm 200 reaches 0.336 m/s, silently.
// pwm: auto holds 0.4 m/s to within half a PWM step, and the start speed is
// then no warning.
TEST(Staging, PwmAutoHoldsTheStartSpeed) {
  core::Scenario sc = Scene(2.0);
  core::VehicleSpec v = Vehicle("red", 0, 0, 0, 0.4, core::ControllerKind::kNone, 0);
  v.controller.pwm_auto = true;
  sc.vehicles.push_back(v);
  const double step = SteadySpeedAtPwm(v, 255, sc.floor_friction) / 255.0;
  core::Scenario resolved = sc;
  const std::vector<StagingNote> notes = ResolveStaging(&resolved);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_FALSE(notes[0].warning);
  EXPECT_FALSE(resolved.vehicles[0].controller.pwm_auto);
  EXPECT_NEAR(SimulatedSteadySpeed(sc), 0.4, 0.6 * step);
  EXPECT_NEAR(SimulatedSteadySpeed(resolved), 0.4, 0.6 * step);
}

TEST(Staging, UnsustainableStartSpeedsAreWarned) {
  core::Scenario sc = Scene(1.0);
  sc.vehicles.push_back(Vehicle("slow", 0, 0, 0, 0.4, core::ControllerKind::kNone, 200));
  sc.vehicles.push_back(Vehicle("fast", 0, 1, 0, 0.9, core::ControllerKind::kLove));
  sc.vehicles.push_back(Vehicle("coast", 0, 2, 0, 0.3, core::ControllerKind::kNone, 0));
  sc.vehicles.push_back(Vehicle("ok", 0, 3, 0, 0.336, core::ControllerKind::kNone, 200));
  const std::vector<StagingNote> notes = ResolveStaging(&sc);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_EQ(notes[0].vehicle, "slow");
  EXPECT_TRUE(notes[0].warning);
  EXPECT_NE(notes[0].text.find("slows down"), std::string::npos) << notes[0].text;
  EXPECT_EQ(notes[1].vehicle, "fast");
  EXPECT_NE(notes[1].text.find("faster than its motors hold"), std::string::npos) << notes[1].text;
}

TEST(Staging, PwmAutoInTheFileRoundTripsAndNeedsASpeed) {
  const char* yaml =
      "name: s\nduration_s: 1\nvehicles:\n"
      "  - {name: a, controller: none, pwm: auto, start: {x_m: 0, y_m: 0, heading_deg: 0, "
      "speed_mps: 0.3}}\n";
  const core::Scenario sc = core::ParseScenario(yaml, "s.yaml");
  EXPECT_TRUE(sc.vehicles[0].controller.pwm_auto);
  EXPECT_EQ(core::ParseScenario(core::ScenarioToYaml(sc), "again"), sc);
  for (const char* speed : {"0", "cruise"}) {
    const std::string bad = std::string(
                                "name: s\nduration_s: 1\nvehicles:\n"
                                "  - {name: a, controller: none, pwm: auto, start: {x_m: 0, y_m: "
                                "0, heading_deg: 0, speed_mps: ") +
                            speed + "}}\n";
    try {
      core::ParseScenario(bad, "s.yaml");
      ADD_FAILURE() << "speed " << speed << " accepted";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("pwm"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace crashlab::sim
