// crashlab homework make: every student's variant, pack and key.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "core/csv.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/output_dir.h"
#include "core/random.h"
#include "core/trajectory.h"
#include "core/units.h"
#include "homework/spec.h"
#include "pipeline/homework.h"
#include "pipeline/homework_internal.h"
#include "pipeline/homework_momentum.h"
#include "pipeline/render.h"
#include "pipeline/simulate.h"
#include "video/trk.h"

namespace crashlab::pipeline {
namespace {

using homework::Json;
namespace fs = std::filesystem;

std::string Fmt(double v, int digits = 4) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// One student's assignment.
struct Variant {
  const homework::Student* student = nullptr;
  std::vector<std::pair<std::string, double>> values;  // vary field, value
  homework::Outcome truth;
  std::optional<homework::Outcome> reconstruction;  // crashlab's, with sigmas
  std::string reconstruction_note;
  Json given;                                              // masses, sizes, scale, ...
  std::string given_md;                                    // the same as a Markdown table
  std::vector<std::pair<std::string, std::string>> files;  // pack file name, contents
  std::optional<core::Scenario> render;                    // footage to render into the pack
};

// The variations applied to a problem or a scenario; false for a field the
// problem does not have (or that is unknown in it).
bool ApplyVary(estimation::MomentumProblem& p, const std::string& field, double value) {
  for (estimation::MomentumBody& b : p.bodies) {
    if (field.rfind(b.name + ".", 0) != 0) continue;
    const std::string rest = field.substr(b.name.size() + 1);
    if (rest == "mass_kg") {
      b.mass_kg = value;
      return value > 0.0;
    }
    for (auto [prefix, m] : {std::pair{"before.", &b.before}, std::pair{"after.", &b.after}}) {
      if (rest.rfind(prefix, 0) != 0 || m->kind != estimation::MomentumMotion::Kind::kVelocity)
        continue;
      const std::string f = rest.substr(std::string(prefix).size());
      if (f == "speed_mps" && m->speed_mps && value >= 0.0) {
        m->speed_mps = value;
        return true;
      }
      if (f == "heading_deg" && m->heading_rad) {
        m->heading_rad = core::RadFromDeg(value);
        return true;
      }
    }
  }
  return false;
}

bool ApplyVary(core::Scenario& s, const std::string& field, double value) {
  if (field == "collision.restitution") {
    s.collision_restitution = value;
    return true;
  }
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    const std::string l = "lights[" + std::to_string(i) + "].";
    if (field == l + "x_m") return s.lights[i].x_m = value, true;
    if (field == l + "y_m") return s.lights[i].y_m = value, true;
  }
  for (core::VehicleSpec& v : s.vehicles) {
    if (field.rfind(v.name + ".", 0) != 0) continue;
    const std::string f = field.substr(v.name.size() + 1);
    if (f == "mass_kg") return v.mass_kg = value, true;
    if (f == "pwm") return v.controller.pwm = static_cast<int>(std::lround(value)), true;
    if (f == "start.x_m") return v.start.x_m = value, true;
    if (f == "start.y_m") return v.start.y_m = value, true;
    if (f == "start.heading_deg") return v.start.heading_rad = core::RadFromDeg(value), true;
    if (f == "start.speed_mps") {
      v.start.speed_mps = value;
      v.start.cruising = false;
      return true;
    }
  }
  return false;
}

std::vector<std::pair<std::string, double>> Draw(const homework::Spec& spec,
                                                 const std::string& id) {
  core::Rng rng(homework::VariantSeed(spec.seed, id), core::RandomStream::kHomeworkVariant);
  std::vector<std::pair<std::string, double>> out;
  for (const homework::Vary& v : spec.vary) {
    const long steps = v.step > 0.0 ? std::lround(std::floor((v.max - v.min) / v.step + 1e-9)) : 0;
    const long k = std::min(steps, static_cast<long>(rng.Uniform() * (steps + 1)));
    // Rounded to the step's decimals, so that the page shows what was used.
    const double value = std::round((v.min + k * v.step) * 1e9) / 1e9;
    out.emplace_back(v.field, value);
  }
  return out;
}

std::string MotionText(const estimation::MomentumMotion& m) {
  using K = estimation::MomentumMotion::Kind;
  if (m.kind == K::kJoined) return "moves with " + m.joined + " (they stick)";
  if (m.kind == K::kVelocity && !m.speed_mps && !m.heading_rad) return "to be found";
  const std::string heading =
      m.heading_rad ? Fmt(core::DegFromRad(*m.heading_rad)) + " deg" : std::string("to be found");
  if (m.kind == K::kSlide) {
    return "slides " + Fmt(m.slide_distance_m) + " m (friction " + Fmt(m.friction) +
           ") on heading " + heading;
  }
  const std::string speed =
      m.speed_mps ? Fmt(*m.speed_mps) + " m/s" : std::string("a speed to be found");
  return speed + " on heading " + heading;
}

// Throws InputError naming the vary entry's line when its range leaves what
// a momentum problem file accepts (docs/momentum.md).
void CheckMomentumVaryRange(const std::string& source, const homework::Vary& x) {
  const auto ends_with = [&](const std::string& suffix) {
    return x.field.size() >= suffix.size() &&
           x.field.compare(x.field.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
  std::string range;
  if (ends_with("speed_mps")) {
    lo = 0.0, hi = estimation::kMaxSpeedMps, range = "0 to 1e4 m/s";
  } else if (ends_with("mass_kg")) {
    lo = 0.0, hi = estimation::kMaxMassKg, range = "above 0 and at most 1e6 kg";
  } else if (ends_with("heading_deg")) {
    lo = -estimation::kMaxHeadingDeg, hi = estimation::kMaxHeadingDeg, range = "-360 to 360 deg";
  }
  const bool mass = ends_with("mass_kg");
  if (x.min < lo || (mass && x.min <= 0.0)) {
    throw core::InputError(source, x.line, "min",
                           "'" + x.field + "' varies outside " + range + " (a problem file's)");
  }
  if (x.max > hi) {
    throw core::InputError(source, x.line, "max",
                           "'" + x.field + "' varies outside " + range + " (a problem file's)");
  }
}

void MakeMomentum(const homework::Spec& spec, Variant& v) {
  estimation::MomentumProblem p = estimation::LoadMomentumProblem(spec.base_file);
  for (const auto& [field, value] : v.values) ApplyVary(p, field, value);
  const estimation::MomentumSolution s = estimation::SolveMomentum(p);
  v.truth = MomentumOutcome(s);
  Json bodies = Json::array();
  v.given_md = "| body | mass | before | after |\n|---|---|---|---|\n";
  for (const estimation::MomentumBody& b : p.bodies) {
    bodies.push_back({{"name", b.name},
                      {"mass_kg", b.mass_kg},
                      {"before", MotionText(b.before)},
                      {"after", MotionText(b.after)}});
    v.given_md += "| " + b.name + " | " + Fmt(b.mass_kg) + " kg | " + MotionText(b.before) + " | " +
                  MotionText(b.after) + " |\n";
  }
  v.given = {{"elastic", p.elastic}, {"bodies", bodies}};
  v.given_md += std::string("\nThe collision is ") +
                (p.elastic ? "elastic" : "not said to be elastic") +
                ". Headings are degrees counter-clockwise from +x (east): north is 90 deg.\n";
}

homework::Outcome OutcomeOfEvent(const core::Scenario& sc, const core::ContactEvent& e) {
  homework::Outcome o;
  for (std::size_t i = 0; i < e.vehicles.size(); ++i) {
    const core::VehicleSpec& vs = sc.vehicles[e.vehicles[i]];
    homework::BodyOutcome b;
    b.name = vs.name;
    b.mass_kg = vs.mass_kg;
    b.vx_before = e.before[i].vx_mps;
    b.vy_before = e.before[i].vy_mps;
    b.vx_after = e.after[i].vx_mps;
    b.vy_after = e.after[i].vy_mps;
    b.delta_v = e.delta_v_mps[i];
    b.controller = core::ControllerName(vs.controller.kind);
    o.bodies.push_back(b);
  }
  o.impulse_ns = homework::Valued{e.impulse_ns, std::nullopt};
  o.restitution = homework::Valued{e.restitution, std::nullopt};
  o.energy_lost_j = homework::Valued{e.energy_lost_j, std::nullopt};
  return o;
}

void MakeScenario(const homework::Spec& spec, const core::Scenario& base, Variant& v) {
  core::Scenario sc = base;
  for (const auto& [field, value] : v.values) ApplyVary(sc, field, value);
  // Through the file format again, so that the variant is checked as a file is.
  const std::string label = spec.source + " (variant of " + v.student->id + ")";
  sc = core::ParseScenario(core::ScenarioToYaml(sc), label);
  const sim::SimResult r = SimulateChecked(sc, label);
  if (r.collisions.empty()) {
    throw core::InputError(
        spec.source, 0, "vary",
        "the variant of student " + v.student->id + " has no collision: vary the starts less");
  }
  v.truth = OutcomeOfEvent(sc, r.collisions[0]);
  std::vector<std::string> names;
  for (const core::VehicleSpec& vs : sc.vehicles) names.push_back(vs.name);
  const std::string csv = core::TrajectoryCsv(names, r.trajectory);
  try {
    const core::TracksFile tracks = core::ParseTracksCsv(csv, "trajectory.csv");
    v.reconstruction = hw::OutcomeFromReconstruction(
        estimation::Reconstruct(tracks, sc.vehicles, label), "trajectory.csv");
  } catch (const core::InputError& e) {
    v.reconstruction_note = std::string("no reconstruction: ") + e.what();
  }
  v.files.emplace_back("trajectory.csv", csv);
  if (spec.footage == "render") v.render = sc;
  Json vehicles = Json::array();
  v.given_md = "| vehicle | mass | length | width |\n|---|---|---|---|\n";
  for (const core::VehicleSpec& vs : sc.vehicles) {
    vehicles.push_back({{"name", vs.name},
                        {"mass_kg", vs.mass_kg},
                        {"length_m", vs.length_m},
                        {"width_m", vs.width_m}});
    v.given_md += "| " + vs.name + " | " + Fmt(vs.mass_kg) + " kg | " + Fmt(vs.length_m) + " m | " +
                  Fmt(vs.width_m) + " m |\n";
  }
  v.given = {{"vehicles", vehicles}, {"trajectory", "trajectory.csv"}};
  v.given_md +=
      "\n`trajectory.csv` holds every vehicle's position (x_m, y_m, metres on the floor) at each "
      "time t_s. Headings are degrees counter-clockwise from +x.\n";
}

void MakeClip(const homework::Spec& spec, const homework::Outcome& marks,
              const video::TrkProject& p, const std::string& video_bytes, Variant& v) {
  v.truth = marks;
  v.reconstruction = marks;
  const std::string clip = "clip" + fs::path(spec.clip_video).extension().string();
  v.files.emplace_back(clip, video_bytes);
  Json vehicles = Json::array();
  v.given_md = "| body | mass | size |\n|---|---|---|\n";
  for (const core::VehicleSpec& vs : spec.clip.vehicles) {
    vehicles.push_back({{"name", vs.name}, {"mass_kg", vs.mass_kg}, {"length_m", vs.length_m}});
    v.given_md += "| " + vs.name + " | " + Fmt(vs.mass_kg) + " kg | " + Fmt(vs.length_m) + " m |\n";
  }
  const video::TrkCoords& c = p.coords.front();
  v.given = {{"vehicles", vehicles},
             {"clip", clip},
             {"frame_interval_s", p.delta_t_s},
             {"scale_px_per_m", c.xscale_px_per_unit / p.metres_per_unit}};
  v.given_md += "\nThe footage is `" + clip + "`, one frame every " + Fmt(p.delta_t_s * 1e3) +
                " ms; its scale is " + Fmt(c.xscale_px_per_unit / p.metres_per_unit / 100.0) +
                " pixels per centimetre. You may hand in your own Tracker project (.trk) of it: "
                "crashlab fits your marks.\n";
}

std::string Page(const homework::Spec& spec, const Variant& v) {
  std::string s = "# " + spec.title + "\n\nStudent: **" + v.student->id + "**" +
                  (v.student->name.empty() ? "" : " (" + v.student->name + ")") +
                  "\n\n## Given\n\n" + v.given_md + "\n## Questions\n\n";
  for (std::size_t i = 0; i < spec.questions.size(); ++i) {
    const homework::Question& q = spec.questions[i];
    s += std::to_string(i + 1) + ". `" + q.id + "`: " + q.text;
    if (q.dimension != homework::Dimension::kText)
      s += " [" + (q.unit.empty() ? "-" : q.unit) + "]";
    s += " (" + Fmt(q.points) + " point" + (q.points == 1.0 ? "" : "s") + ")\n";
  }
  s += "\n## How to hand in\n\nFill in `answers.csv` (one row per question; a number in the "
       "question's unit, or with its unit: `0.42 m/s`, `42 cm/s`; a direction as `12.0 m/s at "
       "53 deg`; a word as `love`).\n";
  return s;
}

Json KeyOf(const homework::Spec& spec, const Variant& v, std::string& csv) {
  Json answers = Json::object(), key = Json::object();
  for (const homework::Question& q : spec.questions) {
    std::string why;
    const std::optional<homework::KeyValue> truth = homework::Evaluate(v.truth, q, &why);
    if (!truth)
      throw core::InputError(spec.source, q.line, "quantity", why + " (" + v.student->id + ")");
    homework::KeyValue k = *truth;
    Json entry;
    if (v.reconstruction) {
      if (const auto rec = homework::Evaluate(*v.reconstruction, q, &why)) {
        k.sigma_si = rec->sigma_si;
        k.heading_sigma_rad = rec->heading_sigma_rad;
        if (rec->dimension != homework::Dimension::kText) {
          const homework::Json both = homework::KeyValueJson(*rec);
          entry["reconstruction"] = {{"unit", both.at("unit")},
                                     {"value", both.at("value")},
                                     {"sigma", both.at("sigma")},
                                     {"interval_95", both.at("interval_95")}};
        }
      }
    }
    entry["truth"] = homework::KeyValueJson(k);
    key[q.id] = entry;
    answers[q.id] = homework::KeyAnswerText(k);
    csv += core::CsvLine({v.student->id, q.id, homework::KeyAnswerText(k, homework::kKeyDigits),
                          q.dimension == homework::Dimension::kText ? k.text : Fmt(k.value_si, 10),
                          k.sigma_si ? Fmt(*k.sigma_si, 4) : ""});
  }
  Json variant = Json::object();
  for (const auto& [f, value] : v.values) variant[f] = value;
  Json j = {{"student", v.student->id},
            {"name", v.student->name},
            {"email", v.student->email},
            {"section", v.student->section},
            {"variant", variant},
            {"answers", answers},
            {"key", key}};
  if (!v.reconstruction_note.empty()) j["note"] = v.reconstruction_note;
  return j;
}

}  // namespace

void HomeworkMakeOptions::Check() const {
  if (spec.empty()) throw core::InputError("", 0, "SPEC", "a homework spec file is needed");
  if (roster.empty()) throw core::InputError("", 0, "--roster", "a roster file is needed");
  core::CheckOutputFolder(out);
}

HomeworkMakeOutput HomeworkMake(const HomeworkMakeOptions& options, const Progress& progress) {
  options.Check();
  const homework::Spec spec = homework::LoadSpec(options.spec);
  const std::vector<homework::Student> roster = homework::LoadRoster(options.roster);
  // What every student shares: the base read once.
  std::optional<estimation::MomentumProblem> problem;
  std::optional<core::Scenario> scenario;
  std::optional<homework::Outcome> marks;
  video::TrkProject project;
  std::string video_bytes;
  homework::ClipInfo clip = spec.clip;
  if (spec.base == "momentum") problem = estimation::LoadMomentumProblem(spec.base_file);
  if (spec.base == "scenario") scenario = core::LoadScenario(spec.base_file);
  if (spec.base == "clip") {
    const std::string trk = core::ReadInputFile(spec.clip_trk, "Tracker project");
    marks = hw::OutcomeFromTrk(trk, spec.clip_trk, spec.clip);
    clip.impact_t_s = marks->impact_t_s;
    video::TrkOptions o;
    o.length_unit = spec.clip.trk_unit;
    project = video::ParseTrk(trk, spec.clip_trk, o);
    video_bytes = core::ReadInputFile(spec.clip_video, "clip");
  }
  for (const homework::Vary& x : spec.vary) {
    const bool ok =
        problem ? ApplyVary(*problem, x.field, x.min) : ApplyVary(*scenario, x.field, x.min);
    if (!ok) {
      throw core::InputError(spec.source, x.line, "field",
                             "'" + x.field + "' is no given value of the " + spec.base);
    }
    // A momentum problem's values within what its file may hold (a
    // scenario's variants are read back as files: ParseScenario checks them).
    if (problem) CheckMomentumVaryRange(spec.source, x);
  }
  core::OutputDir out(options.out);
  Json students = Json::array();
  std::string key_csv = "student,question,answer,value_si,sigma_si\n";
  int done = 0;
  for (const homework::Student& st : roster) {
    Variant v;
    v.student = &st;
    v.values = Draw(spec, st.id);
    if (spec.base == "momentum") MakeMomentum(spec, v);
    if (spec.base == "scenario") MakeScenario(spec, *scenario, v);
    if (spec.base == "clip") MakeClip(spec, *marks, project, video_bytes, v);
    // The roster's id is checked to be a plain name (LoadRoster); through the
    // one helper all the same, as every name that becomes a file name.
    const std::string dir = "packs/" + core::SafeFileName(st.id) + "/";
    out.Write(dir + "index.md", Page(spec, v));
    out.Write(dir + "given.json", v.given.dump(2) + "\n");
    std::string template_csv = "student,question,answer\n";
    for (const homework::Question& q : spec.questions)
      template_csv += core::CsvLine({st.id, q.id, ""});
    out.Write(dir + "answers.csv", template_csv);
    for (const auto& [name, bytes] : v.files) out.Write(dir + name, bytes);
    if (v.render) {
      RenderScene(*v.render, video::RenderOptions{}, spec.source, out, dir + "footage/", {});
      // What would give the answers away stays out of the pack.
      for (const char* f : {"truth.csv", "events.json", "scenario.resolved.yaml", "trajectory.csv"})
        fs::remove(out.Path(dir + "footage/" + f));
    }
    students.push_back(KeyOf(spec, v, key_csv));
    if (progress) progress("homework make", ++done, static_cast<int>(roster.size()));
  }
  Json questions = Json::array();
  for (const homework::Question& q : spec.questions) questions.push_back(homework::QuestionJson(q));
  Json key = {{"crashlab_homework_key", 1}, {"homework", spec.name}, {"title", spec.title},
              {"base", spec.base},          {"seed", spec.seed},     {"questions", questions}};
  if (spec.base == "clip") key["clip"] = homework::ClipJson(clip);
  key["students"] = students;
  out.Write("key.json", key.dump(2) + "\n");
  out.Write("key.csv", key_csv);
  out.Commit();
  HomeworkMakeOutput o;
  o.name = spec.name;
  o.base = spec.base;
  o.students = static_cast<int>(roster.size());
  o.questions = static_cast<int>(spec.questions.size());
  o.rendered = spec.footage == "render";
  return o;
}

}  // namespace crashlab::pipeline
