#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/progress.h"
#include "cli/rendering.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/events.h"
#include "core/scenario.h"
#include "core/trajectory.h"
#include "sim/simulation.h"
#include "video/camera.h"
#include "video/render.h"

namespace crashlab::cli {
namespace {

struct RenderArgs {
  std::string scenario;
  std::string out;
  std::optional<int> width, height;
  std::optional<double> fps, tilt_deg, camera_height_m, fov_deg;
  std::vector<double> distortion;
  double exposure_ms = 1000.0 / 120.0;
  int subframes = 8;
  double noise = 2.0;
  double vignetting = 0.25;
  int jpeg_quality = 0;
  bool quiet = false;
};

// The scenario with the flags' camera settings applied and checked like the file.
core::Scenario ScenarioWithCamera(const RenderArgs& a) {
  core::Scenario scenario = core::LoadScenario(a.scenario);
  core::CameraSpec spec = scenario.camera.value_or(core::CameraSpec{});
  if (a.width) spec.width_px = *a.width;
  if (a.height) spec.height_px = *a.height;
  if (a.fps) spec.fps = *a.fps;
  if (a.tilt_deg) spec.tilt_deg = *a.tilt_deg;
  if (a.camera_height_m) spec.height_m = *a.camera_height_m;
  if (a.fov_deg) spec.fov_deg = *a.fov_deg;
  if (!a.distortion.empty()) {
    if (a.distortion.size() != 4 && a.distortion.size() != 5) {
      throw core::InputError("--distortion", 0, "", "expected k1,k2,p1,p2 or k1,k2,p1,p2,k3");
    }
    spec.distortion = a.distortion;
  }
  // Through the scenario parser, so a flag gets the same checks (and
  // messages) as the file.
  scenario.camera = spec;
  return core::ParseScenario(core::ScenarioToYaml(scenario), a.scenario + " (with flags)");
}

void RunRender(const RenderArgs& a) {
  const core::Scenario scenario = ScenarioWithCamera(a);
  video::RenderOptions options;
  options.fps = scenario.camera->fps;
  options.exposure_s = a.exposure_ms * 1e-3;
  options.subframes = a.subframes;
  options.noise_sigma = a.noise;
  options.vignetting = a.vignetting;
  options.jpeg_quality = a.jpeg_quality;
  options.seed = scenario.seed;
  const RenderedScene scene = RenderScene(scenario, options, a.out, a.quiet);
  if (a.quiet) return;
  std::printf("%s: %s; %s\n", scenario.name.c_str(), scene.result.summary.BriefReport().c_str(),
              scene.rendered.summary.BriefReport().c_str());
  std::printf(
      "wrote %s/{footage.mp4, camera.yaml, truth.csv, trajectory.csv, events.json, "
      "scenario.resolved.yaml}\n",
      a.out.c_str());
}

}  // namespace

RenderedScene RenderScene(const core::Scenario& scenario, const video::RenderOptions& options,
                          const std::filesystem::path& out, bool quiet) {
  options.Check();
  RenderedScene scene;
  // The renderer needs every physics step; the written trajectory keeps the
  // scenario's output rate.
  core::Scenario fine = scenario;
  fine.output_rate_hz = fine.physics_rate_hz;
  scene.fine = sim::Simulate(fine);
  scene.result = sim::Simulate(scenario);
  scene.camera = video::CameraForScene(scenario.camera.value_or(core::CameraSpec{}),
                                       scenario.vehicles, scene.fine.trajectory);
  std::vector<std::string> names;
  for (const auto& v : scenario.vehicles) names.push_back(v.name);
  std::filesystem::create_directories(out);
  {
    ProgressBar bar("render");
    scene.rendered = video::RenderFootage(scenario, scene.fine.trajectory, scene.camera, options,
                                          out / "footage.mp4", [&](int done, int total) {
                                            if (!quiet) bar.Update(done, total);
                                          });
  }
  video::SaveCamera(out / "camera.yaml", scene.camera);
  core::WriteFileAtomically(out / "truth.csv", video::TruthCsv(names, scene.rendered.truth));
  core::WriteFileAtomically(out / "trajectory.csv",
                            core::TrajectoryCsv(names, scene.result.trajectory));
  core::WriteFileAtomically(out / "events.json", core::EventsJson(names, scene.result.collisions,
                                                                  scene.result.wall_contacts));
  core::WriteFileAtomically(out / "scenario.resolved.yaml", core::ScenarioToYaml(scenario));
  return scene;
}

void AddRenderCommand(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Simulate a scenario and render it to realistic footage: footage.mp4 (H.264), camera.yaml "
      "(OpenCV FileStorage) and truth.csv, plus the simulation's trajectory.csv and events.json");
  cmd->add_option("scenario", a->scenario, "Scenario file (YAML, see docs/scenario.md)")
      ->required();
  cmd->add_option("--out", a->out, "Output directory (created if missing)")->required();
  cmd->add_option("--width", a->width,
                  "Image width [px] (default: scenario camera block, else 1280)");
  cmd->add_option("--height", a->height, "Image height [px] (default 720)");
  cmd->add_option("--fps", a->fps, "Frames per second (default 30)");
  cmd->add_option("--tilt-deg", a->tilt_deg, "Camera tilt from straight down [deg] (default 0)");
  cmd->add_option("--camera-height-m", a->camera_height_m,
                  "Camera height above the floor [m] (default: frame the whole scene)");
  cmd->add_option("--fov-deg", a->fov_deg, "Horizontal field of view [deg] (default 70)");
  cmd->add_option("--distortion", a->distortion, "Lens distortion k1,k2,p1,p2[,k3] (OpenCV)")
      ->delimiter(',');
  cmd->add_option("--exposure-ms", a->exposure_ms, "Exposure time for motion blur [ms]")
      ->capture_default_str();
  cmd->add_option("--subframes", a->subframes, "Sub-frames integrated per exposure")
      ->capture_default_str();
  cmd->add_option("--noise", a->noise, "Sensor noise, 1 sigma [grey levels]")
      ->capture_default_str();
  cmd->add_option("--vignetting", a->vignetting, "Darkening at the image corners, 0..1")
      ->capture_default_str();
  cmd->add_option("--jpeg-quality", a->jpeg_quality,
                  "Extra compression: JPEG round trip per frame at this quality (0: off)")
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->callback([a] { RunRender(*a); });
}

}  // namespace crashlab::cli
