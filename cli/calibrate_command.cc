// crashlab calibrate --out camera.yaml [intrinsics, floor points or tags, a .trk]
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "pipeline/calibrate.h"

namespace crashlab::cli {

void AddCalibrateCommand(CLI::App& app) {
  struct Args {
    pipeline::CalibrateOptions options;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  pipeline::CalibrateOptions& o = a->options;
  CLI::App* cmd = AddSubcommand(app, "calibrate");
  cmd->add_option("--out", o.out, "camera.yaml to write (OpenCV FileStorage)")->required();
  cmd->add_option("--intrinsics", o.intrinsics, "camera.yaml whose intrinsics to keep");
  cmd->add_option("--checkerboard", o.checkerboard,
                  "Board for intrinsics: COLSxROWS:SQUARE_M, inner corners (e.g. 9x6:0.025)");
  cmd->add_option("--views", o.views, "Images or videos of the checkerboard");
  cmd->add_option("--points", o.points, "Floor points CSV: u_px,v_px,x_m,y_m (at least 4)");
  cmd->add_option("--floor-tags", o.floor_tags,
                  "Floor tags CSV: id,x_m,y_m,side_m[,heading_deg] (ArUco 4x4_50 on the floor)");
  cmd->add_option("--image", o.image, "Image or video (first frame) of the floor");
  cmd->add_option("--image-size", o.image_size, "WIDTHxHEIGHT when no image is given");
  cmd->add_option("--fov-deg", o.fov_deg,
                  "Without intrinsics: horizontal field of view to start from, in (0, 180) "
                  "(default 65); the focal length is then estimated");
  cmd->add_option("--trk", o.trk, "Tracker project (.trk) whose calibration to use");
  cmd->add_option("--trk-unit", o.trk_unit, "Length unit of the .trk when it names none");
  cmd->add_option("--video", o.video, "The Tracker project's video (for the image size)");
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->callback([a] {
    const pipeline::CalibrateOutput output = pipeline::Calibrate(a->options);
    if (a->quiet) return;
    for (const auto& line : output.report) std::printf("%s\n", line.c_str());
    const auto c = output.camera.CentreInWorld();
    std::printf("camera at (%.3f, %.3f, %.3f) m, focal length %.1f px; wrote %s\n", c[0], c[1],
                c[2], output.camera.fx_px, a->options.out.c_str());
  });
}

}  // namespace crashlab::cli
