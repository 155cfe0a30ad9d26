// crashlab render SCENARIO --out DIR [camera and look options]
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/print.h"
#include "cli/progress.h"
#include "pipeline/render.h"

namespace crashlab::cli {

void AddRenderCommand(CLI::App& app) {
  struct Args {
    pipeline::RenderOptions options;
    double exposure_ms = 1000.0 / 120.0;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  pipeline::RenderOptions& o = a->options;
  CLI::App* cmd = AddSubcommand(app, "render");
  cmd->add_option("scenario", o.scenario, "Scenario file (YAML, see docs/scenario.md)")->required();
  cmd->add_option("--out", o.out, "Output directory (created if missing)")->required();
  cmd->add_option("--width", o.width_px,
                  "Image width [px] (default: scenario camera block, else 1280)");
  cmd->add_option("--height", o.height_px, "Image height [px] (default 720)");
  cmd->add_option("--fps", o.fps, "Frames per second (default 30)");
  cmd->add_option("--tilt-deg", o.tilt_deg, "Camera tilt from straight down [deg] (default 0)");
  cmd->add_option("--camera-height-m", o.camera_height_m,
                  "Camera height above the floor [m] (default: frame the whole scene)");
  cmd->add_option("--fov-deg", o.fov_deg, "Horizontal field of view [deg] (default 70)");
  cmd->add_option("--distortion", o.distortion, "Lens distortion k1,k2,p1,p2[,k3] (OpenCV)")
      ->delimiter(',');
  cmd->add_option("--exposure-ms", a->exposure_ms, "Exposure time for motion blur [ms]")
      ->capture_default_str()
      ->check(FiniteRange(0.0, 1000.0));
  cmd->add_option("--subframes", o.render.subframes, "Sub-frames integrated per exposure")
      ->capture_default_str();
  cmd->add_option("--noise", o.render.noise_sigma, "Sensor noise, 1 sigma [grey levels]")
      ->capture_default_str()
      ->check(FiniteRange(0.0, 255.0));
  cmd->add_option("--vignetting", o.render.vignetting, "Darkening at the image corners, 0..1")
      ->capture_default_str()
      ->check(FiniteRange(0.0, 1.0));
  cmd->add_option("--jpeg-quality", o.render.jpeg_quality,
                  "Extra compression: JPEG round trip per frame at this quality (0: off)")
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->callback([a] {
    a->options.render.exposure_s = a->exposure_ms * 1e-3;
    pipeline::RenderOutput output;
    {
      ProgressBars bars(a->quiet);
      output = pipeline::Render(a->options, bars.Callback());
    }
    if (a->quiet) return;
    std::printf("%s: %s; %s\n", output.scenario.name.c_str(),
                output.scene.result.summary.BriefReport().c_str(),
                output.scene.rendered.summary.BriefReport().c_str());
    PrintStaging(output.scene.result.staging);
    std::printf(
        "wrote %s/{footage.mp4, camera.yaml, truth.csv, trajectory.csv, events.json, "
        "scenario.resolved.yaml}\n",
        a->options.out.c_str());
  });
}

}  // namespace crashlab::cli
