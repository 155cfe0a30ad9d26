// Reading momentum problem files (docs/momentum.md).
#include <algorithm>
#include <functional>

#include "core/error.h"
#include "core/input_file.h"
#include "core/yaml_reader.h"
#include "estimation/momentum.h"
#include "estimation/momentum_model.h"

namespace crashlab::estimation {
namespace {

using core::InputError;
using core::MapReader;
using core::ParseYaml;
using internal::kDegPerRad;

// A check for MapReader::Number: `lo` <= v (< v when `lo_open`) and v <= `hi`,
// else what is `expected`.
std::function<std::string(double)> Within(double lo, bool lo_open, double hi,
                                          const std::string& expected) {
  return [=](double v) {
    const bool ok = (lo_open ? v > lo : v >= lo) && v <= hi;
    return ok ? std::string() : expected;
  };
}

// A number, or the word `unknown`.
std::optional<double> NumberOrUnknown(MapReader& r, const std::string& key,
                                      const std::function<std::string(double)>& check = {}) {
  if (!r.Has(key)) r.Fail(key, "missing: give a number or 'unknown'");
  const YAML::Node child = r.Child(key);
  if (child.IsScalar()) {
    if (child.Scalar() == "unknown") return std::nullopt;
    try {
      (void)child.as<double>();
    } catch (const YAML::Exception&) {
      r.Fail(key, "expected a number or 'unknown', got '" + child.Scalar() + "'");
    }
  }
  return r.Number(key, std::nullopt, check);
}

// A 1-sigma for `value_key`, at most `max` (`unit`); only allowed when that
// value is given.
double Sigma(MapReader& r, const std::string& key, bool value_given, const std::string& value_key,
             double max, const std::string& unit) {
  const double sigma = r.Number(key, 0.0, Within(0.0, false, max, "a sigma from 0 to " + unit));
  if (sigma > 0.0 && !value_given) {
    r.Fail(key, "a sigma needs a given " + value_key + ", not 'unknown'");
  }
  return sigma;
}

// Notes the significant figures of `key`'s number, as written, in `figures`.
void NoteFigures(MapReader& r, const std::string& key, std::vector<int>* figures) {
  if (!r.Has(key)) return;
  const YAML::Node child = r.Child(key);
  if (child.IsScalar()) figures->push_back(SignificantFigures(child.Scalar()));
}

MomentumMotion ParseMotion(MapReader& m, bool after, std::vector<int>* figures) {
  MomentumMotion motion;
  motion.line = m.Line();
  if (m.Has("joined")) {
    motion.kind = MomentumMotion::Kind::kJoined;
    motion.joined = m.String("joined");
    motion.line = m.LineOf("joined");
    m.Finish();
    return motion;
  }
  const bool slide = m.Has("slide");
  if (slide && !after) m.Fail("slide", "a slide is only allowed in 'after'");
  if (slide) {
    motion.kind = MomentumMotion::Kind::kSlide;
    MapReader s(m.Child("slide"), m.file(), m.FieldPath("slide"));
    const auto distance = Within(0.0, false, kMaxSlideDistanceM, "a distance from 0 to 1e4 m");
    const auto speed = Within(0.0, false, kMaxSpeedMps, "a speed from 0 to 1e4 m/s");
    for (const char* key : {"distance_m", "friction", "end_speed_mps"}) {
      NoteFigures(s, key, figures);
    }
    motion.slide_distance_m = s.Number("distance_m", std::nullopt, distance);
    motion.slide_distance_sigma_m = s.Number("distance_sigma_m", 0.0, distance);
    motion.friction = s.Number("friction", std::nullopt,
                               Within(0.0, true, kMaxFriction, "a friction > 0 and at most 10"));
    motion.friction_sigma =
        s.Number("friction_sigma", 0.0, Within(0.0, false, kMaxFriction, "a sigma from 0 to 10"));
    motion.end_speed_mps = s.Number("end_speed_mps", 0.0, speed);
    motion.end_speed_sigma_mps = s.Number("end_speed_sigma_mps", 0.0, speed);
    s.Finish();
    if (m.Has("speed_mps")) m.Fail("speed_mps", "a slide gives the speed: remove speed_mps");
    if (m.Has("speed_sigma_mps")) m.Fail("speed_sigma_mps", "a slide gives the speed");
  } else {
    const auto speed = NumberOrUnknown(m, "speed_mps", [](double v) {
      if (v < 0.0) return std::string("a speed >= 0 (turn the heading instead)");
      return v <= kMaxSpeedMps ? std::string() : std::string("a speed of at most 1e4 m/s");
    });
    motion.speed_mps = speed;
    if (speed) NoteFigures(m, "speed_mps", figures);
    motion.speed_sigma_mps =
        Sigma(m, "speed_sigma_mps", speed.has_value(), "speed_mps", kMaxSpeedMps, "1e4 m/s");
  }
  const bool at_rest = motion.kind == MomentumMotion::Kind::kVelocity && motion.speed_mps &&
                       *motion.speed_mps == 0.0 && motion.speed_sigma_mps == 0.0;
  if (at_rest && !m.Has("heading_deg")) {
    motion.heading_rad = 0.0;  // a body at rest has no heading to give
  } else {
    const auto heading_deg = NumberOrUnknown(
        m, "heading_deg",
        Within(-kMaxHeadingDeg, false, kMaxHeadingDeg, "a heading from -360 to 360 deg"));
    if (heading_deg) motion.heading_rad = *heading_deg / kDegPerRad;
    motion.heading_sigma_rad = Sigma(m, "heading_sigma_deg", heading_deg.has_value(), "heading_deg",
                                     0.5 * kMaxHeadingDeg, "180 deg") /
                               kDegPerRad;
  }
  m.Finish();
  return motion;
}

}  // namespace

MomentumProblem ParseMomentumProblem(const std::string& yaml_text, const std::string& source_name) {
  std::vector<int> figures;  // of the given numbers, as written
  const YAML::Node root = ParseYaml(yaml_text, source_name);
  MapReader top(root, source_name, "");
  MomentumProblem problem;
  problem.source = source_name;
  if (top.Has("elastic")) {
    try {
      problem.elastic = top.Child("elastic").as<bool>();
    } catch (const YAML::Exception&) {
      top.Fail("elastic", "expected true or false");
    }
  }
  if (!top.Has("bodies")) top.Fail("bodies", "missing required list of bodies");
  const YAML::Node list = top.Child("bodies");
  problem.bodies_line = top.LineOf("bodies");
  if (!list.IsSequence()) top.Fail("bodies", "expected a list of bodies (- name: ...)");
  if (list.size() < 2) top.Fail("bodies", "expected at least two bodies");
  for (std::size_t i = 0; i < list.size(); ++i) {
    MapReader b(list[i], source_name, "bodies[" + std::to_string(i) + "]");
    MomentumBody body;
    body.line = b.Line();
    body.name = b.String("name");
    if (body.name.empty()) b.Fail("name", "expected a non-empty name");
    for (const auto& other : problem.bodies) {
      if (other.name == body.name) b.Fail("name", "duplicate body name '" + body.name + "'");
    }
    NoteFigures(b, "mass_kg", &figures);
    body.mass_kg = b.Number("mass_kg", std::nullopt,
                            Within(0.0, true, kMaxMassKg, "a mass > 0 and at most 1e6 kg"));
    body.mass_sigma_kg =
        b.Number("mass_sigma_kg", 0.0, Within(0.0, false, kMaxMassKg, "a sigma from 0 to 1e6 kg"));
    for (const bool after : {false, true}) {
      const std::string key = after ? "after" : "before";
      if (!b.Has(key)) b.Fail(key, "missing required map (speed_mps, heading_deg, ...)");
      MapReader m(b.Child(key), source_name, b.FieldPath(key));
      (after ? body.after : body.before) = ParseMotion(m, after, &figures);
    }
    b.Finish();
    problem.bodies.push_back(std::move(body));
  }
  // Joins name existing bodies and end at a body that moves by itself.
  for (std::size_t i = 0; i < problem.bodies.size(); ++i) {
    for (const bool after : {false, true}) {
      const std::string field =
          "bodies[" + std::to_string(i) + "]." + (after ? "after" : "before") + ".joined";
      std::size_t current = i;
      for (std::size_t steps = 0;; ++steps) {
        const MomentumMotion& m =
            after ? problem.bodies[current].after : problem.bodies[current].before;
        if (m.kind != MomentumMotion::Kind::kJoined) break;
        const auto it = std::find_if(problem.bodies.begin(), problem.bodies.end(),
                                     [&](const MomentumBody& b) { return b.name == m.joined; });
        const int line = after ? problem.bodies[i].after.line : problem.bodies[i].before.line;
        if (it == problem.bodies.end()) {
          std::string names;
          for (const auto& b : problem.bodies) names += (names.empty() ? "" : ", ") + b.name;
          throw InputError(source_name, line, field,
                           "no body named '" + m.joined + "' (bodies: " + names + ")");
        }
        const std::size_t next = static_cast<std::size_t>(it - problem.bodies.begin());
        if (next == current)
          throw InputError(source_name, line, field, "a body cannot join itself");
        if (steps > problem.bodies.size()) {
          throw InputError(source_name, line, field,
                           "joins go round in a circle: one body of the group must give its "
                           "speed_mps and heading_deg");
        }
        current = next;
      }
    }
  }
  top.Finish();
  int fewest = 0;
  for (int f : figures) {
    if (f > 0 && (fewest == 0 || f < fewest)) fewest = f;
  }
  problem.significant_figures = fewest == 0 ? 3 : std::clamp(fewest, 2, 6);
  return problem;
}

int SignificantFigures(const std::string& number_text) {
  std::string t = number_text;
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) t.erase(0, 1);
  const std::size_t e = t.find_first_of("eE");
  if (e != std::string::npos) t.resize(e);
  const bool has_point = t.find('.') != std::string::npos;
  std::string digits;
  for (char c : t) {
    if (c == '.') continue;
    if (c < '0' || c > '9') return 0;
    digits += c;
  }
  digits.erase(0, digits.find_first_not_of('0'));
  if (digits.empty()) return 0;                      // zero: exact
  if (!has_point && digits.back() == '0') return 0;  // "1200": ambiguous
  return static_cast<int>(digits.size());
}

MomentumProblem LoadMomentumProblem(const std::string& path) {
  return ParseMomentumProblem(core::ReadInputFile(path, "problem file"), path);
}

}  // namespace crashlab::estimation
