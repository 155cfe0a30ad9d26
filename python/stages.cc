#include "python/stages.h"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <stdlib.h>

#include <filesystem>
#include <utility>

#include "core/error.h"
#include "core/events.h"
#include "core/input_file.h"
#include "core/output_dir.h"
#include "core/scenario.h"
#include "core/trajectory.h"
#include "estimation/identify.h"
#include "estimation/reconstruction.h"
#include "estimation/sim_fit.h"
#include "pipeline/fit.h"
#include "pipeline/identify.h"
#include "pipeline/momentum.h"
#include "pipeline/reconstruct.h"
#include "pipeline/simulate.h"
#include "pipeline/track.h"
#include "python/convert.h"

namespace crashlab::python {
namespace {

namespace fs = std::filesystem;

// A path given as str or os.PathLike.
std::string PathOf(py::handle path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

// The path, or "" for None (a stage's "not given").
std::string PathOr(const OptionalPath& path) { return path ? path->string() : std::string(); }

// Where a stage's files go: `out`, or a temporary folder removed afterwards.
class OutFolder {
 public:
  explicit OutFolder(const OptionalPath& out) {
    if (out) {
      path_ = out->string();
      return;
    }
    std::string pattern = (fs::temp_directory_path() / "crashlab-python-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      throw core::InputError(pattern, 0, "", "cannot make a temporary folder");
    }
    temporary_ = pattern;
    path_ = (temporary_ / "out").string();
  }
  ~OutFolder() {
    std::error_code ignored;
    if (!temporary_.empty()) fs::remove_all(temporary_, ignored);
  }
  OutFolder(const OutFolder&) = delete;
  OutFolder& operator=(const OutFolder&) = delete;

  const std::string& path() const { return path_; }
  // The text of the output file `name`, or none when the stage wrote none.
  std::optional<std::string> Read(const std::string& name) const {
    const fs::path file = fs::path(path_) / name;
    if (!fs::is_regular_file(file)) return std::nullopt;
    return core::ReadInputFile(file.string(), "output file");
  }

 private:
  std::string path_;
  fs::path temporary_;
};

// Progress for a stage run without the GIL: checks for Ctrl-C (raised as
// KeyboardInterrupt, the stage's staged files then removed) and calls the
// user's callable, if any, with (stage, done, total). `callback` outlives
// the stage (the caller holds it).
pipeline::Progress ProgressOf(py::handle callback) {
  return [callback](const std::string& stage, int done, int total) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!callback.is_none()) callback(stage, done, total);
  };
}

// Runs `work` with the GIL released: other Python threads carry on.
template <typename F>
auto WithoutGil(F&& work) {
  py::gil_scoped_release release;
  return work();
}

bool IsDict(py::handle value) { return py::isinstance<py::dict>(value); }

// Runs `work` on an input given as a dict (or columns) named `source`: a
// dict has no lines, so its errors name it and the field only.
template <typename F>
auto OnDict(const std::string& source, F&& work) {
  try {
    return work();
  } catch (const core::InputError& e) {
    if (e.file() != source || e.line() == 0) throw;
    throw core::InputError(source, 0, e.field(), e.message());
  }
}

// A scenario, or a vehicles file, given as a dict: as the JSON text the YAML
// readers take (JSON is YAML's flow style).
std::string TextOfDict(py::handle value, const std::string& source) {
  return ToJson(value, source).dump(1);
}

pipeline::TrackOptions TrackOptionsOf(const TrackArgs& args, const std::string& out) {
  pipeline::TrackOptions options;
  if (!args.video.is_none()) options.video = PathOf(args.video);
  if (!args.vehicles.is_none()) options.vehicles = PathOf(args.vehicles);
  options.camera = PathOr(args.camera);
  options.trk = PathOr(args.trk);
  options.trk_unit = args.trk_unit;
  options.trk_mass_unit = args.trk_mass_unit;
  options.mode = args.mode;
  options.fps = args.fps;
  options.init = args.init;
  options.init_from_trk = args.init_from_trk;
  options.count = args.count;
  options.overlay = args.overlay;
  options.keep_truncated = args.keep_truncated;
  options.out = out;
  return options;
}

void SetFitOptions(const FitArgs& args, pipeline::SimulationFitOptions* options) {
  options->enabled = args.simulation;
  options->when_possible = args.when_possible;
  options->fit_restitution = args.fit_restitution;
  options->fit_friction = args.fit_friction;
  options->start_speed = args.start_speed;
  options->exposure_s = args.exposure_s;
  options->starts = args.starts;
}

py::object ColumnsOrNone(const std::optional<std::string>& csv, const std::string& source) {
  if (!csv) return py::none();
  return ColumnsFromCsv(*csv, source);
}

// The track stage's own part of a result.
void AddTracked(const pipeline::TrackOutput& tracked, const OutFolder& folder, py::dict* result) {
  (*result)["tracks"] = ColumnsOrNone(folder.Read("tracks.csv"), "tracks.csv");
  (*result)["vehicles"] = tracked.names;
  (*result)["mode"] = tracked.mode;
  (*result)["mode_reason"] = tracked.mode_reason;
  (*result)["notes"] = tracked.notes;
  (*result)["tracking_warnings"] = tracked.warnings;
  (*result)["tracking_report"] = tracked.result.summary.BriefReport();
}

// The fit stage's part: reconstruction.json, simulation_fit.json and the
// report the command prints.
void AddFitted(const pipeline::FitOutput& fitted, py::dict* result) {
  (*result)["reconstruction"] = FromJsonText(estimation::ReconstructionJson(fitted.reconstruction));
  (*result)["simulation_fit"] = fitted.simulation
                                    ? FromJsonText(estimation::SimFitJson(*fitted.simulation))
                                    : py::object(py::none());
  (*result)["simulation_skipped"] = fitted.simulation_skipped;
  (*result)["masses"] = fitted.masses;
  (*result)["warnings"] = fitted.reconstruction.warnings;
  std::string report = fitted.reconstruction.BriefReport();
  if (fitted.simulation) report += fitted.simulation->BriefReport();
  (*result)["brief_report"] = report;
}

}  // namespace

py::object LoadScenario(py::handle path) {
  const core::Scenario scenario = core::LoadScenario(PathOf(path));
  return FromYamlText(core::ScenarioToYaml(scenario));
}

py::dict Simulate(py::handle scenario_in, const OptionalPath& out) {
  std::string source = "scenario (a dict)";
  core::Scenario scenario;
  if (IsDict(scenario_in)) {
    const std::string text = TextOfDict(scenario_in, source);
    scenario = OnDict(source, [&] { return core::ParseScenario(text, source); });
  } else {
    source = PathOf(scenario_in);
    scenario = core::LoadScenario(source);
  }
  if (out) core::CheckOutputFolder(out->string());
  const sim::SimResult result = WithoutGil([&] {
    sim::SimResult r = OnDict(source, [&] { return pipeline::SimulateChecked(scenario, source); });
    if (out) {
      core::OutputDir dir(out->string());
      pipeline::WriteSimulation(scenario, r, dir);
      dir.Commit();
    }
    return r;
  });
  std::vector<std::string> names;
  for (const core::VehicleSpec& v : scenario.vehicles) names.push_back(v.name);
  py::dict summary;
  summary["steps"] = result.summary.steps;
  summary["simulated_s"] = result.summary.simulated_s;
  summary["collisions"] = result.summary.collisions;
  summary["wall_contacts"] = result.summary.wall_contacts;
  py::list staging;
  for (const sim::StagingNote& note : result.staging) staging.append(note.text);
  py::dict output;
  output["scenario"] = scenario.name;
  output["vehicles"] = names;
  output["trajectory"] =
      ColumnsFromCsv(core::TrajectoryCsv(names, result.trajectory), "trajectory.csv");
  output["events"] = FromJsonText(core::EventsJson(names, result.collisions, result.wall_contacts));
  output["summary"] = summary;
  output["staging"] = staging;
  return output;
}

py::dict Track(const TrackArgs& args, const OptionalPath& out, py::handle progress) {
  OutFolder folder(out);
  const pipeline::TrackOptions options = TrackOptionsOf(args, folder.path());
  const pipeline::TrackOutput tracked =
      WithoutGil([&] { return pipeline::Track(options, ProgressOf(progress)); });
  py::dict result;
  AddTracked(tracked, folder, &result);
  return result;
}

py::dict Fit(py::handle tracks_in, py::handle vehicles_in, const FitArgs& args,
             const OptionalPath& out, py::handle progress) {
  core::TracksFile tracks;
  if (IsDict(tracks_in)) {
    const std::string source = "tracks (columns)";
    const std::string text = CsvFromColumns(tracks_in, source);
    tracks = OnDict(source, [&] { return core::ParseTracksCsv(text, source); });
  } else {
    tracks = core::LoadTracksCsv(PathOf(tracks_in));
  }
  core::VehiclesFile vehicles;
  if (IsDict(vehicles_in)) {
    const std::string source = "vehicles (a dict)";
    const std::string text = TextOfDict(vehicles_in, source);
    vehicles = OnDict(source, [&] { return core::ParseVehiclesFile(text, source); });
  } else {
    vehicles = core::LoadVehiclesFile(PathOf(vehicles_in));
  }
  pipeline::FitOptions options;
  SetFitOptions(args, &options.simulation);
  options.Check();
  if (out) core::CheckOutputFolder(out->string());
  OutFolder folder(out);
  const pipeline::FitOutput fitted = WithoutGil([&] {
    core::OutputDir dir(folder.path());
    pipeline::FitOutput f =
        pipeline::FitTracks(tracks, vehicles, options, dir, ProgressOf(progress));
    f.removed_stale = dir.Commit({"simulation_fit.json"});
    return f;
  });
  py::dict result;
  AddFitted(fitted, &result);
  return result;
}

py::dict Reconstruct(const TrackArgs& track, const FitArgs& fit, const OptionalPath& out,
                     py::handle progress) {
  OutFolder folder(out);
  pipeline::ReconstructOptions options;
  options.track = TrackOptionsOf(track, folder.path());
  SetFitOptions(fit, &options.fit.simulation);
  const pipeline::ReconstructOutput output =
      WithoutGil([&] { return pipeline::Reconstruct(options, ProgressOf(progress)); });
  py::dict result;
  AddTracked(output.tracked, folder, &result);
  AddFitted(output.fitted, &result);
  return result;
}

py::dict Identify(py::handle input, py::handle scenario, const TrackArgs& track,
                  const OptionalPath& hypothesis, const OptionalPath& out, py::handle progress) {
  OutFolder folder(out);
  pipeline::IdentifyOptions options;
  options.input = PathOf(input);
  options.scenario = PathOf(scenario);
  options.track = TrackOptionsOf(track, folder.path());
  options.hypothesis = PathOr(hypothesis);
  options.out = folder.path();
  const pipeline::IdentifyOutput output =
      WithoutGil([&] { return pipeline::Identify(options, ProgressOf(progress)); });
  py::dict result;
  result["identify"] =
      FromJsonText(estimation::IdentifyJson(output.identifications, output.lights));
  if (output.tracked) {
    AddTracked(*output.tracked, folder, &result);
  } else {
    result["tracks"] = py::none();
  }
  std::string report;
  for (const estimation::Identification& id : output.identifications) report += id.BriefReport();
  result["brief_report"] = report;
  return result;
}

py::dict Momentum(py::handle problem, const std::optional<std::string>& answer,
                  const OptionalPath& out) {
  pipeline::MomentumOptions options;
  options.problem = PathOf(problem);
  options.answer = answer.value_or("");
  options.out = PathOr(out);
  const pipeline::MomentumOutput output = WithoutGil([&] { return pipeline::Momentum(options); });
  py::dict result;
  result["solution"] = FromJsonText(output.json);
  result["words"] = output.words;
  if (output.grade) {
    py::dict grade;
    grade["correct"] = output.grade->correct;
    grade["question"] = output.grade->question;
    grade["answer"] = output.grade->answer;
    grade["key"] = output.grade->key;
    grade["tolerance"] = output.grade->tolerance;
    grade["slip"] = output.grade->slip;
    grade["feedback"] = output.grade->feedback;
    grade["text"] = output.grade->Text();
    result["grade"] = grade;
  } else {
    result["grade"] = py::none();
  }
  return result;
}

}  // namespace crashlab::python
