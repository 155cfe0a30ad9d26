// Presentation timestamps straight from the container (internal to video/).
//
// OpenCV 4.6's FFmpeg backend reports CAP_PROP_POS_MSEC = 0 for the frames the
// decoder still holds at the end of the file (B-frame reordering delay), so
// the last frames of most H.264 clips would have no time. The container knows
// every frame's presentation time; this reads it with libavformat (packets
// only, nothing is decoded).
#pragma once

#include <string>
#include <vector>

namespace crashlab::video {

// The video stream's presentation timestamps in seconds from the stream's
// start, sorted (= the order frames are decoded to). Empty when the container
// cannot be read or names no timestamps; a file cut short gives the times of
// the packets that are still there.
std::vector<double> ContainerFrameTimes(const std::string& path);

}  // namespace crashlab::video
