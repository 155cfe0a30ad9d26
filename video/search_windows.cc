// Where each vehicle is looked for: near its constant-velocity prediction
// while that is recent (video/tracker_internal.h).
#include <algorithm>
#include <cmath>

#include "video/tracker_internal.h"

namespace crashlab::video {

bool Recent(const Predictor& p, int frame_index) {
  return p.seen && frame_index - p.frame <= kRecentFrames;
}

std::vector<cv::Rect> SearchWindows(const Predictor& p, double t, int frame_index,
                                    double search_radius_px, double pad_px, cv::Size size) {
  const cv::Rect all(cv::Point(0, 0), size);
  if (search_radius_px <= 0 || !Recent(p, frame_index)) return {all};
  const cv::Point2d c = p.At(t);
  auto square = [&](double radius_px) {
    const int r = static_cast<int>(std::ceil(radius_px));
    return cv::Rect(cvFloor(c.x) - r, cvFloor(c.y) - r, 2 * r + 2, 2 * r + 2) & all;
  };
  const double stray = std::max(kStrayPx, cv::norm(p.velocity_px_per_s) * (t - p.t_s));
  const double small = 0.75 * std::sqrt(p.area_px2) + pad_px + stray;
  std::vector<cv::Rect> windows;
  for (const double radius : {small, search_radius_px}) {
    const cv::Rect w = square(radius);
    if (radius <= search_radius_px && w.area() > 0 && (windows.empty() || w != windows.back()))
      windows.push_back(w);
  }
  if (windows.empty()) windows.push_back(all);
  return windows;
}

bool Inside(cv::Rect box, int margin_px, cv::Rect window, cv::Size frame) {
  const cv::Rect grown =
      (box - cv::Point(margin_px, margin_px) + cv::Size(2 * margin_px, 2 * margin_px)) &
      cv::Rect(cv::Point(0, 0), frame);
  return (grown & window) == grown;
}

}  // namespace crashlab::video
