// Key frames of a clip with marks drawn in, as JPEG bytes: what the report
// page (pipeline/report.h) embeds. Frames are read through the clip reader
// (video/clip.h), in decoding order, as the tracker numbered them.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "video/clip.h"

namespace crashlab::video {

// A mark drawn on a frame: a ring at (u_px, v_px) with its label, and the
// polyline `trail_px` (the path so far), in the frame's own pixels.
struct DrawnMark {
  std::string label;
  unsigned char rgb[3] = {0, 0, 0};
  double u_px = 0, v_px = 0;
  std::vector<std::pair<double, double>> trail_px;
};

struct KeyFrameRequest {
  int frame_index = 0;  // 0-based, in decoding order
  std::vector<DrawnMark> marks;
};

struct KeyFramesOptions {
  int max_width_px = 640;  // larger frames are scaled down to this width
  int jpeg_quality = 85;   // 1..100
};

// One JPEG per request, in the requests' order; an empty string where the
// clip ends (or fails to decode) before the frame. Throws core::InputError
// naming the clip, as video::ProbeClip does, when it cannot be opened.
// Deterministic: the same clip and requests give the same bytes.
std::vector<std::string> KeyFramesJpeg(const ClipSource& source,
                                       const std::vector<KeyFrameRequest>& requests,
                                       const KeyFramesOptions& options = {});

}  // namespace crashlab::video
