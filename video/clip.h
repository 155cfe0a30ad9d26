// Clips as teachers bring them: a video file, an image sequence, or images
// inside a Tracker bundle (.trz, see video/trz.h). docs/tracking.md, "Inputs",
// lists the forms and how each frame's time is found.
#pragma once

#include <string>
#include <string_view>
#include <utility>

namespace crashlab::video {

// Where the frames come from.
//   - a video file: anything FFmpeg's libavformat reads; frame times are the
//     container's presentation timestamps;
//   - an image sequence: a printf pattern ("frames/img%03d.jpg", the first
//     existing number of 0-9 starts it), a numbered image (the first of its
//     sequence, as Tracker's projects name one: "clip00.jpg" then "clip01.jpg"
//     ...), or a folder of numbered images (in numeric order); frame k is at
//     k * frame_interval_s.
// With `archive` set (a .trz, a zip), `path` names an image inside it, the
// first of its sequence (a video inside a bundle is extracted by video/trz.h
// first).
struct ClipSource {
  ClipSource() = default;
  ClipSource(std::string video_path) : path(std::move(video_path)) {}  // NOLINT: a plain path
  ClipSource(const char* video_path) : path(video_path) {}             // NOLINT: a plain path

  std::string path;
  std::string archive;
  double frame_interval_s = 0.0;  // image sequences; 0: not given (an error for them)
  std::string interval_from;      // where the interval came from ("--fps", "the .trk")

  // The name used in messages: "path", or "archive:path".
  std::string Name() const;
};

// What a clip is, without decoding it all.
struct ClipInfo {
  bool image_sequence = false;
  int width_px = 0;
  int height_px = 0;
  int frames = -1;           // as the container announces (images: counted); -1 unknown
  double nominal_fps = 0.0;  // playback rate (the overlay's); 0 unknown
  // How each frame's time is known, for the tracks' provenance: "container
  // timestamps", or "frame index x 66.000 ms (from the .trk)".
  std::string time_source;
};

// The most images a sequence may have, and the largest image file read.
inline constexpr int kMaxSequenceImages = 100000;
inline constexpr long kMaxImageBytes = 64L << 20;  // 64 MiB

// The most pixels an image may hold (a 12000 x 8000 photo holds 96 M).
inline constexpr long long kMaxImagePixels = 100'000'000;

// Throws core::InputError naming `name` when `header` (an image file's first
// bytes: 256 KiB hold any JPEG's frame header) is a PNG or JPEG whose
// header declares an empty image, a side over 30000 px or more than
// kMaxImagePixels pixels: refused before a decoder allocates for it. Other
// formats and headers it cannot read pass (the decoder judges them).
void CheckImageHeader(std::string_view header, const std::string& name);

// Throws core::InputError naming `name` when `bytes` are a JPEG that libjpeg
// decodes only with a warning or an error (corrupt or truncated data, whose
// rest a decoder fills with grey); other bytes pass. (video/image_check.cc)
void CheckJpegIntact(std::string_view bytes, const std::string& name);

// Opens the clip and reads its first frame's size. Throws core::InputError
// naming the file (and field) for: a missing path, a pattern or folder that
// matches no image, an image sequence without a frame interval (asking for
// --fps or a Tracker project), an archive entry that is missing, an image
// that cannot be decoded, a video that cannot be decoded.
ClipInfo ProbeClip(const ClipSource& source);

}  // namespace crashlab::video
