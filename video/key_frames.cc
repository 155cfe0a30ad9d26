// Key frames with marks drawn in (video/key_frames.h).
#include "video/key_frames.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "video/tracker_internal.h"

namespace crashlab::video {
namespace {

// Drawn at 4x sub-pixel precision (cv::shift 2): the marks sit where the
// tracker put them, not on the pixel grid.
constexpr int kShift = 2;
constexpr double kSubPixel = 1 << kShift;

cv::Point Fixed(double u, double v) {
  return {static_cast<int>(std::lround(u * kSubPixel)),
          static_cast<int>(std::lround(v * kSubPixel))};
}

void DrawMark(cv::Mat& frame, const DrawnMark& m, double scale) {
  const cv::Scalar color(m.rgb[2], m.rgb[1], m.rgb[0]);
  const int thick = std::max(1, static_cast<int>(std::lround(2 / scale)));
  std::vector<cv::Point> trail;
  for (const auto& [u, v] : m.trail_px) trail.push_back(Fixed(u, v));
  if (trail.size() >= 2) {
    // On a white underlay: a blue mark on a blue floor stays visible.
    cv::polylines(frame, trail, false, cv::Scalar(255, 255, 255), thick + 2, cv::LINE_AA, kShift);
    cv::polylines(frame, trail, false, color, thick, cv::LINE_AA, kShift);
  }
  const int radius = static_cast<int>(std::lround(9 / scale * kSubPixel));
  cv::circle(frame, Fixed(m.u_px, m.v_px), radius, cv::Scalar(255, 255, 255), thick + 2,
             cv::LINE_AA, kShift);
  cv::circle(frame, Fixed(m.u_px, m.v_px), radius, color, thick, cv::LINE_AA, kShift);
  const double font = 0.55 / scale;
  const cv::Point at(static_cast<int>(m.u_px + 12 / scale), static_cast<int>(m.v_px - 10 / scale));
  cv::putText(frame, m.label, at, cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(255, 255, 255),
              thick + 2, cv::LINE_AA);
  cv::putText(frame, m.label, at, cv::FONT_HERSHEY_SIMPLEX, font, color, thick, cv::LINE_AA);
}

std::string Encode(const cv::Mat& frame, const std::vector<DrawnMark>& marks,
                   const KeyFramesOptions& options) {
  cv::Mat drawn = frame.clone();
  const double scale = drawn.cols > options.max_width_px
                           ? static_cast<double>(options.max_width_px) / drawn.cols
                           : 1.0;
  for (const DrawnMark& m : marks) DrawMark(drawn, m, scale);
  if (scale < 1.0) {
    cv::Mat small;
    cv::resize(drawn, small, cv::Size(), scale, scale, cv::INTER_AREA);
    drawn = small;
  }
  std::vector<unsigned char> bytes;
  cv::imencode(".jpg", drawn, bytes,
               {cv::IMWRITE_JPEG_QUALITY, std::clamp(options.jpeg_quality, 1, 100)});
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace

std::vector<std::string> KeyFramesJpeg(const ClipSource& source,
                                       const std::vector<KeyFrameRequest>& requests,
                                       const KeyFramesOptions& options) {
  std::vector<std::string> out(requests.size());
  if (requests.empty()) return out;
  int last = 0;
  for (const KeyFrameRequest& r : requests) last = std::max(last, r.frame_index);
  std::unique_ptr<Clip> clip = OpenClip(source);
  Decoded frame;
  for (int index = 0; index <= last && clip->Read(frame); ++index) {
    for (std::size_t i = 0; i < requests.size(); ++i) {
      if (requests[i].frame_index == index) out[i] = Encode(frame.bgr, requests[i].marks, options);
    }
  }
  return out;
}

}  // namespace crashlab::video
