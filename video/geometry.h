// Small value types shared by the video module's public headers (no OpenCV).
#pragma once

namespace crashlab::video {

// A point in the image [px] (u right, v down, origin at the top-left corner of
// the top-left pixel's centre, as in OpenCV) or on the floor [m] (world frame:
// x east, y north).
struct Point2 {
  double x = 0.0;
  double y = 0.0;
  bool operator==(const Point2&) const = default;
};

}  // namespace crashlab::video
