#include "pipeline/identify.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "core/error.h"
#include "core/input_file.h"
#include "core/output_dir.h"
#include "core/tracks.h"
#include "pipeline/fit.h"
#include "report/hypothesis_paths.h"

namespace crashlab::pipeline {
namespace {

bool IsTracksCsv(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".csv";
}

// The hypotheses: the standard set, and a student's. A student's named
// controller is the standard one, marked as theirs; a student's `none` or
// `custom` is theirs as written (its PWM or gains given, not fitted).
std::vector<estimation::ControllerHypothesis> Hypotheses(const std::string& path) {
  std::vector<estimation::ControllerHypothesis> set = estimation::StandardHypotheses();
  if (path.empty()) return set;
  const core::ControllerHypothesisFile file = core::LoadControllerHypothesis(path);
  const core::ControllerKind kind = file.controller.kind;
  if (kind != core::ControllerKind::kNone && kind != core::ControllerKind::kCustom) {
    for (auto& h : set) {
      if (h.controller.kind == kind && !h.fit_program) {
        h.student = true;
        h.label = file.name;
      }
    }
    return set;
  }
  set.push_back({file.name, file.controller, false, true});
  return set;
}

// Each track up to the first time it comes within reach of another (their
// half-diagonals and 2 cm): a collision is not in the Braitenberg model.
std::vector<core::VehicleTrack> BeforeContact(const core::TracksFile& tracks,
                                              const core::Scenario& scenario,
                                              std::vector<std::string>* notes) {
  auto spec = [&](const std::string& name) -> const core::VehicleSpec* {
    for (const core::VehicleSpec& v : scenario.vehicles) {
      if (v.name == name) return &v;
    }
    return nullptr;
  };
  std::vector<core::VehicleTrack> out = tracks.vehicles;
  double t_contact = 1e300;
  for (std::size_t a = 0; a < out.size(); ++a) {
    for (std::size_t b = a + 1; b < out.size(); ++b) {
      const core::VehicleSpec *sa = spec(out[a].name), *sb = spec(out[b].name);
      if (sa == nullptr || sb == nullptr) continue;
      const double reach = core::ContactReachM(*sa, *sb, core::kContactMarginM);
      const core::TrackApproach approach = core::ApproachOf(out[a], out[b], reach);
      if (approach.first_within_s) t_contact = std::min(t_contact, *approach.first_within_s);
    }
  }
  if (t_contact > 1e299) return out;
  for (core::VehicleTrack& t : out) {
    std::size_t keep = 0;
    while (keep < t.points.size() && t.points[keep].t_s < t_contact) ++keep;
    t.points.resize(keep);
    if (t.heading_rad.size() > keep) t.heading_rad.resize(keep);
    if (t.heading_is_axis.size() > keep) t.heading_is_axis.resize(keep);
  }
  char text[160];
  std::snprintf(text, sizeof text,
                "the vehicles come within reach of each other at t = %.2f s: each track is "
                "identified up to then (a collision is not in the model)",
                t_contact);
  notes->push_back(text);
  return out;
}

// experiment.svg: the floor with the designed lamp, the start and every
// hypothesis' predicted path (report/hypothesis_paths.h).
std::string ExperimentSvg(const estimation::ExperimentDesign& d) {
  report::HypothesisFigure figure;
  figure.title = "The next run: each hypothesis' predicted path with the lamp placed";
  figure.standalone = true;
  for (const core::Light& l : d.scenario.lights) figure.lamps.push_back({l.x_m, l.y_m});
  if (!d.paths.empty() && !d.paths.front().empty()) {
    figure.start = report::Point{d.paths.front().front()[0], d.paths.front().front()[1]};
  }
  for (std::size_t h = 0; h < d.paths.size(); ++h) {
    report::HypothesisPath path;
    path.label = d.hypotheses[h].label;
    for (const auto& p : d.paths[h]) path.points.push_back({p[0], p[1]});
    figure.paths.push_back(std::move(path));
  }
  return report::HypothesisPathsSvg(figure);
}

}  // namespace

void IdentifyOptions::Check() const {
  if (input.empty()) throw core::InputError("", 0, "input", "required: tracks.csv or footage");
  if (scenario.empty()) throw core::InputError("", 0, "--scenario", "required");
  core::CheckOutputFolder(out);
  fit.Check();
  if (!IsTracksCsv(input)) {
    TrackOptions t = track;
    t.video = input;
    t.vehicles = scenario;
    t.out = out;
    t.Check();
  }
}

IdentifyOutput Identify(const IdentifyOptions& options, const Progress& progress) {
  options.Check();
  // Everything read and checked before any work.
  const core::VehiclesFile world = core::LoadVehiclesFile(options.scenario);
  if (!world.scenario) {
    throw core::InputError(options.scenario, 0, "duration_s",
                           "a vehicles-only file: identification needs a whole scenario (the "
                           "lamps, the floor and the robots' hardware; docs/scenario.md)");
  }
  const core::Scenario& scenario = *world.scenario;
  if (scenario.lights.empty()) {
    throw core::InputError(options.scenario, 0, "lights",
                           "the scenario has no lamps: a Braitenberg robot's program shows only "
                           "in how it answers light (add `lights:` as the footage was staged)");
  }
  const std::vector<estimation::ControllerHypothesis> hypotheses = Hypotheses(options.hypothesis);
  core::OutputDir out(options.out);
  IdentifyOutput output;
  core::TracksFile tracks;
  if (IsTracksCsv(options.input)) {
    const std::string text = core::ReadInputFile(options.input, "tracks file");
    tracks = core::ParseTracksCsv(text, options.input);
    out.Write("tracks.csv", text);  // beside identify.json: the tracks it names the program of
  } else {
    TrackOptions t = options.track;
    t.video = options.input;
    t.vehicles = options.scenario;
    t.out = options.out;
    output.tracked = TrackClip(t, world, out, progress);
    if (output.tracked->result.summary.truncated) {
      throw core::InputError(options.input, 0, "",
                             output.tracked->result.summary.truncation + "; nothing written");
    }
    tracks = output.tracked->tracks;
  }
  CheckTrackRowsForSimulation(tracks, "identify");
  for (const core::VehicleTrack& t : tracks.vehicles) {
    if (std::none_of(scenario.vehicles.begin(), scenario.vehicles.end(),
                     [&](const core::VehicleSpec& v) { return v.name == t.name; })) {
      throw core::InputError(
          tracks.source, t.points.empty() ? 0 : t.points.front().line, "vehicle",
          "track of '" + t.name + "', which " + options.scenario + " does not name");
    }
  }
  std::vector<std::string> notes;
  const std::vector<core::VehicleTrack> before = BeforeContact(tracks, scenario, &notes);
  int done = 0;
  for (const core::VehicleTrack& t : before) {
    if (progress) progress("identify", done, static_cast<int>(before.size()));
    estimation::Identification id =
        estimation::IdentifyController(scenario, t, tracks.source, hypotheses, options.fit);
    id.warnings.insert(id.warnings.begin(), notes.begin(), notes.end());
    for (std::string& w : id.warnings) {
      const std::string placeholder = "--scenario SCENARIO";
      const std::size_t at = w.find(placeholder);
      if (at != std::string::npos)
        w.replace(at, placeholder.size(), "--scenario " + options.scenario);
    }
    output.identifications.push_back(std::move(id));
    ++done;
  }
  if (progress) progress("identify", done, done);
  output.lights = scenario.lights;
  out.Write("identify.json", estimation::IdentifyJson(output.identifications, output.lights));
  out.Commit();
  return output;
}

std::vector<estimation::ControllerHypothesis> ParseHypothesisList(const std::string& list,
                                                                  const std::string& flag) {
  std::vector<estimation::ControllerHypothesis> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, comma - start);
    start = comma + 1;
    if (item.empty()) {
      // "love,,fear", "love," or "": a slip of the keyboard, not a list.
      throw core::InputError("", 0, flag,
                             "an empty item in '" + list +
                                 "': expected hypotheses separated by single commas, "
                                 "love,fear,none:0");
    }
    for (const auto& seen : out) {
      if (seen.label == item) {
        throw core::InputError("", 0, flag, "'" + item + "' given twice: each hypothesis once");
      }
    }
    estimation::ControllerHypothesis h;
    h.label = item;
    const std::size_t colon = item.find(':');
    const std::string name = item.substr(0, colon);
    bool known = false;
    for (auto kind : {core::ControllerKind::kLove, core::ControllerKind::kFear,
                      core::ControllerKind::kAggression, core::ControllerKind::kExplorer,
                      core::ControllerKind::kNone}) {
      if (name == core::ControllerName(kind)) {
        h.controller.kind = kind;
        known = true;
      }
    }
    if (!known) {
      throw core::InputError("", 0, flag,
                             "unknown controller '" + name +
                                 "' (expected love, fear, aggression, explorer or none:PWM)");
    }
    if (h.controller.kind == core::ControllerKind::kNone) {
      char* end = nullptr;
      const std::string pwm = colon == std::string::npos ? "" : item.substr(colon + 1);
      const long value = std::strtol(pwm.c_str(), &end, 10);
      if (pwm.empty() || *end != '\0' || value < 0 || value > 255) {
        throw core::InputError("", 0, flag, "'" + item + "': none takes its PWM, none:0-255");
      }
      h.controller.pwm = static_cast<int>(value);
    } else if (colon != std::string::npos) {
      throw core::InputError("", 0, flag, "'" + item + "': only none takes a value");
    }
    out.push_back(h);
  }
  return out;
}

void ExperimentOptions::Check() const {
  if (scenario.empty()) throw core::InputError("", 0, "--scenario", "required");
  core::CheckOutputFolder(out);
  design.Check();
  if (ParseHypothesisList(hypotheses, "--hypotheses").size() < 2) {
    throw core::InputError("", 0, "--hypotheses", "at least two hypotheses to tell apart");
  }
}

estimation::ExperimentDesign Experiment(const ExperimentOptions& options) {
  options.Check();
  const core::Scenario scenario = core::LoadScenario(options.scenario);
  if (scenario.lights.empty()) {
    throw core::InputError(options.scenario, 0, "lights",
                           "the scenario has no lamps: the experiment places its first lamp");
  }
  if (!options.vehicle.empty() &&
      std::none_of(scenario.vehicles.begin(), scenario.vehicles.end(),
                   [&](const core::VehicleSpec& v) { return v.name == options.vehicle; })) {
    throw core::InputError(options.scenario, 0, "--vehicle",
                           "the scenario has no vehicle '" + options.vehicle + "'");
  }
  core::OutputDir out(options.out);
  const estimation::ExperimentDesign design = estimation::DesignExperiment(
      scenario, options.vehicle, ParseHypothesisList(options.hypotheses, "--hypotheses"),
      options.design);
  // The program left out: the run is to answer it.
  out.Write("scenario.yaml", core::ScenarioToYaml(design.scenario, core::Programs::kLeftOut));
  out.Write("experiment.json", estimation::ExperimentJson(design));
  out.Write("experiment.svg", ExperimentSvg(design));
  out.Commit();
  return design;
}

}  // namespace crashlab::pipeline
