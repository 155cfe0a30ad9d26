// A clip's frames, all decoded into memory, for the benches that run other
// trackers beside crashlab's (bench/real_footage --csrt).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace crashlab::bench {

// A video's frames through FFmpeg, or a Tracker bundle's images (.trz) from
// the archive in name order.
std::vector<cv::Mat> ClipFrames(const std::string& path);

}  // namespace crashlab::bench
