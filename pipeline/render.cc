#include "pipeline/render.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/events.h"
#include "core/output_dir.h"
#include "core/trajectory.h"
#include "pipeline/simulate.h"
#include "video/tracker.h"

namespace crashlab::pipeline {
namespace {

// The scenario with the flags' camera settings applied and checked like the file.
core::Scenario ScenarioWithCamera(const RenderOptions& a) {
  core::Scenario scenario = core::LoadScenario(a.scenario);
  core::CameraSpec spec = scenario.camera.value_or(core::CameraSpec{});
  if (a.width_px) spec.width_px = *a.width_px;
  if (a.height_px) spec.height_px = *a.height_px;
  if (a.fps) spec.fps = *a.fps;
  if (a.tilt_deg) spec.tilt_deg = *a.tilt_deg;
  if (a.camera_height_m) spec.height_m = *a.camera_height_m;
  if (a.fov_deg) spec.fov_deg = *a.fov_deg;
  if (!a.distortion.empty()) spec.distortion = a.distortion;
  // Through the scenario parser, so a flag gets the same checks (and
  // messages) as the file.
  scenario.camera = spec;
  return core::ParseScenario(core::ScenarioToYaml(scenario), a.scenario + " (with flags)");
}

}  // namespace

void RenderOptions::Check() const {
  if (scenario.empty()) throw core::InputError("", 0, "scenario", "give a scenario file");
  core::CheckOutputFolder(out);
  if (!distortion.empty() && distortion.size() != 4 && distortion.size() != 5) {
    throw core::InputError("", 0, "--distortion", "expected k1,k2,p1,p2 or k1,k2,p1,p2,k3");
  }
  for (const std::optional<double>& v : {fps, tilt_deg, camera_height_m, fov_deg}) {
    if (v && !std::isfinite(*v)) {
      throw core::InputError("", 0, "--fps/--tilt-deg/--camera-height-m/--fov-deg",
                             "expected finite numbers");
    }
  }
  render.Check();
}

RenderedScene RenderScene(const core::Scenario& scenario, const video::RenderOptions& options,
                          const std::string& source, core::OutputDir& out,
                          const std::string& prefix, const Progress& progress) {
  options.Check();
  for (std::size_t i = 0; i < scenario.vehicles.size(); ++i) {
    const core::VehicleSpec& v = scenario.vehicles[i];
    if (!v.marker.color.empty() && !video::ParseMarkerColor(v.marker.color)) {
      throw core::InputError(source, v.source_line,
                             "vehicles[" + std::to_string(i) + "].marker.color",
                             "unknown colour '" + v.marker.color +
                                 "'; expected red, orange, yellow, green, cyan, blue, purple, "
                                 "magenta, pink or hsv(H1-H2, S1-S2, V1-V2)");
    }
  }
  RenderedScene scene;
  // The renderer needs every physics step; the written trajectory keeps the
  // scenario's output rate.
  core::Scenario fine = scenario;
  fine.output_rate_hz = fine.physics_rate_hz;
  scene.fine = SimulateChecked(fine, source);
  scene.result = SimulateChecked(scenario, source);
  scene.camera = video::CameraForScene(scenario.camera.value_or(core::CameraSpec{}),
                                       scenario.vehicles, scene.fine.trajectory);
  std::vector<std::string> names;
  for (const auto& v : scenario.vehicles) names.push_back(v.name);
  if (!prefix.empty()) out.Folder(prefix);
  const std::filesystem::path footage = out.Path(prefix + "footage.mp4");
  scene.rendered = video::RenderFootage(scenario, scene.fine.trajectory, scene.camera, options,
                                        footage, [&](int done, int total) {
                                          if (progress) progress("render", done, total);
                                        });
  // A full disk truncates the container silently: read it back.
  video::ClipInfo written;
  try {
    written = video::ProbeClip(footage.string());
  } catch (const core::InputError& e) {
    throw core::InputError((out.out() / (prefix + "footage.mp4")).string(), 0, "",
                           "written incompletely (disk full?): " + e.message());
  }
  if (written.frames >= 0 && written.frames != scene.rendered.summary.frames) {
    throw core::InputError((out.out() / (prefix + "footage.mp4")).string(), 0, "",
                           "written incompletely (" + std::to_string(written.frames) + " of " +
                               std::to_string(scene.rendered.summary.frames) +
                               " frames; disk full?); nothing written");
  }
  out.Write(prefix + "camera.yaml", video::CameraToYaml(scene.camera));
  out.Write(prefix + "truth.csv", video::TruthCsv(names, scene.rendered.truth));
  if (!scenario.floor_tags.empty()) {
    // The floor tags as `crashlab calibrate --floor-tags` reads them.
    std::string csv = "id,x_m,y_m,side_m,heading_deg\n";
    char row[160];
    for (const core::FloorTagSpec& t : scenario.floor_tags) {
      std::snprintf(row, sizeof row, "%d,%.6f,%.6f,%.6f,%.6f\n", t.id, t.x_m, t.y_m, t.side_m,
                    t.heading_deg);
      csv += row;
    }
    out.Write(prefix + "floor_tags.csv", csv);
  }
  WriteSimulation(scenario, scene.result, out, prefix);
  return scene;
}

RenderOutput Render(const RenderOptions& options, const Progress& progress) {
  options.Check();
  core::OutputDir out(options.out);
  RenderOutput output;
  output.scenario = ScenarioWithCamera(options);
  video::RenderOptions render = options.render;
  render.fps = output.scenario.camera->fps;
  render.seed = output.scenario.seed;
  output.scene = RenderScene(output.scenario, render, options.scenario, out, "", progress);
  out.Commit();
  return output;
}

}  // namespace crashlab::pipeline
