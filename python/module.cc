// The crashlab Python module (docs/python.md): the stages of pipeline/ for
// notebooks. Inputs are paths (str or os.PathLike) or plain objects (a
// scenario or vehicles file as a dict, tracks as a dict of columns); results
// are dicts named as the files the stage writes (python/stages.h). Bad input
// raises crashlab.InputError (a ValueError) with the file, line and field of
// core::InputError.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <exception>

#include "core/error.h"
#include "python/stages.h"

namespace py = pybind11;
using namespace pybind11::literals;
namespace cp = crashlab::python;

namespace {

// crashlab.InputError: made once, kept for the life of the process (a
// module's exception class is never freed).
PyObject* g_input_error = nullptr;

void MakeInputError(py::module_& m) {
  g_input_error = PyErr_NewExceptionWithDoc(
      "crashlab.InputError",
      "Bad input: a file, a value or an option crashlab cannot use. Attributes: file (the file "
      "at fault, or '' for an option or a value), line (1-based; 0: the file as a whole), "
      "field (the option or the dotted path of the field, 'vehicles[1].start.x_m'; may be '') "
      "and message (what was expected). str() of it is what the command line prints.",
      PyExc_ValueError, nullptr);
  m.add_object("InputError", py::handle(g_input_error));
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const crashlab::core::InputError& e) {
      py::object error = py::reinterpret_borrow<py::object>(g_input_error)(e.what());
      error.attr("file") = e.file();
      error.attr("line") = e.line();
      error.attr("field") = e.field();
      error.attr("message") = e.message();
      PyErr_SetObject(g_input_error, error.ptr());
    }
  });
}

cp::TrackArgs TrackArgsOf(py::object video, py::object vehicles, cp::OptionalPath camera,
                          cp::OptionalPath trk, std::string trk_unit, std::string trk_mass_unit,
                          std::string mode, double fps, std::vector<std::string> init,
                          bool init_from_trk, int count) {
  cp::TrackArgs args;
  args.video = std::move(video);
  args.vehicles = std::move(vehicles);
  args.camera = std::move(camera);
  args.trk = std::move(trk);
  args.trk_unit = std::move(trk_unit);
  args.trk_mass_unit = std::move(trk_mass_unit);
  args.mode = std::move(mode);
  args.fps = fps;
  args.init = std::move(init);
  args.init_from_trk = init_from_trk;
  args.count = count;
  return args;
}

void DefineSimulation(py::module_& m) {
  m.def("load_scenario", &cp::LoadScenario, "path"_a,
        "The scenario file at `path` (docs/scenario.md) as a dict, every default written in: "
        "change it and pass it to simulate().");
  m.def("simulate", &cp::Simulate, "scenario"_a, py::kw_only(), "out"_a = py::none(),
        "Simulates a scenario (a path, or a dict as load_scenario() gives). Returns {'scenario', "
        "'vehicles', 'trajectory': the columns of trajectory.csv as numpy arrays, 'events': "
        "events.json, 'summary', 'staging'}. With `out`, writes the files of `crashlab "
        "simulate` there.");
}

void DefineTracking(py::module_& m) {
  m.def(
      "track",
      [](py::object video, py::object vehicles, cp::OptionalPath camera, cp::OptionalPath trk,
         std::string trk_unit, std::string trk_mass_unit, std::string mode, double fps,
         std::vector<std::string> init, bool init_from_trk, int count, bool overlay,
         bool keep_truncated, cp::OptionalPath out, py::object progress) {
        cp::TrackArgs args = TrackArgsOf(video, vehicles, camera, trk, trk_unit, trk_mass_unit,
                                         mode, fps, init, init_from_trk, count);
        args.overlay = overlay;
        args.keep_truncated = keep_truncated;
        return cp::Track(args, out, progress);
      },
      "video"_a, "vehicles"_a, py::kw_only(), "camera"_a = py::none(), "trk"_a = py::none(),
      "trk_unit"_a = "", "trk_mass_unit"_a = "", "mode"_a = "auto", "fps"_a = 0.0,
      "init"_a = std::vector<std::string>{}, "init_from_trk"_a = false, "count"_a = 0,
      "overlay"_a = false, "keep_truncated"_a = false, "out"_a = py::none(),
      "progress"_a = py::none(),
      "Tracks the vehicles of `vehicles` (a scenario or vehicles file) through `video` (a video, "
      "an image sequence or a Tracker bundle), mapped to the floor by `camera` (camera.yaml) "
      "or `trk` (a Tracker project), as `crashlab track` does. Returns {'tracks': the columns "
      "of tracks.csv, 'vehicles', 'mode', 'mode_reason', 'notes', 'tracking_warnings', "
      "'tracking_report'}. `progress(stage, done, total)` is called as frames are done.");
}

void DefineFitting(py::module_& m) {
  m.def(
      "fit",
      [](py::object tracks, py::object vehicles, bool simulation, bool when_possible,
         bool fit_restitution, bool fit_friction, std::string start_speed, double exposure_s,
         int starts, cp::OptionalPath out, py::object progress) {
        const cp::FitArgs args{simulation,  when_possible, fit_restitution, fit_friction,
                               start_speed, exposure_s,    starts};
        return cp::Fit(tracks, vehicles, args, out, progress);
      },
      "tracks"_a, "vehicles"_a, py::kw_only(), "simulation"_a = false, "when_possible"_a = false,
      "fit_restitution"_a = false, "fit_friction"_a = false, "start_speed"_a = "auto",
      "exposure_s"_a = 0.0, "starts"_a = 3, "out"_a = py::none(), "progress"_a = py::none(),
      "Reconstructs the collision in `tracks` (a tracks CSV, or a dict of columns as track() "
      "gives) with the vehicles of `vehicles` (a path or a dict), as `crashlab fit` does; "
      "`simulation=True` adds simulation in the loop. Returns {'reconstruction': "
      "reconstruction.json, 'simulation_fit': simulation_fit.json or None, "
      "'simulation_skipped', 'masses', 'warnings', 'brief_report'}.");
  m.def(
      "reconstruct",
      [](py::object video, py::object vehicles, cp::OptionalPath camera, cp::OptionalPath trk,
         std::string trk_unit, std::string trk_mass_unit, std::string mode, double fps,
         std::vector<std::string> init, bool init_from_trk, bool simulation, cp::OptionalPath out,
         py::object progress) {
        const cp::TrackArgs track = TrackArgsOf(video, vehicles, camera, trk, trk_unit,
                                                trk_mass_unit, mode, fps, init, init_from_trk, 0);
        cp::FitArgs fit;
        fit.simulation = simulation;
        fit.when_possible = fit.fit_restitution = true;
        return cp::Reconstruct(track, fit, out, progress);
      },
      "video"_a, "vehicles"_a, py::kw_only(), "camera"_a = py::none(), "trk"_a = py::none(),
      "trk_unit"_a = "", "trk_mass_unit"_a = "", "mode"_a = "auto", "fps"_a = 0.0,
      "init"_a = std::vector<std::string>{}, "init_from_trk"_a = false, "simulation"_a = true,
      "out"_a = py::none(), "progress"_a = py::none(),
      "Tracks `video` and fits the collision, as `crashlab reconstruct` does (simulation in the "
      "loop, the restitution fitted, where it can run; simulation=False: the window fits "
      "only). Returns track()'s keys and fit()'s.");
}

void DefineIdentification(py::module_& m) {
  m.def(
      "identify",
      [](py::object input, py::object scenario, cp::OptionalPath camera, cp::OptionalPath trk,
         std::string trk_unit, std::string trk_mass_unit, std::string mode, double fps,
         cp::OptionalPath hypothesis, cp::OptionalPath out, py::object progress) {
        const cp::TrackArgs track = TrackArgsOf(py::none(), py::none(), camera, trk, trk_unit,
                                                trk_mass_unit, mode, fps, {}, false, 0);
        return cp::Identify(input, scenario, track, hypothesis, out, progress);
      },
      "input"_a, "scenario"_a, py::kw_only(), "camera"_a = py::none(), "trk"_a = py::none(),
      "trk_unit"_a = "", "trk_mass_unit"_a = "", "mode"_a = "auto", "fps"_a = 0.0,
      "hypothesis"_a = py::none(), "out"_a = py::none(), "progress"_a = py::none(),
      "Which program is the robot running? `input` is a tracks CSV or footage (tracked first, "
      "with `camera` or `trk`); `scenario` has the lamps. As `crashlab identify`. Returns "
      "{'identify': identify.json, 'tracks' (from footage, else None), 'brief_report'}.");
  m.def("momentum", &cp::Momentum, "problem"_a, py::kw_only(), "answer"_a = py::none(),
        "out"_a = py::none(),
        "Solves the momentum problem file `problem` (docs/momentum.md), as `crashlab momentum` "
        "does, and grades a student's `answer`. Returns {'solution': the JSON, 'words': the "
        "answer in words, 'grade': None or {'correct', 'question', 'answer', 'key', "
        "'tolerance', 'slip', 'feedback', 'text'}}.");
}

}  // namespace

PYBIND11_MODULE(crashlab, m) {
  m.doc() =
      "crashlab: forensic physics of robot car crashes, for notebooks (docs/python.md). "
      "Stages: load_scenario, simulate, track, fit, reconstruct, identify, momentum; bad input "
      "raises crashlab.InputError.";
  m.attr("__version__") = CRASHLAB_VERSION;
  MakeInputError(m);
  DefineSimulation(m);
  DefineTracking(m);
  DefineFitting(m);
  DefineIdentification(m);
}
