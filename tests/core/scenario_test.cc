#include "core/scenario.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "core/error.h"

namespace crashlab::core {
namespace {

const char* kTBone = R"(name: t-bone
duration_s: 4.0
seed: 7
physics: {rate_hz: 1000}
floor: {friction: 0.8}
collision: {restitution: 0.3, friction: 0.4}
lights: [{x_m: 0.0, y_m: 0.6, intensity: 1.0}]
vehicles:
  - name: red
    controller: love
    mass_kg: 0.6
    start: {x_m: -0.8, y_m: 0.0, heading_deg: 0, speed_mps: 0.25}
  - name: blue
    controller: none
    pwm: 200
    start: {x_m: 0.0, y_m: -0.8, heading_deg: 90, speed_mps: 0.2}
)";

// Parses `text` and returns the InputError it must throw.
InputError ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "bad.yaml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", 0, "", "");
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

TEST(Scenario, ParsesTheIssueExample) {
  const Scenario sc = ParseScenario(kTBone, "t-bone.yaml");
  EXPECT_EQ(sc.name, "t-bone");
  EXPECT_EQ(sc.duration_s, 4.0);
  EXPECT_EQ(sc.seed, 7u);
  ASSERT_EQ(sc.vehicles.size(), 2u);
  EXPECT_EQ(sc.vehicles[0].controller.kind, ControllerKind::kLove);
  EXPECT_EQ(sc.vehicles[1].controller.kind, ControllerKind::kNone);
  EXPECT_EQ(sc.vehicles[1].controller.pwm, 200);
  EXPECT_NEAR(sc.vehicles[1].start.heading_rad, M_PI / 2, 1e-15);
  ASSERT_EQ(sc.lights.size(), 1u);
  EXPECT_EQ(sc.lights[0].y_m, 0.6);
}

TEST(Scenario, DefaultsAreAPlausibleRobot) {
  // The paper's robot class: 0.5-0.8 kg, 15-20 cm long, a few tenths of a m/s.
  const VehicleSpec v;
  EXPECT_GE(v.mass_kg, 0.5);
  EXPECT_LE(v.mass_kg, 0.8);
  EXPECT_GE(v.length_m, 0.15);
  EXPECT_LE(v.length_m, 0.20);
  const double top_speed = v.motor.supply_v / v.motor.back_emf_v_s_per_rad * v.wheels.radius_m;
  EXPECT_GT(top_speed, 0.2);
  EXPECT_LT(top_speed, 0.8);
  // The defaults themselves pass validation.
  EXPECT_NO_THROW(ScenarioToYaml(ParseScenario(kTBone, "t-bone.yaml")));
}

TEST(Scenario, ResolvedYamlRoundTripsExactly) {
  const Scenario first = ParseScenario(kTBone, "t-bone.yaml");
  const std::string yaml = ScenarioToYaml(first);
  const Scenario second = ParseScenario(yaml, "resolved.yaml");
  EXPECT_TRUE(first == second);
  EXPECT_EQ(yaml, ScenarioToYaml(second));
}

TEST(Scenario, RoundTripKeepsOptionalParts) {
  std::string text = Replace(kTBone, "    controller: love\n",
                             "    controller: custom\n    gains: [[0.1, -0.2], [0.3, 0.05]]\n"
                             "    bias: [100, 120.5]\n"
                             "    sensors:\n      calibration:\n"
                             "        - {distance_m: 0.05, reading: 900}\n"
                             "        - {distance_m: 0.10, reading: 300}\n");
  text += "walls:\n  restitution: 0.6\n  segments:\n    - {x1_m: -1, y1_m: 1, x2_m: 1, y2_m: 1}\n";
  text +=
      "camera: {fps: 29.97, tilt_deg: 35, distortion: [-0.1, 0.01, 0, 0], look_at: {x_m: 0.1, y_m: "
      "-0.2}}\n";
  const Scenario first = ParseScenario(text, "custom.yaml");
  EXPECT_EQ(first.vehicles[0].controller.gains[0][1], -0.2);
  ASSERT_EQ(first.vehicles[0].sensors.calibration.size(), 2u);
  ASSERT_EQ(first.walls.size(), 1u);
  ASSERT_TRUE(first.camera.has_value());
  EXPECT_EQ(first.camera->tilt_deg, 35.0);
  EXPECT_EQ(first.camera->width_px, 1280);
  ASSERT_EQ(first.camera->distortion.size(), 4u);
  const Scenario second = ParseScenario(ScenarioToYaml(first), "resolved.yaml");
  EXPECT_TRUE(first == second);
}

TEST(Scenario, CruisingStartRoundTrips) {
  const Scenario sc =
      ParseScenario(Replace(kTBone, "speed_mps: 0.25}", "speed_mps: cruise}"), "c.yaml");
  EXPECT_TRUE(sc.vehicles[0].start.cruising);
  EXPECT_FALSE(sc.vehicles[1].start.cruising);
  EXPECT_TRUE(ParseScenario(ScenarioToYaml(sc), "r.yaml") == sc);
}

TEST(Scenario, AwkwardHeadingsRoundTripBitExactly) {
  for (double deg : {0.1, 33.3, -179.99, 1e-7, 123.456789012345}) {
    std::string text =
        Replace(kTBone, "heading_deg: 0,", "heading_deg: " + std::to_string(deg) + ",");
    const Scenario first = ParseScenario(text, "h.yaml");
    const Scenario second = ParseScenario(ScenarioToYaml(first), "resolved.yaml");
    EXPECT_EQ(first.vehicles[0].start.heading_rad, second.vehicles[0].start.heading_rad) << deg;
  }
}

struct BadCase {
  const char* what;
  std::string text;
  int line;
  const char* field;
  const char* says;
};

TEST(Scenario, BadInputNamesFileLineAndField) {
  const BadCase cases[] = {
      {"unknown key", Replace(kTBone, "    mass_kg: 0.6\n", "    mass_kg: 0.6\n    colour: red\n"),
       12, "vehicles[0].colour", "unknown key"},
      {"wrong type", Replace(kTBone, "mass_kg: 0.6", "mass_kg: heavy"), 11, "vehicles[0].mass_kg",
       "expected a number"},
      {"missing field", Replace(kTBone, "duration_s: 4.0\n", ""), 1, "duration_s", "missing"},
      {"negative mass", Replace(kTBone, "mass_kg: 0.6", "mass_kg: -1"), 11, "vehicles[0].mass_kg",
       "[0.001, 1000]"},
      {"zero duration", Replace(kTBone, "duration_s: 4.0", "duration_s: 0"), 2, "duration_s",
       "> 0"},
      {"overlap", Replace(kTBone, "{x_m: 0.0, y_m: -0.8", "{x_m: -0.75, y_m: 0.05"), 13,
       "vehicles[1].start", "overlaps"},
      {"light inside", Replace(kTBone, "{x_m: 0.0, y_m: 0.6,", "{x_m: -0.78, y_m: 0.01,"), 7,
       "lights[0]", "inside vehicle"},
      {"pwm out of range", Replace(kTBone, "pwm: 200", "pwm: 300"), 15, "vehicles[1].pwm",
       "[0, 255]"},
      {"unknown controller", Replace(kTBone, "controller: love", "controller: hate"), 10,
       "vehicles[0].controller", "unknown controller"},
      {"not yaml", "name: [unclosed\n", 2, "", "not valid YAML"},
      // Found by scenario_fuzzer: a colour folded over blank lines did not
      // round-trip through scenario.resolved.yaml.
      {"colour with a line break",
       Replace(kTBone, "    mass_kg: 0.6\n",
               "    mass_kg: 0.6\n    marker: {color: \"b\\nlue\"}\n"),
       12, "vehicles[0].marker.color", "line breaks"},
  };
  for (const BadCase& c : cases) {
    const InputError e = ErrorOf(c.text);
    EXPECT_EQ(e.file(), "bad.yaml") << c.what;
    EXPECT_EQ(e.line(), c.line) << c.what << ": " << e.what();
    EXPECT_EQ(e.field(), c.field) << c.what << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << c.what << ": " << e.what();
  }
}

TEST(Scenario, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadScenario("/nonexistent/scenario.yaml"), InputError);
}

}  // namespace
}  // namespace crashlab::core

namespace crashlab::core {
namespace {

TEST(Vehicles, LoadsAVehiclesOnlyFileWithoutStartPoses) {
  const std::string path = ::testing::TempDir() + "/pucks.yaml";
  {
    std::ofstream f(path);
    // Puck-sized: the robot's drivetrain defaults do not fit, and need not.
    f << "vehicles:\n  - {name: blue, mass_kg: 0.05, length_m: 0.1, marker: {color: blue}}\n"
         "  - {name: red, mass_kg: 0.05, length_m: 0.1, marker: {color: red}}\n";
  }
  const std::vector<VehicleSpec> v = LoadVehiclesFile(path).vehicles;
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].name, "blue");
  EXPECT_EQ(v[0].marker.color, "blue");
  EXPECT_EQ(v[1].mass_kg, 0.05);
}

TEST(Vehicles, LoadsTheVehiclesOfAScenario) {
  const std::vector<VehicleSpec> v = LoadVehiclesFile("datasets/scenarios/t-bone.yaml").vehicles;
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].name, "red");
}

TEST(Vehicles, MarkerRoundTripsAndRejectsBoth) {
  std::string text = kTBone;
  text.replace(text.find("    controller: love\n"), 21,
               "    marker: {aruco_id: 3}\n    controller: love\n");
  const Scenario sc = ParseScenario(text, "m.yaml");
  EXPECT_EQ(sc.vehicles[0].marker.aruco_id, 3);
  EXPECT_TRUE(ParseScenario(ScenarioToYaml(sc), "r.yaml") == sc);
  text.replace(text.find("{aruco_id: 3}"), 13, "{aruco_id: 3, color: red}");
  EXPECT_THROW(ParseScenario(text, "m.yaml"), InputError);
}

}  // namespace
}  // namespace crashlab::core

namespace crashlab::core {
namespace {

VehiclesFile VehiclesOf(const std::string& text) { return ParseVehiclesFile(text, "v.yaml"); }

InputError VehiclesErrorOf(const std::string& text) {
  try {
    VehiclesOf(text);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError("", 0, "", "");
}

TEST(Vehicles, AVehiclesOnlyFileDescribesPassiveBodies) {
  const VehiclesFile f = VehiclesOf(
      "vehicles:\n  - {name: a, diameter_m: 0.19}\n  - {name: b, body: cart, length_m: 0.2}\n"
      "  - {name: c, body: puck, diameter_m: 0.1}\n  - {name: d, body: robot}\n");
  ASSERT_EQ(f.vehicles.size(), 4u);
  EXPECT_EQ(f.vehicles[0].body, BodyKind::kPuck);  // a diameter: a disc
  EXPECT_EQ(f.vehicles[0].length_m, 0.19);
  EXPECT_EQ(f.vehicles[0].width_m, 0.19);
  EXPECT_EQ(f.vehicles[1].body, BodyKind::kCart);
  EXPECT_EQ(f.vehicles[2].body, BodyKind::kPuck);
  EXPECT_EQ(f.vehicles[3].body, BodyKind::kRobot);
  EXPECT_FALSE(f.floor_friction);  // fitted
  EXPECT_EQ(VehiclesOf("vehicles: [{name: a}]").vehicles[0].body, BodyKind::kCart);
  EXPECT_EQ(*VehiclesOf("floor: {friction: 0}\nvehicles: [{name: a}]").floor_friction, 0.0);
  EXPECT_FALSE(VehiclesOf("floor: {friction: fit}\nvehicles: [{name: a}]").floor_friction);

  const Scenario sc = PassiveScenario(f, 2.0);
  EXPECT_EQ(sc.duration_s, 2.0);
  EXPECT_EQ(sc.floor_friction, 0.0);
  EXPECT_TRUE(sc.lights.empty());
  EXPECT_EQ(sc.vehicles[0].controller.kind, ControllerKind::kNone);
}

TEST(Vehicles, BadPassiveBodiesNameTheField) {
  struct Case {
    const char* text;
    const char* field;
    const char* says;
  };
  const Case cases[] = {
      {"vehicles:\n  - {name: a, body: puck}\n", "vehicles[0].diameter_m", "give its diameter_m"},
      {"vehicles:\n  - {name: a, body: puck, diameter_m: 0.1, length_m: 0.1}\n",
       "vehicles[0].length_m", "a puck is a disc"},
      {"vehicles:\n  - {name: a, body: cart, diameter_m: 0.1}\n", "vehicles[0].diameter_m",
       "only a puck"},
      {"vehicles:\n  - {name: a, body: boat}\n", "vehicles[0].body",
       "expected puck, cart or robot"},
      {"vehicles:\n  - {name: a, diameter_m: -0.1}\n", "vehicles[0].diameter_m", ""},
      {"floor: {friction: -0.1}\nvehicles: [{name: a}]\n", "floor.friction", ""},
      {"floor: {friction: fast}\nvehicles: [{name: a}]\n", "floor.friction", ""},
      {"floor: {tilt: 3}\nvehicles: [{name: a}]\n", "floor.tilt", ""},
  };
  for (const Case& c : cases) {
    const InputError e = VehiclesErrorOf(c.text);
    EXPECT_EQ(e.field(), c.field) << c.text << e.what();
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), "v.yaml");
    EXPECT_GT(e.line(), 0) << c.text;
  }
  // A whole scenario's vehicles are robots.
  const std::string whole =
      "duration_s: 1\nvehicles:\n  - {name: a, body: puck, start: {x_m: 0, y_m: 0, heading_deg: "
      "0}}\n";
  try {
    ParseScenario(whole, "s.yaml");
    ADD_FAILURE() << "a puck in a whole scenario was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "vehicles[0].body");
    EXPECT_NE(std::string(e.what()).find("vehicles-only file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace crashlab::core
