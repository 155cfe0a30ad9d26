#include "video/container_time.h"

#include <algorithm>
#include <cstdint>

extern "C" {
#include <libavformat/avformat.h>
#include <libavutil/avutil.h>
}

namespace crashlab::video {

std::vector<double> ContainerFrameTimes(const std::string& path) {
  std::vector<double> times;
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, path.c_str(), nullptr, nullptr) != 0) return times;
  if (avformat_find_stream_info(fmt, nullptr) < 0) {
    avformat_close_input(&fmt);
    return times;
  }
  const int stream = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (stream < 0) {
    avformat_close_input(&fmt);
    return times;
  }
  const AVRational tb = fmt->streams[stream]->time_base;
  const std::int64_t start = fmt->streams[stream]->start_time;
  std::vector<std::int64_t> pts;
  AVPacket* packet = av_packet_alloc();
  bool missing = false;
  while (packet != nullptr && av_read_frame(fmt, packet) >= 0) {
    if (packet->stream_index == stream) {
      if (packet->pts == AV_NOPTS_VALUE) {
        missing = true;
      } else {
        pts.push_back(packet->pts);
      }
    }
    av_packet_unref(packet);
  }
  av_packet_free(&packet);
  avformat_close_input(&fmt);
  if (missing || pts.empty()) return times;
  std::sort(pts.begin(), pts.end());
  // The same origin OpenCV uses for CAP_PROP_POS_MSEC: the stream's start time.
  const std::int64_t origin = start != AV_NOPTS_VALUE ? start : pts.front();
  for (std::int64_t p : pts) times.push_back(static_cast<double>(p - origin) * av_q2d(tb));
  return times;
}

}  // namespace crashlab::video
