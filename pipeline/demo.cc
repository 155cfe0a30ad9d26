#include "pipeline/demo.h"

#include <cmath>

#include "core/error.h"
#include "core/output_dir.h"
#include "pipeline/bundled_scenarios.h"

namespace crashlab::pipeline {
namespace {

// The vehicles file of the demo: the bundled scenario, or the user's.
core::VehiclesFile DemoScenario(const std::string& path) {
  core::VehiclesFile file;
  if (path.empty() || path == kBundledDemoScenario) {
    file.path = kBundledDemoScenario;
    file.scenario = core::ParseScenario(std::string(BundledTBoneScenario()), file.path);
  } else {
    file = core::LoadVehiclesFile(path);
    if (!file.scenario) {
      throw core::InputError(path, 0, "duration_s",
                             "a vehicles-only file; the demo stages a whole scenario");
    }
  }
  file.vehicles = file.scenario->vehicles;
  return file;
}

}  // namespace

void DemoOptions::Check() const {
  core::CheckOutputFolder(out);
  if (!std::isfinite(tilt_deg) || tilt_deg < 0.0 || tilt_deg > 80.0) {
    throw core::InputError("", 0, "--tilt-deg", "expected 0-80 degrees");
  }
}

DemoOutput Demo(const DemoOptions& options, const Progress& progress) {
  options.Check();
  const core::VehiclesFile vehicles = DemoScenario(options.scenario);
  core::OutputDir out(options.out);
  DemoOutput output;
  output.scenario = *vehicles.scenario;
  core::CameraSpec camera = output.scenario.camera.value_or(core::CameraSpec{});
  camera.tilt_deg = options.tilt_deg;
  output.scenario.camera = camera;

  video::RenderOptions render;
  render.fps = camera.fps;
  render.seed = output.scenario.seed;
  output.scene = RenderScene(output.scenario, render, vehicles.path, out, "render/", progress);

  TrackOptions track;
  track.video = out.Path("render/footage.mp4").string();
  track.camera = out.Path("render/camera.yaml").string();
  track.vehicles = vehicles.path;
  bool all_tagged = true;
  for (const auto& v : output.scenario.vehicles) all_tagged = all_tagged && v.marker.aruco_id >= 0;
  track.mode = output.mode = all_tagged ? "aruco" : "color";
  track.out = options.out;
  output.tracked = TrackClip(track, vehicles, out, progress);

  FitOptions fit;
  fit.simulation.enabled = options.simulation_fit;
  fit.simulation.fit_restitution = true;
  fit.simulation.start_speed = "cruising";
  fit.simulation.exposure_s = render.exposure_s;  // the footage's motion blur
  output.fitted = FitTracks(output.tracked.tracks, vehicles, fit, out, progress);
  output.fitted.removed_stale = out.Commit({"simulation_fit.json"});
  ReportOptions report;
  report.folder = options.out;
  output.report = Report(report);
  return output;
}

}  // namespace crashlab::pipeline
