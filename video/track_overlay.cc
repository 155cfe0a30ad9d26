// The overlay video: each frame's detections drawn on the footage
// (TrackerOptions::overlay_path), staged beside its path and moved into place
// when tracking is complete.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <system_error>

#include "core/error.h"
#include "video/tracker_internal.h"

namespace crashlab::video {
namespace {

const cv::Scalar kPalette[] = {{255, 128, 0}, {0, 0, 255},   {0, 200, 0},
                               {0, 220, 255}, {255, 0, 255}, {255, 255, 0}};

}  // namespace

Overlay::Overlay(const std::string& path, double fps, cv::Size size) : path_(path) {
  if (path.empty()) return;
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  // Same directory, same extension (the writer picks the container from it).
  // (Appended piecewise: GCC 12 warns falsely on "." + string.)
  std::string name = ".";
  name += p.stem().string();
  name += ".partial";
  name += p.extension().string();
  tmp_ = (p.parent_path() / name).string();
  writer_.open(tmp_, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps > 0 ? fps : 30.0, size);
  if (!writer_.isOpened()) throw core::InputError(path, 0, "", "cannot write the overlay video");
}

Overlay::~Overlay() {
  if (!tmp_.empty()) {
    writer_.release();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void Overlay::Commit() {
  if (path_.empty()) return;
  writer_.release();
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec)
    throw core::InputError(path_, 0, "",
                           "cannot move the overlay video into place: " + ec.message());
  tmp_.clear();
}

void DrawTracks(cv::Mat& frame, const std::vector<Detection>& rows,
                const std::vector<VehicleToTrack>& vehicles,
                const std::vector<Predictor>& predictors, double t_s, int frame_index) {
  for (const Detection& p : rows) {
    const cv::Scalar col = kPalette[p.vehicle % 6];
    const std::string& name = vehicles[p.vehicle].name;
    if (p.found()) {
      const cv::Point c(cvRound(p.u_px), cvRound(p.v_px));
      const int r = std::max(4, cvRound(std::sqrt(p.area_px2 / M_PI)));
      if (p.marker_corners_px) {
        std::vector<cv::Point> quad;
        for (const Point2& q : *p.marker_corners_px) quad.emplace_back(cvRound(q.x), cvRound(q.y));
        cv::polylines(frame, quad, true, col, 1, cv::LINE_AA);
        cv::line(frame, quad[0], quad[1], col, 2, cv::LINE_AA);  // the tag's front edge
      } else {
        cv::circle(frame, c, r, col, 1, cv::LINE_AA);
      }
      cv::drawMarker(frame, c, col, cv::MARKER_CROSS, 6, 1);
      std::string label = name;
      if (p.quality != TrackQuality::kOk)
        label += std::string(" (") + TrackQualityName(p.quality) + ")";
      cv::putText(frame, label, c + cv::Point(r + 2, -r), cv::FONT_HERSHEY_SIMPLEX, 0.35, col, 1,
                  cv::LINE_AA);
    } else if (predictors[p.vehicle].seen) {
      const cv::Point2d q = predictors[p.vehicle].At(t_s);
      cv::drawMarker(frame, cv::Point(cvRound(q.x), cvRound(q.y)), col, cv::MARKER_TILTED_CROSS, 8,
                     1);
      cv::putText(frame, name + " (gap)", cv::Point(cvRound(q.x) + 6, cvRound(q.y)),
                  cv::FONT_HERSHEY_SIMPLEX, 0.35, col, 1, cv::LINE_AA);
    }
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "frame %d  t=%.3f s", frame_index, t_s);
  cv::putText(frame, buf, cv::Point(4, frame.rows - 6), cv::FONT_HERSHEY_SIMPLEX, 0.35,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace crashlab::video
