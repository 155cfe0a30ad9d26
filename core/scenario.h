// The scenario: everything the simulator needs to stage a crash, as plain data.
//
// A scenario is read from YAML (docs/scenario.md documents every field), every
// default is filled in, and it can be written back (`scenario.resolved.yaml`)
// and re-read without loss. Inside the code every quantity is SI (m, s, kg,
// rad); degrees exist only in the file.
//
// World frame: floor plane z = 0, x east, y north, z up. Vehicle frame: x
// forward, y to the left, origin at the chassis centre (= centre of mass).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace crashlab::core {

enum class ControllerKind { kLove, kFear, kAggression, kExplorer, kNone, kCustom };

// "love", "fear", ... ; the names used in scenario files.
const char* ControllerName(ControllerKind kind);

// Permanent-magnet DC gear motor, referred to the wheel shaft (after the gearbox).
// Defaults: a yellow "TT" 1:120 hobby gear motor run from six NiMH cells through
// an L298-class driver (7.2 V less about 1.2 V of driver drop). Gives a no-load
// wheel speed of 14 rad/s (0.45 m/s on a 65 mm wheel) and a stall torque of
// 0.16 N m, so the wheels out-pull the floor's grip (they can spin when pushing).
struct MotorSpec {
  double supply_v = 6.0;                 // motor voltage at PWM 255 [V]
  double resistance_ohm = 8.0;           // armature resistance [ohm]
  double inductance_h = 0.004;           // armature inductance [H]; L/R = 0.5 ms
  double back_emf_v_s_per_rad = 0.43;    // at the wheel shaft [V s/rad]
  double torque_nm_per_a = 0.215;        // at the wheel shaft, gearbox efficiency 0.5 [N m/A]
  double viscous_nm_s_per_rad = 0.0005;  // gearbox viscous friction at the wheel [N m s/rad]

  bool operator==(const MotorSpec&) const = default;
};

// One entry of a students' sensor calibration: on-axis reading at a distance.
struct CalibrationPoint {
  double distance_m = 0.0;
  double reading = 0.0;  // ADC counts, 0-1023
  bool operator==(const CalibrationPoint&) const = default;
};

// The two front light sensors (mirror images about the vehicle's x axis) read
// through the Arduino's 10-bit ADC.
//
// Model: irradiance from a point light of intensity I at distance d is I/d^2
// (inverse square), weighted by the angular response cos(theta)^exponent, where
// theta is the angle between the sensor's axis and the direction to the light
// (zero beyond 90 degrees). reading = gain * sum(irradiance) + Gaussian noise,
// quantised and clamped to 0..1023. With a calibration table, the on-axis
// reading(d) is interpolated from the table instead of gain/d^2.
struct SensorSpec {
  double x_m = 0.085;              // forward of the chassis centre [m]
  double y_m = 0.04;               // left sensor at +y_m, right at -y_m [m]
  double z_m = 0.05;               // height above the floor [m]
  double angle_deg = 30.0;         // axis turned outward from forward [deg]
  double response_exponent = 2.0;  // cos^n angular response [-]
  double gain_counts_m2 = 92.0;    // counts per (intensity unit / m^2); 1.0 saturates at 0.32 m
  double noise_counts = 2.0;       // 1-sigma ADC noise [counts]
  std::vector<CalibrationPoint> calibration;  // optional; distances strictly increasing

  bool operator==(const SensorSpec&) const = default;
};

struct WheelSpec {
  double radius_m = 0.0325;       // 65 mm wheel [m]
  double track_m = 0.13;          // distance between the two wheels' contact points [m]
  double axle_x_m = 0.03;         // axle position forward of the chassis centre [m]
  double inertia_kg_m2 = 2.0e-4;  // wheel plus gearbox and rotor, referred to the wheel [kg m^2]
  double rolling_resistance = 0.015;  // rolling resistance coefficient [-]

  bool operator==(const WheelSpec&) const = default;
};

// A ball caster behind the axle carries the rest of the weight.
struct CasterSpec {
  double x_m = -0.07;                // position forward of the chassis centre [m]
  double rolling_resistance = 0.03;  // [-]

  bool operator==(const CasterSpec&) const = default;
};

struct StartState {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;  // forward axis from +x, counter-clockwise
  double speed_mps = 0.0;    // along the heading at t = 0 (unused when cruising)
  // `speed_mps: cruise` in the file: the robot is already running at the
  // steady speed its motors hold under its program at the start pose (the
  // mean over the sensors' noise, the tyres slipping as cruising needs).
  bool cruising = false;
  bool operator==(const StartState&) const = default;
};

struct ControllerSpec {
  ControllerKind kind = ControllerKind::kLove;
  int pwm = 0;  // kNone only: constant PWM, 0-255
  // kNone only, `pwm: auto` in the file: the PWM is the one whose steady speed
  // is the start speed_mps (solved by sim::ResolveStaging before simulating).
  bool pwm_auto = false;
  std::array<std::array<double, 2>, 2> gains{};  // kCustom only: pwm = gains * sensors + bias
  std::array<double, 2> bias{};                  // kCustom only: [left, right]
  double rate_hz = 200.0;                        // Arduino loop rate [Hz]

  bool operator==(const ControllerSpec&) const = default;
};

// How footage shows the vehicle from above: an ArUco tag (OpenCV's 4x4_50
// dictionary) or a coloured cap. Both unset: unmarked (motion tracking only).
struct MarkerSpec {
  int aruco_id = -1;  // -1: none
  std::string color;  // "red", "blue", ...; empty: none
  bool operator==(const MarkerSpec&) const = default;
};

// What a vehicle is. A robot is driven by its motors and program; a puck (a
// disc: length_m = width_m = its diameter) and a cart (a box) are passive:
// nothing drives them, the floor only slows them (Coulomb friction at the
// floor's coefficient: 0 on an air table, a cart's rolling resistance on a
// track). Passive bodies come from vehicles-only files (docs/scenario.md).
enum class BodyKind { kRobot, kPuck, kCart };
const char* BodyKindName(BodyKind kind);  // "robot", "puck", "cart"

struct VehicleSpec {
  std::string name;
  BodyKind body = BodyKind::kRobot;
  MarkerSpec marker;
  double mass_kg = 0.6;
  double length_m = 0.18;
  double width_m = 0.12;
  double height_m = 0.07;
  ControllerSpec controller;
  MotorSpec motor;
  WheelSpec wheels;
  CasterSpec caster;
  SensorSpec sensors;
  StartState start;
  int source_line = 0;  // line of this vehicle in the scenario file (0: not from a file)

  bool operator==(const VehicleSpec& o) const;  // ignores source_line
  bool passive() const { return body != BodyKind::kRobot; }
};

struct Light {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.05;       // a lamp at sensor height: the other vehicle can shadow it
  double intensity = 1.0;  // relative intensity [-]
  bool operator==(const Light&) const = default;
};

struct WallSegment {
  double x1_m = 0.0, y1_m = 0.0, x2_m = 0.0, y2_m = 0.0;
  bool operator==(const WallSegment&) const = default;
};

// How a staged crash is filmed (crashlab render). The camera looks at
// `look_at` from `height_m` above the floor; tilted by `tilt_deg` it stands
// south of that point and pitches north toward it, as a hand-held phone does.
struct CameraSpec {
  int width_px = 1280;
  int height_px = 720;
  double fps = 30.0;
  double height_m = 0.0;                           // 0: chosen to frame every vehicle's whole path
  double tilt_deg = 0.0;                           // 0: straight down; < 80
  double fov_deg = 70.0;                           // horizontal field of view
  std::vector<double> distortion;                  // OpenCV k1, k2, p1, p2[, k3]; empty: none
  std::optional<std::array<double, 2>> look_at_m;  // unset: the centre of the paths

  bool operator==(const CameraSpec&) const = default;
};

// A printed ArUco tag (OpenCV's 4x4_50) laid flat on the floor, for
// calibrating the camera from the footage itself (`crashlab calibrate
// --floor-tags`; `crashlab render` draws it and writes floor_tags.csv).
struct FloorTagSpec {
  int id = 0;
  double x_m = 0.0, y_m = 0.0;  // centre
  double side_m = 0.15;         // the black square's side
  double heading_deg = 90.0;    // the tag image's "up", from +x (default north)
  bool operator==(const FloorTagSpec&) const = default;
};

struct Scenario {
  std::string name = "scenario";
  double duration_s = 0.0;      // required, > 0
  unsigned long long seed = 0;  // seeds every random stream of the run
  double physics_rate_hz = 1000.0;
  double output_rate_hz = 100.0;         // trajectory.csv rows per second per vehicle
  double floor_friction = 0.8;           // tyre-floor friction coefficient
  std::vector<FloorTagSpec> floor_tags;  // `floor: {tags: [...]}`; drawn by the renderer only
  double collision_restitution = 0.3;    // vehicle-vehicle
  double collision_friction = 0.4;       // vehicle-vehicle
  double wall_restitution = 0.5;
  double wall_friction = 0.3;
  std::vector<WallSegment> walls;
  std::vector<Light> lights;
  std::vector<VehicleSpec> vehicles;
  std::optional<CameraSpec> camera;  // only where the scenario says how it is filmed

  bool operator==(const Scenario&) const = default;
};

// Reads and validates a scenario file. Throws InputError naming the file, line
// and field for an unknown key, a wrong type, a missing field or an
// out-of-range value (including vehicles overlapping at the start and a light
// inside a vehicle).
Scenario LoadScenario(const std::string& path);

// The same from text; `source_name` is used in error messages.
Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name);

// A vehicles file: a whole scenario (it has duration_s), or a vehicles-only
// file (the same `vehicles:` list, where `start` may be left out: footage of
// anything that collides on a plane, pucks or carts, needs names, masses,
// sizes and markers but no start pose).
//
// A vehicles-only file's vehicles are passive bodies: `body: puck` (with
// `diameter_m`; the default where diameter_m is given) or `body: cart` (a box
// of length_m x width_m; the default otherwise). Its optional
// `floor: {friction: F}` fixes the floor's friction coefficient (0: an air
// table); without it the friction is fitted (`friction: fit`).
struct VehiclesFile {
  std::string path;
  std::optional<Scenario> scenario;  // a whole scenario: its lights, floor, robots
  std::vector<VehicleSpec> vehicles;
  std::optional<double> floor_friction;  // vehicles-only: the stated friction; none: fit it
};

// The scenario that simulates a vehicles-only file's passive bodies over
// `duration_s` (their starts left for the fit): no lights, walls or drive; the
// floor's friction as stated (else 0, the fit's starting value), the
// restitution a neutral 0.5 guess.
Scenario PassiveScenario(const VehiclesFile& file, double duration_s);

// Reads and parses a vehicles file once. Throws InputError like LoadScenario.
VehiclesFile LoadVehiclesFile(const std::string& path);
// The same from the file's text; `source` names it in messages.
VehiclesFile ParseVehiclesFile(const std::string& text, const std::string& source);

// A controller hypothesis (crashlab identify --hypothesis): a map with an
// optional `name` (default: the controller's) and a vehicle's controller
// fields in the scenario's syntax (`controller`, and `pwm` or `gains` and
// `bias` where the controller takes them). Throws InputError like
// LoadScenario (an unknown controller name, a missing or stray field).
struct ControllerHypothesisFile {
  std::string name;
  ControllerSpec controller;
};
ControllerHypothesisFile LoadControllerHypothesis(const std::string& path);
ControllerHypothesisFile ParseControllerHypothesis(const std::string& text,
                                                   const std::string& source);

// How ScenarioToYaml writes the vehicles' programs: as they are, or left out
// for a class whose question they are (a comment on each vehicle says so;
// read back, a vehicle without one runs the default, love).
enum class Programs { kWritten, kLeftOut };

// Every field, defaults filled in, as YAML that ParseScenario reads back to an
// equal Scenario (with the programs written).
std::string ScenarioToYaml(const Scenario& scenario, Programs programs = Programs::kWritten);

}  // namespace crashlab::core
