// crashlab calibrate: camera.yaml from a checkerboard (intrinsics), floor
// points or floor tags (the pose above the floor), or a Tracker project.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core/error.h"
#include "video/calibration.h"
#include "video/camera.h"
#include "video/trk.h"

namespace crashlab::cli {
namespace {

struct CalibrateArgs {
  std::string out;
  std::string intrinsics;            // camera.yaml whose intrinsics to use
  std::string checkerboard;          // "COLSxROWS:SQUARE_M", inner corners
  std::vector<std::string> views;    // images or videos of the checkerboard
  std::string points;                // floor points CSV
  std::string floor_tags;            // floor tags CSV
  std::string image;                 // image or video the points / tags are seen in
  std::string image_size;            // "WxH" when no image is given
  double fov_deg = 0.0;              // focal length guess (then estimated) without intrinsics
  std::string trk, trk_unit, video;  // Tracker project and its video
  bool quiet = false;
};

void ParseSize(const std::string& text, int* w, int* h) {
  char x = 0;
  std::istringstream in(text);
  if (!(in >> *w >> x >> *h) || x != 'x' || *w <= 0 || *h <= 0) {
    throw core::InputError("--image-size", 0, "", "expected WIDTHxHEIGHT, e.g. 1280x720");
  }
}

void RunCalibrate(const CalibrateArgs& a) {
  video::Camera camera;
  std::vector<std::string> report;
  if (!a.trk.empty()) {
    if (a.video.empty() && a.image_size.empty()) {
      throw core::InputError("--trk", 0, "", "give the project's --video (or --image-size)");
    }
    int w = 0, h = 0;
    if (!a.video.empty()) {
      video::ImageSize(a.video, &w, &h);
    } else {
      ParseSize(a.image_size, &w, &h);
    }
    video::TrkOptions options;
    options.length_unit = a.trk_unit;
    const video::TrkProject project = video::LoadTrk(a.trk, options);
    camera = video::CameraFromTrk(project, 0, w, h);
    report.push_back("from the Tracker project's calibration at frame 0");
    const video::Point2 scale = project.ScaleToVideo(w, h);
    if (scale.x != 1.0 || scale.y != 1.0) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "the project was calibrated on %.0fx%.0f frames: scaled to %dx%d (x %.4f, "
                    "y %.4f), as for a resized clip",
                    project.width_px, project.height_px, w, h, scale.x, scale.y);
      report.push_back(buf);
    }
  } else {
    bool intrinsics_known = false;
    if (!a.intrinsics.empty()) {
      camera = video::LoadCamera(a.intrinsics);
      intrinsics_known = true;
    } else if (!a.checkerboard.empty()) {
      video::CheckerboardOptions board;
      char x = 0, colon = 0;
      std::istringstream in(a.checkerboard);
      if (!(in >> board.inner_cols >> x >> board.inner_rows >> colon >> board.square_m) ||
          x != 'x' || colon != ':') {
        throw core::InputError("--checkerboard", 0, "",
                               "expected COLSxROWS:SQUARE_M (inner corners), e.g. 9x6:0.025");
      }
      board.Check();
      if (a.views.empty()) throw core::InputError("--views", 0, "", "give the board's images");
      const video::CalibrationResult r = video::CalibrateIntrinsics(a.views, board);
      camera = r.camera;
      intrinsics_known = true;
      report.push_back("intrinsics: " + r.summary.BriefReport());
      for (const auto& w : r.summary.warnings) report.push_back("warning: " + w);
    }
    std::vector<video::FloorCorrespondence> points;
    std::string source;
    int w = camera.width_px, h = camera.height_px;
    if (!a.floor_tags.empty()) {
      if (a.image.empty()) throw core::InputError("--floor-tags", 0, "", "give the --image");
      points = video::DetectFloorTags(a.image, video::LoadFloorTags(a.floor_tags), &w, &h);
      source = a.floor_tags;
    } else if (!a.points.empty()) {
      points = video::LoadFloorPoints(a.points);
      source = a.points;
      if (!a.image.empty()) {
        video::ImageSize(a.image, &w, &h);
      } else if (!a.image_size.empty()) {
        ParseSize(a.image_size, &w, &h);
      } else if (!intrinsics_known) {
        throw core::InputError("--points", 0, "", "give the --image or its --image-size");
      }
    }
    if (!intrinsics_known) {
      camera.width_px = w;
      camera.height_px = h;
      const double fov = a.fov_deg > 0.0 ? a.fov_deg : 65.0;
      camera.fx_px = camera.fy_px = 0.5 * w / std::tan(0.5 * fov * M_PI / 180.0);
      camera.cx_px = 0.5 * (w - 1);
      camera.cy_px = 0.5 * (h - 1);
      camera.distortion.clear();
    } else if (!points.empty() && (w != camera.width_px || h != camera.height_px)) {
      throw core::InputError(a.image, 0, "",
                             "the image is " + std::to_string(w) + "x" + std::to_string(h) +
                                 " but the intrinsics are for " + std::to_string(camera.width_px) +
                                 "x" + std::to_string(camera.height_px));
    }
    if (!points.empty()) {
      video::FloorPoseOptions options;
      options.intrinsics_known = intrinsics_known;
      const video::CalibrationResult r = video::CalibrateFloorPose(camera, points, options, source);
      camera = r.camera;
      report.push_back("floor pose: " + r.summary.BriefReport());
      for (const auto& wmsg : r.summary.warnings) report.push_back("warning: " + wmsg);
      if (!r.summary.ok) {
        throw core::InputError(
            source, 0, "",
            "reprojection error too large (" + r.summary.BriefReport() + "): check the points");
      }
    } else if (!intrinsics_known) {
      throw core::InputError("", 0, "calibrate",
                             "nothing to calibrate from: give --checkerboard with --views, "
                             "--points or --floor-tags with --image, or --trk");
    }
  }
  video::SaveCamera(a.out, camera);
  if (a.quiet) return;
  for (const auto& line : report) std::printf("%s\n", line.c_str());
  const auto c = camera.CentreInWorld();
  std::printf("camera at (%.3f, %.3f, %.3f) m, focal length %.1f px; wrote %s\n", c[0], c[1], c[2],
              camera.fx_px, a.out.c_str());
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Write camera.yaml: intrinsics from a checkerboard, the pose above the floor from floor "
      "points (u_px,v_px,x_m,y_m) or ArUco floor tags (id,x_m,y_m,side_m[,heading_deg]), or a "
      "Tracker project's calibration");
  cmd->add_option("--out", a->out, "camera.yaml to write (OpenCV FileStorage)")->required();
  cmd->add_option("--intrinsics", a->intrinsics, "camera.yaml whose intrinsics to keep");
  cmd->add_option("--checkerboard", a->checkerboard,
                  "Board for intrinsics: COLSxROWS:SQUARE_M, inner corners (e.g. 9x6:0.025)");
  cmd->add_option("--views", a->views, "Images or videos of the checkerboard");
  cmd->add_option("--points", a->points, "Floor points CSV: u_px,v_px,x_m,y_m (at least 4)");
  cmd->add_option("--floor-tags", a->floor_tags,
                  "Floor tags CSV: id,x_m,y_m,side_m[,heading_deg] (ArUco 4x4_50 on the floor)");
  cmd->add_option("--image", a->image, "Image or video (first frame) of the floor");
  cmd->add_option("--image-size", a->image_size, "WIDTHxHEIGHT when no image is given");
  cmd->add_option("--fov-deg", a->fov_deg,
                  "Without intrinsics: horizontal field of view to start from (default 65); the "
                  "focal length is then estimated");
  cmd->add_option("--trk", a->trk, "Tracker project (.trk) whose calibration to use");
  cmd->add_option("--trk-unit", a->trk_unit, "Length unit of the .trk when it names none");
  cmd->add_option("--video", a->video, "The Tracker project's video (for the image size)");
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->callback([a] { RunCalibrate(*a); });
}

}  // namespace crashlab::cli
