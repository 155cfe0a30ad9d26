// The pipeline's stages for Python (internal to python/): each takes paths or
// plain objects, runs one pipeline/ stage function and returns a dict whose
// keys are the files the stage writes, without extension ("trajectory",
// "events", "tracks", "reconstruction", "simulation_fit", "identify"), the
// JSON files as dicts and the CSV files as dicts of numpy columns, beside
// what the command line prints ("brief_report", "warnings"). With `out` the
// files are also written there, staged and committed as the command does;
// without, into a temporary folder that is removed.
#pragma once

#include <pybind11/pybind11.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace crashlab::python {

namespace py = pybind11;

// An optional path: None, str or os.PathLike.
using OptionalPath = std::optional<std::filesystem::path>;

py::object LoadScenario(py::handle path);
py::dict Simulate(py::handle scenario, const OptionalPath& out);

struct TrackArgs {
  py::object video, vehicles;
  OptionalPath camera, trk;
  std::string trk_unit, trk_mass_unit;
  std::string mode = "auto";
  double fps = 0.0;
  std::vector<std::string> init;
  bool init_from_trk = false;
  int count = 0;
  bool overlay = false;
  bool keep_truncated = false;
};
py::dict Track(const TrackArgs& args, const OptionalPath& out, py::handle progress);

struct FitArgs {
  bool simulation = false;  // simulation in the loop
  bool when_possible = false;
  bool fit_restitution = false;
  bool fit_friction = false;
  std::string start_speed = "auto";
  double exposure_s = 0.0;
  int starts = 3;
};
py::dict Fit(py::handle tracks, py::handle vehicles, const FitArgs& args, const OptionalPath& out,
             py::handle progress);
py::dict Reconstruct(const TrackArgs& track, const FitArgs& fit, const OptionalPath& out,
                     py::handle progress);
py::dict Identify(py::handle input, py::handle scenario, const TrackArgs& track,
                  const OptionalPath& hypothesis, const OptionalPath& out, py::handle progress);
py::dict Momentum(py::handle problem, const std::optional<std::string>& answer,
                  const OptionalPath& out);

}  // namespace crashlab::python
