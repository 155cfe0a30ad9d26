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
#include "video/clip.h"
#include "video/tracker_internal.h"

namespace crashlab::video {
namespace {

const cv::Scalar kPalette[] = {{255, 128, 0}, {0, 0, 255},   {0, 200, 0},
                               {0, 220, 255}, {255, 0, 255}, {255, 255, 0}};

// A vehicle's drawing colour: its marker's hue at full saturation, else one
// of the palette's.
cv::Scalar DrawingColour(const VehicleToTrack& v, int index) {
  if (!v.color) return kPalette[index % 6];
  const double hue =
      v.color->hue_center_deg
          ? *v.color->hue_center_deg
          : std::fmod(0.5 * (v.color->hue_min_deg + v.color->hue_max_deg +
                             (v.color->hue_min_deg > v.color->hue_max_deg ? 360 : 0)),
                      360.0);
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue / 2.0, 255, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

// The floor frame's origin and axes, each a round length (1, 2 or 5 times a
// power of ten metres) about a sixth of the frame wide, labelled with it.
void DrawAxes(cv::Mat& frame, const std::function<std::optional<Point2>(Point2)>& to_image) {
  if (!to_image) return;
  const std::optional<Point2> o = to_image({0, 0});
  const std::optional<Point2> unit = to_image({1, 0});
  if (!o || !unit) return;
  const double px_per_m = std::hypot(unit->x - o->x, unit->y - o->y);
  if (!(px_per_m > 0)) return;
  const double want = frame.cols / 6.0 / px_per_m;
  const double base = std::pow(10.0, std::floor(std::log10(want)));
  double length = base;
  for (const double f : {2.0, 5.0}) {
    if (base * f <= want) length = base * f;
  }
  const cv::Scalar white(255, 255, 255);
  const cv::Point origin(cvRound(o->x), cvRound(o->y));
  char label[64];
  for (int axis = 0; axis < 2; ++axis) {
    const std::optional<Point2> end = to_image(axis == 0 ? Point2{length, 0} : Point2{0, length});
    if (!end) continue;
    const cv::Point e(cvRound(end->x), cvRound(end->y));
    cv::arrowedLine(frame, origin, e, white, 1, cv::LINE_AA, 0, 0.12);
    std::snprintf(label, sizeof label, "%s %g m", axis == 0 ? "x" : "y", length);
    cv::putText(frame, label, e + cv::Point(3, -3), cv::FONT_HERSHEY_SIMPLEX, 0.35, white, 1,
                cv::LINE_AA);
  }
  cv::circle(frame, origin, 3, white, -1, cv::LINE_AA);
}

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
  // A full disk truncates the container silently: read it back.
  int written = -1;
  std::string why;
  try {
    written = ProbeClip(tmp_).frames;
  } catch (const core::InputError& e) {
    why = ": " + e.message();
  }
  if (!why.empty() || (written >= 0 && written != frames_)) {
    throw core::InputError(path_, 0, "",
                           "the overlay video was written incompletely (disk full?)" +
                               (why.empty() ? " (" + std::to_string(written) + " of " +
                                                  std::to_string(frames_) + " frames)"
                                            : why) +
                               "; nothing written");
  }
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec)
    throw core::InputError(path_, 0, "",
                           "cannot move the overlay video into place: " + ec.message());
  tmp_.clear();
}

void DrawTracks(cv::Mat& frame, const std::vector<Detection>& rows,
                const std::vector<VehicleToTrack>& vehicles,
                const std::vector<Predictor>& predictors, double t_s, int frame_index,
                const std::function<std::optional<Point2>(Point2)>& image_from_floor) {
  DrawAxes(frame, image_from_floor);
  for (const Detection& p : rows) {
    const cv::Scalar col = DrawingColour(vehicles[p.vehicle], p.vehicle);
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
