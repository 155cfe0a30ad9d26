// Frames in: decoding ahead on a thread of its own, and each video frame's
// time from the container's timestamps.
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <system_error>

#include "core/error.h"
#include "video/tracker.h"
#include "video/tracker_internal.h"

namespace crashlab::video {

FrameReader::FrameReader(Clip& clip) : clip_(clip), slots_(kSlots) {
  for (int i = 0; i < kSlots; ++i) free_.push_back(i);
  thread_ = std::thread([this] { Run(); });
}

FrameReader::~FrameReader() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

const Decoded* FrameReader::Next() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (current_ >= 0) free_.push_back(current_);
  current_ = -1;
  changed_.notify_all();
  changed_.wait(lock, [this] { return !ready_.empty() || ended_; });
  if (ready_.empty()) {
    if (error_) std::rethrow_exception(error_);
    return nullptr;
  }
  current_ = ready_.front();
  ready_.pop_front();
  return &slots_[static_cast<std::size_t>(current_)];
}

void FrameReader::Run() {
  try {
    for (;;) {
      int slot = -1;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [this] { return !free_.empty() || stop_; });
        if (stop_) break;
        slot = free_.front();
        free_.pop_front();
      }
      const bool ok = clip_.Read(slots_[static_cast<std::size_t>(slot)]);
      std::lock_guard<std::mutex> lock(mutex_);
      if (!ok) break;
      ready_.push_back(slot);
      changed_.notify_all();
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::current_exception();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ended_ = true;
  changed_.notify_all();
}

std::optional<double> FrameTime(const std::vector<double>& container_times, int frame_index,
                                double decoder_t_s, double previous_t_s) {
  // The container's presentation time; OpenCV's own value where it has one
  // (it is 0 for the frames drained from the decoder at the end).
  const bool decoder_time_valid = frame_index == 0 || decoder_t_s > previous_t_s;
  double t = decoder_t_s;
  if (static_cast<std::size_t>(frame_index) < container_times.size()) {
    const double ct = container_times[static_cast<std::size_t>(frame_index)];
    if (!decoder_time_valid || std::fabs(ct - decoder_t_s) < 1e-3) t = ct;
  } else if (!decoder_time_valid) {
    return std::nullopt;
  }
  return t;
}

}  // namespace crashlab::video
