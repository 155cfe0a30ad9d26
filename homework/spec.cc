// Reading the homework spec and the roster.
#include "homework/spec.h"

#include <cmath>
#include <filesystem>
#include <set>

#include "core/csv.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/units.h"
#include "core/yaml_reader.h"

namespace crashlab::homework {
namespace {

namespace fs = std::filesystem;

bool IsName(const std::string& s, const std::string& extra) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || extra.find(c) != std::string::npos))
      return false;
  }
  return true;
}

std::string Resolve(const std::string& spec, const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute()) return p.string();
  return (fs::path(spec).parent_path() / p).lexically_normal().string();
}

GradingRule ReadRule(const YAML::Node& node, const std::string& file, const std::string& path,
                     const Question& q) {
  core::MapReader r(node, file, path);
  GradingRule rule;
  const double f = FindUnit(q.unit) ? FindUnit(q.unit)->si_per_unit : 1.0;
  if (r.Has("rtol")) rule.rtol = r.Number("rtol", std::nullopt, core::InRange(0.0, 10.0));
  if (r.Has("atol")) rule.atol_si = f * r.Number("atol", std::nullopt, core::InRange(0.0, 1e6));
  if (r.Has("sigfigs")) rule.sigfigs = static_cast<int>(r.Integer("sigfigs", std::nullopt, 1, 15));
  if (r.Has("sigma")) rule.sigma_k = r.Number("sigma", std::nullopt, core::InRange(1e-3, 100.0));
  rule.heading_atol_rad =
      core::RadFromDeg(r.Number("heading_atol_deg", 2.0, core::InRange(0.0, 180.0)));
  if (r.Has("partial")) {
    const YAML::Node bands = r.Child("partial");
    if (!bands.IsSequence()) r.Fail("partial", "expected a list of {within, credit}");
    for (std::size_t i = 0; i < bands.size(); ++i) {
      core::MapReader b(bands[i], file, r.FieldPath("partial") + "[" + std::to_string(i) + "]");
      rule.partial.push_back({b.Number("within"), b.Number("credit")});
      b.Finish();
    }
  }
  r.Finish();
  rule.Check(file, r.Line(), path);
  return rule;
}

Question ReadQuestion(const YAML::Node& node, const std::string& file, const std::string& path,
                      const std::set<std::string>& ids) {
  core::MapReader r(node, file, path);
  Question q;
  q.line = r.Line();
  q.id = r.String("id");
  if (!IsName(q.id, "_-.") || ids.count(q.id))
    r.Fail("id", "expected a unique id of letters, digits, '_', '-' or '.' (at most 64)");
  q.text = r.String("text");
  q.quantity = r.String("quantity");
  std::string why;
  const auto dim = QuantityDimension(q.quantity, &why);
  if (!dim) r.Fail("quantity", why);
  q.dimension = dim->first;
  q.unit = r.String("unit", dim->second);
  const std::optional<Unit> u = FindUnit(q.unit);
  const bool angle_ok = q.dimension == Dimension::kAngle && u && u->dimension == Dimension::kAngle;
  if (q.dimension != Dimension::kText && (!u || (u->dimension != q.dimension && !angle_ok)))
    r.Fail("unit", std::string("expected a unit of ") + DimensionName(q.dimension) + " (such as '" +
                       dim->second + "')");
  q.points = r.Number("points", 1.0, core::InRange(0.0, 1e4));
  if (!r.Has("rule")) r.Fail("rule", "every question needs a rule (rtol, atol, sigfigs or sigma)");
  q.rule = ReadRule(r.Child("rule"), file, r.FieldPath("rule"), q);
  r.Finish();
  return q;
}

void ReadBase(core::MapReader& top, Spec& s) {
  core::MapReader b(top.Child("base"), s.source, "base");
  const int kinds = b.Has("momentum") + b.Has("scenario") + b.Has("clip");
  if (kinds != 1) b.Fail("momentum", "expected exactly one of momentum, scenario, clip");
  if (b.Has("momentum")) {
    s.base = "momentum";
    s.base_file = Resolve(s.source, b.String("momentum"));
  } else if (b.Has("scenario")) {
    s.base = "scenario";
    s.base_file = Resolve(s.source, b.String("scenario"));
    s.footage = b.String("footage", "none");
    if (s.footage != "none" && s.footage != "render") b.Fail("footage", "expected none or render");
  } else {
    s.base = "clip";
    s.clip_video = Resolve(s.source, b.String("clip"));
    s.clip_trk = Resolve(s.source, b.String("trk"));
    s.clip.trk_unit = b.String("trk_unit", "");
    const core::VehiclesFile v = core::LoadVehiclesFile(Resolve(s.source, b.String("vehicles")));
    s.clip.vehicles = v.vehicles;
    const YAML::Node tracks = b.Child("tracks");
    if (!tracks.IsMap()) b.Fail("tracks", "expected a map of vehicle: Tracker track name");
    for (const auto& kv : tracks) {
      const std::string vehicle = kv.first.as<std::string>();
      bool known = false;
      for (const core::VehicleSpec& spec : v.vehicles) known = known || spec.name == vehicle;
      if (!known) b.Fail("tracks", "no vehicle '" + vehicle + "' in the vehicles file");
      if (!kv.second.IsScalar()) b.Fail("tracks", "expected a track name for " + vehicle);
      s.clip.tracks.emplace_back(vehicle, kv.second.as<std::string>());
    }
    if (s.clip.tracks.size() != 2) b.Fail("tracks", "expected the two colliding vehicles");
  }
  b.Finish();
}

}  // namespace

Spec LoadSpec(const std::string& path) {
  Spec s;
  s.source = path;
  const YAML::Node root = core::ParseYaml(core::ReadInputFile(path, "homework spec"), path);
  core::MapReader r(root, path, "");
  s.name = r.String("name");
  if (!IsName(s.name, "_-. "))
    r.Fail("name", "expected letters, digits, ' ', '_', '-', '.' (1-64)");
  s.title = r.String("title", s.name);
  s.seed = static_cast<unsigned long long>(r.Integer("seed", 0, 0, 1ll << 53));
  if (!r.Has("base")) r.Fail("base", "expected base: {momentum|scenario|clip: FILE}");
  ReadBase(r, s);
  if (r.Has("vary")) {
    const YAML::Node v = r.Child("vary");
    if (!v.IsSequence()) r.Fail("vary", "expected a list of {field, min, max, step}");
    for (std::size_t i = 0; i < v.size(); ++i) {
      core::MapReader e(v[i], path, "vary[" + std::to_string(i) + "]");
      Vary x;
      x.line = e.Line();
      x.field = e.String("field");
      x.min = e.Number("min");
      x.max = e.Number("max");
      x.step = e.Number("step", (x.max - x.min) / 100.0);
      if (!(x.max >= x.min)) e.Fail("max", "expected max >= min");
      if (!(x.step > 0.0 || x.max == x.min)) e.Fail("step", "expected a step > 0");
      if (x.step > 0.0 && (x.max - x.min) / x.step > 1e6) e.Fail("step", "more than 1e6 steps");
      if (s.base == "clip") e.Fail("field", "a clip's students all get the same clip: no vary");
      e.Finish();
      s.vary.push_back(x);
    }
  }
  if (!r.Has("questions")) r.Fail("questions", "expected a list of questions");
  const YAML::Node qs = r.Child("questions");
  if (!qs.IsSequence() || qs.size() == 0) r.Fail("questions", "expected a list of questions");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < qs.size(); ++i) {
    s.questions.push_back(ReadQuestion(qs[i], path, "questions[" + std::to_string(i) + "]", ids));
    ids.insert(s.questions.back().id);
  }
  r.Finish();
  return s;
}

std::vector<Student> LoadRoster(const std::string& path) {
  const std::vector<core::CsvRow> rows = core::ParseCsv(
      core::ReadInputFile(path, "roster"), path, {.unguard_formulas = true, .max_rows = 10000});
  if (rows.empty()) throw core::InputError(path, 0, "", "empty roster: expected a header row");
  const int id = core::CsvColumn(rows[0], "student");
  if (id < 0) throw core::InputError(path, rows[0].line, "student", "expected a 'student' column");
  const int name = core::CsvColumn(rows[0], "name"), email = core::CsvColumn(rows[0], "email"),
            section = core::CsvColumn(rows[0], "section");
  std::vector<Student> out;
  std::set<std::string> seen;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const core::CsvRow& row = rows[i];
    if (row.fields.size() != rows[0].fields.size()) {
      throw core::InputError(path, row.line, "",
                             "expected " + std::to_string(rows[0].fields.size()) + " fields, got " +
                                 std::to_string(row.fields.size()));
    }
    Student s;
    s.line = row.line;
    s.id = row.fields[id];
    if (!IsName(s.id, "._-") || s.id[0] == '.') {
      throw core::InputError(path, row.line, "student",
                             "'" + s.id +
                                 "': expected 1-64 letters, digits, '.', '_', '-' (not "
                                 "starting with '.'): it names the student's folder");
    }
    if (!seen.insert(s.id).second)
      throw core::InputError(path, row.line, "student", "'" + s.id + "' is listed twice");
    if (name >= 0) s.name = row.fields[name];
    if (email >= 0) s.email = row.fields[email];
    if (section >= 0) s.section = row.fields[section];
    out.push_back(s);
  }
  if (out.empty()) throw core::InputError(path, 0, "student", "no students in the roster");
  return out;
}

}  // namespace crashlab::homework
