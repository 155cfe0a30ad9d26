// The side-by-side baseline of the tracking tests: OpenCV's CSRT tracker
// (contrib), one per vehicle, each started on a square of the area of
// crashlab's frame-0 detection of it.
#pragma once

#include <chrono>
#include <cmath>
#include <opencv2/tracking.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "video/tracker.h"

namespace crashlab::video::testing {

struct CsrtRun {
  bool opened = false;
  TrackResult tracks;    // image positions (box centres) only; a lost box is a gap
  double seconds = 0.0;  // CSRT's own work, decoding excluded
};

// `ours` must hold frame 0's rows of all `vehicles` first (TrackVideo's order).
inline CsrtRun RunCsrt(const std::string& video_path, const TrackResult& ours, int vehicles) {
  CsrtRun run;
  cv::VideoCapture cap(video_path, cv::CAP_FFMPEG);
  run.opened = cap.isOpened();
  if (!run.opened) return run;
  std::vector<cv::Ptr<cv::TrackerCSRT>> csrt;
  cv::Mat frame;
  for (int f = 0; cap.read(frame); ++f) {
    const auto s0 = std::chrono::steady_clock::now();
    for (int v = 0; v < vehicles; ++v) {
      Detection p;
      p.frame = f;
      p.vehicle = v;
      if (f == 0) {
        const Detection& first = ours.points[static_cast<std::size_t>(v)];
        const double half = std::sqrt(first.area_px2 / M_PI);
        const cv::Rect box(cvRound(first.u_px - half), cvRound(first.v_px - half),
                           cvRound(2 * half), cvRound(2 * half));
        csrt.push_back(cv::TrackerCSRT::create());
        csrt.back()->init(frame, box);
        p.u_px = first.u_px;
        p.v_px = first.v_px;
      } else {
        cv::Rect box;
        if (csrt[static_cast<std::size_t>(v)]->update(frame, box)) {
          p.u_px = box.x + (box.width - 1) / 2.0;
          p.v_px = box.y + (box.height - 1) / 2.0;
        } else {
          p.quality = TrackQuality::kGap;
        }
      }
      run.tracks.points.push_back(p);
    }
    run.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  }
  return run;
}

}  // namespace crashlab::video::testing
