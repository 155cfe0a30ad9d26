#include "pipeline/calibrate.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.h"
#include "core/output_dir.h"
#include "core/units.h"
#include "video/trk.h"

namespace crashlab::pipeline {
namespace {

video::CheckerboardOptions ParseCheckerboard(const std::string& text) {
  video::CheckerboardOptions board;
  char x = 0, colon = 0;
  std::istringstream in(text);
  if (!(in >> board.inner_cols >> x >> board.inner_rows >> colon >> board.square_m) || x != 'x' ||
      colon != ':' || !(in >> std::ws).eof()) {
    throw core::InputError("", 0, "--checkerboard",
                           "expected COLSxROWS:SQUARE_M (inner corners), e.g. 9x6:0.025");
  }
  if (board.inner_cols < 2 || board.inner_rows < 2 || board.inner_cols > 100 ||
      board.inner_rows > 100 || !std::isfinite(board.square_m) || board.square_m <= 0.0 ||
      board.square_m > 1.0) {
    throw core::InputError("", 0, "--checkerboard",
                           "expected 2-100 inner corners a side and a square of (0, 1] m");
  }
  board.Check();
  return board;
}

void ParseSize(const std::string& text, int* w, int* h) {
  char x = 0;
  std::istringstream in(text);
  if (!(in >> *w >> x >> *h) || x != 'x' || *w < 16 || *h < 16 || *w > 16384 || *h > 16384 ||
      !(in >> std::ws).eof()) {
    throw core::InputError("", 0, "--image-size",
                           "expected WIDTHxHEIGHT (16-16384 each), e.g. 1280x720");
  }
}

}  // namespace

void CalibrateOptions::Check() const {
  core::CheckOutputFile(out);
  if (fov_deg && (!std::isfinite(*fov_deg) || *fov_deg <= 0.0 || *fov_deg >= 180.0)) {
    throw core::InputError("", 0, "--fov-deg", "expected a field of view in (0, 180) degrees");
  }
  if (!checkerboard.empty()) ParseCheckerboard(checkerboard);
  if (!image_size.empty()) {
    int w = 0, h = 0;
    ParseSize(image_size, &w, &h);
  }
}

CalibrateOutput Calibrate(const CalibrateOptions& a) {
  a.Check();
  CalibrateOutput output;
  video::Camera& camera = output.camera;
  std::vector<std::string>& report = output.report;
  if (!a.trk.empty()) {
    if (a.video.empty() && a.image_size.empty()) {
      throw core::InputError("", 0, "--trk", "give the project's --video (or --image-size)");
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
      const video::CheckerboardOptions board = ParseCheckerboard(a.checkerboard);
      if (a.views.empty()) throw core::InputError("", 0, "--views", "give the board's images");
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
      if (a.image.empty()) throw core::InputError("", 0, "--floor-tags", "give the --image");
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
        throw core::InputError("", 0, "--points", "give the --image or its --image-size");
      }
    }
    if (!intrinsics_known) {
      camera.width_px = w;
      camera.height_px = h;
      const double fov = a.fov_deg.value_or(65.0);
      camera.fx_px = camera.fy_px = 0.5 * w / std::tan(0.5 * core::RadFromDeg(fov));
      camera.cx_px = 0.5 * (w - 1);
      camera.cy_px = 0.5 * (h - 1);
      camera.distortion.clear();
    } else if (!points.empty() && (w != camera.width_px || h != camera.height_px)) {
      throw core::InputError(a.image.empty() ? "" : a.image, 0,
                             a.image.empty() ? "--image-size" : "",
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
  core::WriteOutputFile(a.out, video::CameraToYaml(camera));
  return output;
}

}  // namespace crashlab::pipeline
