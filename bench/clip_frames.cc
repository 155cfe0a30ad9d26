// bench/clip_frames.h.
#include "bench/clip_frames.h"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/zip_archive.h"
#include "video/trz.h"

namespace crashlab::bench {

std::vector<cv::Mat> ClipFrames(const std::string& path) {
  std::vector<cv::Mat> frames;
  if (crashlab::video::IsTrzPath(path)) {
    const crashlab::video::TrzBundle b = crashlab::video::OpenTrz(path);
    const crashlab::core::ZipArchive zip(path);
    std::vector<std::string> names;
    for (const std::string& n : zip.Names()) {
      if (n.rfind(b.clip.path.substr(0, b.clip.path.size() - 6), 0) == 0) names.push_back(n);
    }
    std::sort(names.begin(), names.end());
    for (const std::string& n : names) {
      const std::string bytes = zip.Read(*zip.Find(n), 64u << 20);
      frames.push_back(cv::imdecode(
          cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
          cv::IMREAD_COLOR));
    }
    return frames;
  }
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  for (cv::Mat f; cap.read(f);) frames.push_back(f.clone());
  return frames;
}

}  // namespace crashlab::bench
