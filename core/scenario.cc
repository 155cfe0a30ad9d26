#include "core/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "core/units.h"
#include "core/yaml_reader.h"

namespace crashlab::core {
namespace {

// The largest custom controller gain [PWM per ADC count] and bias [PWM].
constexpr double kMaxCustomGain = 255.0;
constexpr double kMaxCustomBias = 300000.0;

// Where positions may lie on the floor, and how far a start heading may be
// unwrapped (docs/scenario.md).
constexpr double kMaxPositionM = 1000.0;
constexpr double kMaxHeadingDeg = 3600.0;

struct NamedController {
  const char* name;
  ControllerKind kind;
};
constexpr NamedController kControllers[] = {
    {"love", ControllerKind::kLove},
    {"fear", ControllerKind::kFear},
    {"aggression", ControllerKind::kAggression},
    {"explorer", ControllerKind::kExplorer},
    {"none", ControllerKind::kNone},
    {"custom", ControllerKind::kCustom},
};

// ------------------------------------------------------------------ parsing

MotorSpec ParseMotor(MapReader& r) {
  MotorSpec m;
  m.supply_v = r.Number("supply_v", m.supply_v, InRange(1e-3, 1000.0));
  m.resistance_ohm = r.Number("resistance_ohm", m.resistance_ohm, Positive());
  m.inductance_h = r.Number("inductance_h", m.inductance_h, Positive());
  m.back_emf_v_s_per_rad = r.Number("back_emf_v_s_per_rad", m.back_emf_v_s_per_rad, Positive());
  m.torque_nm_per_a = r.Number("torque_nm_per_a", m.torque_nm_per_a, Positive());
  m.viscous_nm_s_per_rad = r.Number("viscous_nm_s_per_rad", m.viscous_nm_s_per_rad, NonNegative());
  r.Finish();
  return m;
}

WheelSpec ParseWheels(MapReader& r) {
  WheelSpec w;
  w.radius_m = r.Number("radius_m", w.radius_m, Positive());
  w.track_m = r.Number("track_m", w.track_m, Positive());
  w.axle_x_m = r.Number("axle_x_m", w.axle_x_m);
  w.inertia_kg_m2 = r.Number("inertia_kg_m2", w.inertia_kg_m2, Positive());
  w.rolling_resistance = r.Number("rolling_resistance", w.rolling_resistance, InRange(0.0, 1.0));
  r.Finish();
  return w;
}

CasterSpec ParseCaster(MapReader& r) {
  CasterSpec c;
  c.x_m = r.Number("x_m", c.x_m);
  c.rolling_resistance = r.Number("rolling_resistance", c.rolling_resistance, InRange(0.0, 1.0));
  r.Finish();
  return c;
}

SensorSpec ParseSensors(MapReader& r) {
  SensorSpec s;
  s.x_m = r.Number("x_m", s.x_m);
  s.y_m = r.Number("y_m", s.y_m, NonNegative());
  s.z_m = r.Number("z_m", s.z_m, NonNegative());
  s.angle_deg = r.Number("angle_deg", s.angle_deg, InRange(-90.0, 90.0));
  s.response_exponent = r.Number("response_exponent", s.response_exponent, NonNegative());
  s.gain_counts_m2 = r.Number("gain_counts_m2", s.gain_counts_m2, NonNegative());
  s.noise_counts = r.Number("noise_counts", s.noise_counts, NonNegative());
  if (r.Has("calibration")) {
    const YAML::Node list = r.Child("calibration");
    if (!list.IsSequence() || list.size() < 2) {
      r.Fail("calibration", "expected a list of at least two {distance_m, reading} entries");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      MapReader e(list[i], r.file(), r.FieldPath("calibration") + "[" + std::to_string(i) + "]");
      CalibrationPoint p;
      p.distance_m = e.Number("distance_m", std::nullopt, Positive());
      p.reading = e.Number("reading", std::nullopt, InRange(0.0, 1023.0));
      e.Finish();
      if (!s.calibration.empty() && p.distance_m <= s.calibration.back().distance_m) {
        e.Fail("distance_m", "calibration distances must increase strictly");
      }
      s.calibration.push_back(p);
    }
  }
  r.Finish();
  return s;
}

ControllerSpec ParseController(MapReader& v) {
  ControllerSpec c;
  const std::string name = v.String("controller", std::string("love"));
  bool found = false;
  for (const auto& nc : kControllers) {
    if (name == nc.name) {
      c.kind = nc.kind;
      found = true;
    }
  }
  if (!found) {
    v.Fail("controller", "unknown controller '" + name +
                             "' (expected love, fear, aggression, explorer, none or custom)");
  }
  c.rate_hz = v.Number("control_rate_hz", c.rate_hz, Positive());
  if (c.kind == ControllerKind::kNone) {
    if (v.Has("pwm") && v.Child("pwm").IsScalar() && v.Child("pwm").Scalar() == "auto") {
      c.pwm_auto = true;
    } else {
      c.pwm = static_cast<int>(v.Integer("pwm", std::nullopt, 0, 255));
    }
  } else if (v.Has("pwm")) {
    v.Fail("pwm", "pwm applies only to controller: none");
  }
  if (c.kind == ControllerKind::kCustom) {
    const YAML::Node g = v.Child("gains");
    if (!g.IsSequence() || g.size() != 2 || !g[0].IsSequence() || g[0].size() != 2 ||
        !g[1].IsSequence() || g[1].size() != 2) {
      v.Fail("gains",
             "expected a 2x2 matrix [[left_from_left, left_from_right], "
             "[right_from_left, right_from_right]] (PWM per count)");
    }
    const YAML::Node b = v.Child("bias");
    if (!b.IsSequence() || b.size() != 2) v.Fail("bias", "expected [left, right] PWM");
    try {
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) c.gains[i][j] = g[i][j].as<double>();
        c.bias[i] = b[i].as<double>();
      }
    } catch (const YAML::Exception&) {
      v.Fail("gains", "gains and bias must be numbers");
    }
    // A gain past a full PWM range per ADC count, or a bias past what any
    // reading could balance, is no robot's program (and NaN none at all).
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        if (!(std::abs(c.gains[i][j]) <= kMaxCustomGain)) {
          v.Fail("gains",
                 "expected finite gains in [-255, 255] PWM per count, got " + g[i][j].Scalar());
        }
      }
      if (!(std::abs(c.bias[i]) <= kMaxCustomBias)) {
        v.Fail("bias", "expected a finite bias in [-300000, 300000] PWM, got " + b[i].Scalar());
      }
    }
  } else {
    if (v.Has("gains")) v.Fail("gains", "gains apply only to controller: custom");
    if (v.Has("bias")) v.Fail("bias", "bias applies only to controller: custom");
  }
  return c;
}

MarkerSpec ParseMarker(MapReader& r) {
  MarkerSpec m;
  m.aruco_id = static_cast<int>(r.Integer("aruco_id", -1, -1, 49));
  m.color = r.String("color", std::string());
  if (std::any_of(m.color.begin(), m.color.end(),
                  [](unsigned char c) { return c < 0x20 || c == 0x7f; })) {
    r.Fail("color", "a colour name has no line breaks or control characters");
  }
  r.Finish();
  if (m.aruco_id >= 0 && !m.color.empty()) {
    r.Fail("color", "a marker is an ArUco tag or a colour, not both");
  }
  return m;
}

// `body:` of a vehicle. A whole scenario's vehicles are robots; a
// vehicles-only file's are passive: a puck where diameter_m is given, else a
// cart, unless `body` says which (or `robot`: tracked, never simulated).
BodyKind ParseBody(MapReader& v, bool vehicles_only) {
  const std::string body = v.String("body", std::string());
  if (!vehicles_only) {
    if (!body.empty() && body != "robot") {
      v.Fail("body",
             "a whole scenario's vehicles are robots: pucks and carts go in a vehicles-only file "
             "(docs/scenario.md)");
    }
    return BodyKind::kRobot;
  }
  if (body.empty()) return v.Has("diameter_m") ? BodyKind::kPuck : BodyKind::kCart;
  for (BodyKind kind : {BodyKind::kRobot, BodyKind::kPuck, BodyKind::kCart}) {
    if (body == BodyKindName(kind)) return kind;
  }
  v.Fail("body", "expected puck, cart or robot, got '" + body + "'");
}

VehicleSpec ParseVehicle(MapReader& v, bool require_start = true) {
  VehicleSpec spec;
  spec.source_line = v.Line();
  spec.name = v.String("name");
  if (spec.name.empty()) v.Fail("name", "must not be empty");
  for (char ch : spec.name) {
    if (ch == ',' || ch == '"' || ch == '\n' || ch == '\r') {
      v.Fail("name", "must not contain commas, quotes or line breaks (it is a CSV field)");
    }
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
      v.Fail("name", "must not contain control characters (NUL, ESC, tabs: it is printed)");
    }
  }
  if (spec.name.size() > 64) v.Fail("name", "expected at most 64 bytes");
  spec.mass_kg = v.Number("mass_kg", spec.mass_kg, InRange(1e-3, 1e3));
  spec.body = ParseBody(v, /*vehicles_only=*/!require_start);
  if (spec.body == BodyKind::kPuck) {
    if (!v.Has("diameter_m")) v.Fail("diameter_m", "a puck is a disc: give its diameter_m");
    for (const char* field : {"length_m", "width_m"}) {
      if (v.Has(field))
        v.Fail(field, "a puck is a disc: give its diameter_m, not a length and width");
    }
    spec.length_m = spec.width_m = v.Number("diameter_m", std::nullopt, InRange(1e-3, 10.0));
  } else {
    if (v.Has("diameter_m")) v.Fail("diameter_m", "only a puck (a disc) has a diameter");
    spec.length_m = v.Number("length_m", spec.length_m, InRange(1e-3, 10.0));
    spec.width_m = v.Number("width_m", spec.width_m, InRange(1e-3, 10.0));
  }
  spec.height_m = v.Number("height_m", spec.height_m, InRange(1e-3, 10.0));
  if (v.Has("marker")) {
    MapReader r(v.Child("marker"), v.file(), v.FieldPath("marker"));
    spec.marker = ParseMarker(r);
  }
  spec.controller = ParseController(v);
  if (v.Has("motor")) {
    MapReader r(v.Child("motor"), v.file(), v.FieldPath("motor"));
    spec.motor = ParseMotor(r);
  }
  if (v.Has("wheels")) {
    MapReader r(v.Child("wheels"), v.file(), v.FieldPath("wheels"));
    spec.wheels = ParseWheels(r);
  }
  if (v.Has("caster")) {
    MapReader r(v.Child("caster"), v.file(), v.FieldPath("caster"));
    spec.caster = ParseCaster(r);
  }
  if (v.Has("sensors")) {
    MapReader r(v.Child("sensors"), v.file(), v.FieldPath("sensors"));
    spec.sensors = ParseSensors(r);
  }
  if (require_start || v.Has("start")) {
    if (!v.Has("start")) v.Fail("start", "missing required map {x_m, y_m, heading_deg, speed_mps}");
    MapReader r(v.Child("start"), v.file(), v.FieldPath("start"));
    spec.start.x_m = r.Number("x_m", std::nullopt, InRange(-kMaxPositionM, kMaxPositionM));
    spec.start.y_m = r.Number("y_m", std::nullopt, InRange(-kMaxPositionM, kMaxPositionM));
    spec.start.heading_rad =
        r.Number("heading_deg", std::nullopt, InRange(-kMaxHeadingDeg, kMaxHeadingDeg)) *
        kRadPerDeg;
    if (r.Has("speed_mps") && r.Child("speed_mps").IsScalar() &&
        r.Child("speed_mps").Scalar() == "cruise") {
      spec.start.cruising = true;
    } else {
      spec.start.speed_mps = r.Number("speed_mps", 0.0, InRange(-5.0, 5.0));
    }
    r.Finish();
  }
  if (spec.controller.pwm_auto && (spec.start.cruising || !(spec.start.speed_mps > 0.0))) {
    v.Fail("pwm", "pwm: auto holds the start speed: give start.speed_mps > 0 (a number)");
  }
  v.Finish();

  // Geometry the simulator needs; a vehicles-only file (pucks, carts) is
  // never simulated, so its drivetrain defaults need not fit its size.
  if (!require_start) return spec;
  // Geometry that must hold for the model to make sense.
  const double half_l = 0.5 * spec.length_m;
  if (std::abs(spec.wheels.axle_x_m) >= half_l || std::abs(spec.caster.x_m) >= half_l) {
    v.Fail("wheels", "axle_x_m and caster.x_m must lie within the chassis length");
  }
  if (std::abs(spec.wheels.axle_x_m - spec.caster.x_m) < 1e-3 ||
      (spec.wheels.axle_x_m > 0.0) == (spec.caster.x_m > 0.0)) {
    v.Fail("caster", "the caster and the axle must lie on opposite sides of the centre of mass");
  }
  return spec;
}

// Corners of a vehicle's footprint at its start pose, in the world frame.
std::array<std::array<double, 2>, 4> Footprint(const VehicleSpec& v) {
  const double c = std::cos(v.start.heading_rad), s = std::sin(v.start.heading_rad);
  const double hl = 0.5 * v.length_m, hw = 0.5 * v.width_m;
  std::array<std::array<double, 2>, 4> corners;
  const double local[4][2] = {{hl, hw}, {-hl, hw}, {-hl, -hw}, {hl, -hw}};
  for (int i = 0; i < 4; ++i) {
    corners[i] = {v.start.x_m + c * local[i][0] - s * local[i][1],
                  v.start.y_m + s * local[i][0] + c * local[i][1]};
  }
  return corners;
}

// Separating-axis test for two convex quadrilaterals.
bool Overlap(const std::array<std::array<double, 2>, 4>& a,
             const std::array<std::array<double, 2>, 4>& b) {
  for (const auto* poly : {&a, &b}) {
    for (int i = 0; i < 4; ++i) {
      const auto& p = (*poly)[i];
      const auto& q = (*poly)[(i + 1) % 4];
      const double nx = -(q[1] - p[1]), ny = q[0] - p[0];
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& c : a) {
        const double d = nx * c[0] + ny * c[1];
        amin = std::min(amin, d);
        amax = std::max(amax, d);
      }
      for (const auto& c : b) {
        const double d = nx * c[0] + ny * c[1];
        bmin = std::min(bmin, d);
        bmax = std::max(bmax, d);
      }
      if (amax <= bmin || bmax <= amin) return false;
    }
  }
  return true;
}

bool InsideFootprint(const VehicleSpec& v, double x, double y) {
  const double c = std::cos(v.start.heading_rad), s = std::sin(v.start.heading_rad);
  const double dx = x - v.start.x_m, dy = y - v.start.y_m;
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  return std::abs(lx) < 0.5 * v.length_m && std::abs(ly) < 0.5 * v.width_m;
}

// Shortest decimal text that reads back to the same double.
std::string Num(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

// Degrees for a stored angle in radians, chosen so that reading it back
// (deg * kRadPerDeg) gives exactly the same radians: the round trip is lossless.
std::string Degrees(double rad) {
  double deg = rad / kRadPerDeg;
  for (int i = 0; i < 8 && deg * kRadPerDeg != rad; ++i) {
    deg = std::nextafter(deg, deg * kRadPerDeg < rad ? HUGE_VAL : -HUGE_VAL);
  }
  return Num(deg);
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

const char* ControllerName(ControllerKind kind) {
  for (const auto& nc : kControllers) {
    if (nc.kind == kind) return nc.name;
  }
  return "?";
}

const char* BodyKindName(BodyKind kind) {
  switch (kind) {
    case BodyKind::kPuck:
      return "puck";
    case BodyKind::kCart:
      return "cart";
    case BodyKind::kRobot:
      break;
  }
  return "robot";
}

bool VehicleSpec::operator==(const VehicleSpec& o) const {
  return name == o.name && body == o.body && marker == o.marker && mass_kg == o.mass_kg &&
         length_m == o.length_m && width_m == o.width_m && height_m == o.height_m &&
         controller == o.controller && motor == o.motor && wheels == o.wheels &&
         caster == o.caster && sensors == o.sensors && start == o.start;
}

// `floor: {friction, tags: [{id, x_m, y_m, side_m, heading_deg}, ...]}`.
void ParseFloor(MapReader& top, const std::string& source_name, Scenario* sc) {
  MapReader r(top.Child("floor"), source_name, "floor");
  sc->floor_friction = r.Number("friction", sc->floor_friction, InRange(0.0, 2.0));
  const YAML::Node tags = r.Child("tags");
  if (tags.IsDefined() && !tags.IsNull()) {
    if (!tags.IsSequence())
      r.Fail("tags", "expected a list of {id, x_m, y_m, side_m, heading_deg}");
    std::set<int> ids;
    for (std::size_t i = 0; i < tags.size(); ++i) {
      MapReader t(tags[i], source_name, "floor.tags[" + std::to_string(i) + "]");
      FloorTagSpec tag;
      tag.id = static_cast<int>(t.Integer("id", std::nullopt, 0, 49));
      tag.x_m = t.Number("x_m", std::nullopt, InRange(-kMaxPositionM, kMaxPositionM));
      tag.y_m = t.Number("y_m", std::nullopt, InRange(-kMaxPositionM, kMaxPositionM));
      tag.side_m = t.Number("side_m", tag.side_m, InRange(0.01, 2.0));
      tag.heading_deg =
          t.Number("heading_deg", tag.heading_deg, InRange(-kMaxHeadingDeg, kMaxHeadingDeg));
      t.Finish();
      if (!ids.insert(tag.id).second)
        t.Fail("id", "two floor tags with id " + std::to_string(tag.id));
      sc->floor_tags.push_back(tag);
    }
  }
  r.Finish();
}

Scenario ParseScenario(const std::string& yaml_text, const std::string& source_name) {
  const YAML::Node root = ParseYaml(yaml_text, source_name);
  MapReader top(root, source_name, "");
  Scenario sc;
  sc.name = top.String("name", std::string("scenario"));
  sc.duration_s = top.Number("duration_s", std::nullopt, Positive());
  if (sc.duration_s > 3600.0) top.Fail("duration_s", "expected at most 3600 s");
  sc.seed = static_cast<unsigned long long>(top.Integer("seed", 0, 0));
  if (top.Has("physics")) {
    MapReader r(top.Child("physics"), source_name, "physics");
    sc.physics_rate_hz = r.Number("rate_hz", sc.physics_rate_hz, InRange(100.0, 100000.0));
    r.Finish();
  }
  if (top.Has("output")) {
    MapReader r(top.Child("output"), source_name, "output");
    sc.output_rate_hz = r.Number("rate_hz", sc.output_rate_hz, InRange(1e-3, 100000.0));
    r.Finish();
  }
  if (sc.output_rate_hz > sc.physics_rate_hz) {
    top.Fail("output", "output.rate_hz must not exceed physics.rate_hz");
  }
  if (top.Has("floor")) ParseFloor(top, source_name, &sc);
  if (top.Has("collision")) {
    MapReader r(top.Child("collision"), source_name, "collision");
    sc.collision_restitution = r.Number("restitution", sc.collision_restitution, InRange(0.0, 1.0));
    sc.collision_friction = r.Number("friction", sc.collision_friction, InRange(0.0, 2.0));
    r.Finish();
  }
  if (top.Has("walls")) {
    MapReader r(top.Child("walls"), source_name, "walls");
    sc.wall_restitution = r.Number("restitution", sc.wall_restitution, InRange(0.0, 1.0));
    sc.wall_friction = r.Number("friction", sc.wall_friction, InRange(0.0, 2.0));
    const YAML::Node segs = r.Child("segments");
    if (segs.IsDefined() && !segs.IsNull()) {
      if (!segs.IsSequence()) r.Fail("segments", "expected a list of {x1_m, y1_m, x2_m, y2_m}");
      for (std::size_t i = 0; i < segs.size(); ++i) {
        MapReader s(segs[i], source_name, "walls.segments[" + std::to_string(i) + "]");
        WallSegment w;
        const auto on_floor = InRange(-kMaxPositionM, kMaxPositionM);
        w.x1_m = s.Number("x1_m", std::nullopt, on_floor);
        w.y1_m = s.Number("y1_m", std::nullopt, on_floor);
        w.x2_m = s.Number("x2_m", std::nullopt, on_floor);
        w.y2_m = s.Number("y2_m", std::nullopt, on_floor);
        s.Finish();
        if (std::hypot(w.x2_m - w.x1_m, w.y2_m - w.y1_m) < 1e-3) {
          s.Fail("x2_m", "a wall segment must be at least 1 mm long");
        }
        sc.walls.push_back(w);
      }
    }
    r.Finish();
  }
  if (top.Has("lights")) {
    const YAML::Node list = top.Child("lights");
    if (!list.IsSequence()) top.Fail("lights", "expected a list of {x_m, y_m, z_m, intensity}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      MapReader r(list[i], source_name, "lights[" + std::to_string(i) + "]");
      Light l;
      l.x_m = r.Number("x_m", std::nullopt, InRange(-kMaxPositionM, kMaxPositionM));
      l.y_m = r.Number("y_m", std::nullopt, InRange(-kMaxPositionM, kMaxPositionM));
      l.z_m = r.Number("z_m", l.z_m, InRange(0.0, kMaxPositionM));
      l.intensity = r.Number("intensity", l.intensity, NonNegative());
      r.Finish();
      sc.lights.push_back(l);
    }
  }
  if (top.Has("camera")) {
    MapReader r(top.Child("camera"), source_name, "camera");
    CameraSpec c;
    c.width_px = static_cast<int>(r.Integer("width_px", c.width_px, 16, 8192));
    c.height_px = static_cast<int>(r.Integer("height_px", c.height_px, 16, 8192));
    c.fps = r.Number("fps", c.fps, InRange(1.0, 1000.0));
    c.height_m = r.Number("height_m", c.height_m, InRange(0.0, 100.0));
    c.tilt_deg = r.Number("tilt_deg", c.tilt_deg, InRange(0.0, 80.0));
    c.fov_deg = r.Number("fov_deg", c.fov_deg, InRange(5.0, 150.0));
    if (r.Has("distortion")) {
      const YAML::Node d = r.Child("distortion");
      if (!d.IsSequence() || (d.size() != 4 && d.size() != 5)) {
        r.Fail("distortion", "expected OpenCV's [k1, k2, p1, p2] or [k1, k2, p1, p2, k3]");
      }
      for (const auto& k : d) {
        try {
          c.distortion.push_back(k.as<double>());
        } catch (const YAML::Exception&) {
          r.Fail("distortion", "expected numbers");
        }
        if (!std::isfinite(c.distortion.back()) || std::abs(c.distortion.back()) > 100.0) {
          r.Fail("distortion", "expected finite coefficients of magnitude at most 100");
        }
      }
    }
    if (r.Has("look_at")) {
      MapReader l(r.Child("look_at"), source_name, "camera.look_at");
      c.look_at_m = std::array<double, 2>{
          l.Number("x_m", std::nullopt, InRange(-kMaxPositionM, kMaxPositionM)),
          l.Number("y_m", std::nullopt, InRange(-kMaxPositionM, kMaxPositionM))};
      l.Finish();
    }
    r.Finish();
    sc.camera = c;
  }
  {
    const YAML::Node list = top.Child("vehicles");
    if (!list.IsDefined() || !list.IsSequence() || list.size() == 0) {
      top.Fail("vehicles", "expected a list of at least one vehicle");
    }
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      MapReader r(list[i], source_name, "vehicles[" + std::to_string(i) + "]");
      VehicleSpec v = ParseVehicle(r);
      if (!names.insert(v.name).second) r.Fail("name", "duplicate vehicle name '" + v.name + "'");
      sc.vehicles.push_back(std::move(v));
    }
  }
  top.Finish();

  // Cross-field checks.
  for (std::size_t k = 0; k < sc.floor_tags.size(); ++k) {
    for (const VehicleSpec& v : sc.vehicles) {
      if (v.marker.aruco_id == sc.floor_tags[k].id) {
        throw InputError(source_name, NodeLine(root["floor"]["tags"][k]),
                         "floor.tags[" + std::to_string(k) + "].id",
                         "id " + std::to_string(v.marker.aruco_id) + " is the tag of vehicle '" +
                             v.name + "': a floor tag needs an id of its own");
      }
    }
  }
  for (std::size_t i = 0; i < sc.vehicles.size(); ++i) {
    const auto fi = Footprint(sc.vehicles[i]);
    for (std::size_t j = 0; j < i; ++j) {
      if (Overlap(fi, Footprint(sc.vehicles[j]))) {
        throw InputError(source_name, sc.vehicles[i].source_line,
                         "vehicles[" + std::to_string(i) + "].start",
                         "vehicle '" + sc.vehicles[i].name + "' overlaps vehicle '" +
                             sc.vehicles[j].name + "' at the start");
      }
    }
    for (std::size_t k = 0; k < sc.lights.size(); ++k) {
      if (InsideFootprint(sc.vehicles[i], sc.lights[k].x_m, sc.lights[k].y_m) &&
          sc.lights[k].z_m < sc.vehicles[i].height_m) {
        throw InputError(source_name, NodeLine(root["lights"][k]),
                         "lights[" + std::to_string(k) + "]",
                         "light is inside vehicle '" + sc.vehicles[i].name + "' at the start");
      }
    }
  }
  return sc;
}

namespace {

std::string ReadText(const std::string& path, const char* what) {
  return ReadInputFile(path, what);
}

}  // namespace

Scenario LoadScenario(const std::string& path) {
  return ParseScenario(ReadText(path, "scenario file"), path);
}

ControllerHypothesisFile ParseControllerHypothesis(const std::string& text,
                                                   const std::string& source) {
  const YAML::Node root = ParseYaml(text, source);
  MapReader r(root, source, "");
  if (!r.Has("controller")) r.Fail("controller", "required: the hypothesised controller");
  ControllerHypothesisFile h;
  h.controller = ParseController(r);
  h.name = r.String("name", std::string(ControllerName(h.controller.kind)));
  if (h.name.empty() || h.name.size() > 64) r.Fail("name", "expected 1-64 characters");
  for (const char ch : h.name) {
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
      r.Fail("name", "must not contain control characters (NUL, ESC, tabs: it is printed)");
    }
  }
  r.Finish();
  return h;
}

ControllerHypothesisFile LoadControllerHypothesis(const std::string& path) {
  return ParseControllerHypothesis(ReadText(path, "hypothesis file"), path);
}

namespace {

// A vehicles file's text and YAML, and whether it is a whole scenario.
struct VehiclesFileText {
  std::string text;
  YAML::Node root;
  bool whole = false;
};

VehiclesFileText ParseVehiclesText(std::string text, const std::string& path) {
  VehiclesFileText f;
  f.text = std::move(text);
  f.root = ParseYaml(f.text, path);
  f.whole = f.root.IsMap() && f.root["duration_s"];
  return f;
}

}  // namespace

VehiclesFile LoadVehiclesFile(const std::string& path) {
  return ParseVehiclesFile(ReadText(path, "vehicles file"), path);
}

VehiclesFile ParseVehiclesFile(const std::string& text, const std::string& path) {
  const VehiclesFileText f = ParseVehiclesText(text, path);
  VehiclesFile file;
  file.path = path;
  if (f.whole) {
    file.scenario = ParseScenario(f.text, path);
    file.vehicles = file.scenario->vehicles;
    return file;
  }
  const YAML::Node& root = f.root;
  MapReader top(root, path, "");
  top.String("name", std::string());
  const YAML::Node list = top.Child("vehicles");
  if (!list.IsDefined() || !list.IsSequence() || list.size() == 0) {
    top.Fail("vehicles", "expected a list of at least one vehicle");
  }
  if (top.Has("floor")) {
    MapReader floor(top.Child("floor"), path, "floor");
    if (floor.Has("friction") && floor.Child("friction").IsScalar() &&
        floor.Child("friction").Scalar() == "fit") {
      floor.String("friction");
    } else if (floor.Has("friction")) {
      file.floor_friction = floor.Number("friction", std::nullopt, InRange(0.0, 2.0));
    }
    floor.Finish();
  }
  top.Finish();
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    MapReader r(list[i], path, "vehicles[" + std::to_string(i) + "]");
    VehicleSpec v = ParseVehicle(r, /*require_start=*/false);
    if (!names.insert(v.name).second) r.Fail("name", "duplicate vehicle name '" + v.name + "'");
    file.vehicles.push_back(std::move(v));
  }
  return file;
}

Scenario PassiveScenario(const VehiclesFile& file, double duration_s) {
  Scenario sc;
  sc.name = "the passive bodies of " + file.path;
  sc.duration_s = duration_s;
  sc.floor_friction = file.floor_friction.value_or(0.0);
  sc.collision_restitution = 0.5;
  sc.vehicles = file.vehicles;
  for (VehicleSpec& v : sc.vehicles) {
    v.controller = ControllerSpec{};
    v.controller.kind = ControllerKind::kNone;
    v.start = StartState{};
  }
  return sc;
}

std::string ScenarioToYaml(const Scenario& sc, Programs programs) {
  std::ostringstream y;
  y << "# crashlab scenario, every default filled in (docs/scenario.md). Units in the field "
       "names.\n";
  y << "name: " << Quote(sc.name) << "\n";
  y << "duration_s: " << Num(sc.duration_s) << "\n";
  y << "seed: " << sc.seed << "\n";
  y << "physics: {rate_hz: " << Num(sc.physics_rate_hz) << "}\n";
  y << "output: {rate_hz: " << Num(sc.output_rate_hz) << "}\n";
  y << "floor:\n  friction: " << Num(sc.floor_friction) << "\n  tags:";
  if (sc.floor_tags.empty()) y << " []";
  y << "\n";
  for (const FloorTagSpec& t : sc.floor_tags) {
    y << "    - {id: " << t.id << ", x_m: " << Num(t.x_m) << ", y_m: " << Num(t.y_m)
      << ", side_m: " << Num(t.side_m) << ", heading_deg: " << Num(t.heading_deg) << "}\n";
  }
  y << "collision: {restitution: " << Num(sc.collision_restitution)
    << ", friction: " << Num(sc.collision_friction) << "}\n";
  y << "walls:\n  restitution: " << Num(sc.wall_restitution)
    << "\n  friction: " << Num(sc.wall_friction) << "\n  segments:";
  if (sc.walls.empty()) y << " []";
  y << "\n";
  for (const auto& w : sc.walls) {
    y << "    - {x1_m: " << Num(w.x1_m) << ", y1_m: " << Num(w.y1_m) << ", x2_m: " << Num(w.x2_m)
      << ", y2_m: " << Num(w.y2_m) << "}\n";
  }
  y << "lights:";
  if (sc.lights.empty()) y << " []";
  y << "\n";
  for (const auto& l : sc.lights) {
    y << "  - {x_m: " << Num(l.x_m) << ", y_m: " << Num(l.y_m) << ", z_m: " << Num(l.z_m)
      << ", intensity: " << Num(l.intensity) << "}\n";
  }
  if (sc.camera) {
    const CameraSpec& c = *sc.camera;
    y << "camera:\n  width_px: " << c.width_px << "\n  height_px: " << c.height_px
      << "\n  fps: " << Num(c.fps) << "\n  height_m: " << Num(c.height_m)
      << "\n  tilt_deg: " << Num(c.tilt_deg) << "\n  fov_deg: " << Num(c.fov_deg) << "\n";
    if (!c.distortion.empty()) {
      y << "  distortion: [";
      for (std::size_t i = 0; i < c.distortion.size(); ++i) {
        y << (i ? ", " : "") << Num(c.distortion[i]);
      }
      y << "]\n";
    }
    if (c.look_at_m) {
      y << "  look_at: {x_m: " << Num((*c.look_at_m)[0]) << ", y_m: " << Num((*c.look_at_m)[1])
        << "}\n";
    }
  }
  y << "vehicles:\n";
  for (const auto& v : sc.vehicles) {
    y << "  - name: " << Quote(v.name) << "\n";
    if (v.marker.aruco_id >= 0) y << "    marker: {aruco_id: " << v.marker.aruco_id << "}\n";
    if (!v.marker.color.empty()) y << "    marker: {color: " << Quote(v.marker.color) << "}\n";
    if (programs == Programs::kLeftOut) {
      // Its pwm, gains and bias too: they would give the program away.
      y << "    # controller: left out for the class, whose question it is. To render footage of\n"
           "    # this run, write the program here: without one the robot runs the default, "
           "love.\n";
    } else {
      y << "    controller: " << ControllerName(v.controller.kind) << "\n";
      if (v.controller.kind == ControllerKind::kNone) {
        y << "    pwm: "
          << (v.controller.pwm_auto ? std::string("auto") : std::to_string(v.controller.pwm))
          << "\n";
      }
      if (v.controller.kind == ControllerKind::kCustom) {
        const auto& g = v.controller.gains;
        y << "    gains: [[" << Num(g[0][0]) << ", " << Num(g[0][1]) << "], [" << Num(g[1][0])
          << ", " << Num(g[1][1]) << "]]\n";
        y << "    bias: [" << Num(v.controller.bias[0]) << ", " << Num(v.controller.bias[1])
          << "]\n";
      }
    }
    y << "    control_rate_hz: " << Num(v.controller.rate_hz) << "\n";
    y << "    mass_kg: " << Num(v.mass_kg) << "\n";
    y << "    length_m: " << Num(v.length_m) << "\n";
    y << "    width_m: " << Num(v.width_m) << "\n";
    y << "    height_m: " << Num(v.height_m) << "\n";
    const auto& m = v.motor;
    y << "    motor: {supply_v: " << Num(m.supply_v)
      << ", resistance_ohm: " << Num(m.resistance_ohm) << ", inductance_h: " << Num(m.inductance_h)
      << ", back_emf_v_s_per_rad: " << Num(m.back_emf_v_s_per_rad)
      << ", torque_nm_per_a: " << Num(m.torque_nm_per_a)
      << ", viscous_nm_s_per_rad: " << Num(m.viscous_nm_s_per_rad) << "}\n";
    const auto& w = v.wheels;
    y << "    wheels: {radius_m: " << Num(w.radius_m) << ", track_m: " << Num(w.track_m)
      << ", axle_x_m: " << Num(w.axle_x_m) << ", inertia_kg_m2: " << Num(w.inertia_kg_m2)
      << ", rolling_resistance: " << Num(w.rolling_resistance) << "}\n";
    y << "    caster: {x_m: " << Num(v.caster.x_m)
      << ", rolling_resistance: " << Num(v.caster.rolling_resistance) << "}\n";
    const auto& s = v.sensors;
    y << "    sensors:\n      x_m: " << Num(s.x_m) << "\n      y_m: " << Num(s.y_m)
      << "\n      z_m: " << Num(s.z_m) << "\n      angle_deg: " << Num(s.angle_deg)
      << "\n      response_exponent: " << Num(s.response_exponent)
      << "\n      gain_counts_m2: " << Num(s.gain_counts_m2)
      << "\n      noise_counts: " << Num(s.noise_counts) << "\n";
    if (!s.calibration.empty()) {
      y << "      calibration:\n";
      for (const auto& p : s.calibration) {
        y << "        - {distance_m: " << Num(p.distance_m) << ", reading: " << Num(p.reading)
          << "}\n";
      }
    }
    y << "    start: {x_m: " << Num(v.start.x_m) << ", y_m: " << Num(v.start.y_m)
      << ", heading_deg: " << Degrees(v.start.heading_rad)
      << ", speed_mps: " << (v.start.cruising ? std::string("cruise") : Num(v.start.speed_mps))
      << "}\n";
  }
  return y.str();
}

}  // namespace crashlab::core
