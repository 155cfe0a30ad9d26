// Opening clips (video/clip.h): video files through FFmpeg, image sequences
// from files or a zip archive, each frame with its time.
#include "video/clip.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <system_error>

#include "core/error.h"
#include "core/input_file.h"
#include "core/zip_archive.h"
#include "video/container_time.h"
#include "video/tracker_internal.h"

namespace crashlab::video {
namespace fs = std::filesystem;

std::string ClipSource::Name() const { return archive.empty() ? path : archive + ":" + path; }

namespace {

bool IsImageName(const std::string& name);

// The error for a clip path that names nothing.
core::InputError NoSuchFile(const std::string& path) {
  return core::InputError(path, 0, "",
                          IsImageName(path) ? "no such image file" : "no such video file");
}

bool IsImageName(const std::string& name) {
  std::string ext = fs::path(name).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp" || ext == ".tif" ||
         ext == ".tiff" || ext == ".gif";
}

// A numbered name split around its last run of digits: prefix, number, its
// width, suffix ("clip", 7, 2, ".jpg" for "clip07.jpg").
struct Numbered {
  std::string prefix, suffix;
  long number = 0;
  int width = 0;
};

std::optional<Numbered> SplitNumber(const std::string& name) {
  const std::size_t dot = name.rfind('.');
  const std::size_t slash = name.rfind('/');
  std::size_t end =
      dot == std::string::npos || (slash != std::string::npos && dot < slash) ? name.size() : dot;
  std::size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(name[begin - 1]))) --begin;
  if (begin == end || end - begin > 9) return std::nullopt;
  Numbered n;
  n.prefix = name.substr(0, begin);
  n.suffix = name.substr(end);
  n.number = std::stol(name.substr(begin, end - begin));
  n.width = static_cast<int>(end - begin);
  return n;
}

std::string Join(const Numbered& n, long number) {
  std::string digits = std::to_string(number);
  if (static_cast<int>(digits.size()) < n.width)
    digits.insert(0, static_cast<std::size_t>(n.width) - digits.size(), '0');
  return n.prefix + digits + n.suffix;
}

// The names of a numbered sequence from its first, while `exists` says so.
template <typename Exists>
std::vector<std::string> FollowSequence(const Numbered& first, const Exists& exists) {
  std::vector<std::string> names;
  for (long k = first.number; exists(Join(first, k)); ++k) {
    if (static_cast<int>(names.size()) >= kMaxSequenceImages) {
      throw core::InputError(
          Join(first, k), 0, "",
          "more than " + std::to_string(kMaxSequenceImages) + " images in the sequence");
    }
    names.push_back(Join(first, k));
  }
  return names;
}

// A printf pattern with one integer conversion ("img%03d.jpg", "%d"); any
// other '%' must be "%%". Returned as the Numbered form, number unset.
std::optional<Numbered> ParsePattern(const std::string& pattern) {
  Numbered n;
  bool found = false;
  std::string* part = &n.prefix;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      *part += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      *part += '%';
      ++i;
      continue;
    }
    if (found) return std::nullopt;
    std::size_t j = i + 1;
    int width = 0;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j])) && width < 10)
      width = 10 * width + (pattern[j++] - '0');
    if (j >= pattern.size() || pattern[j] != 'd' || width > 9) return std::nullopt;
    n.width = width;
    found = true;
    part = &n.suffix;
    i = j;
  }
  if (!found) return std::nullopt;
  return n;
}

bool FileExists(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

// The image files of a folder, in numeric order: the one numbered sequence
// it holds.
std::vector<std::string> FolderSequence(const std::string& folder) {
  std::map<std::pair<std::string, std::string>, std::vector<std::pair<long, std::string>>> groups;
  std::error_code ec;
  long scanned = 0;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (++scanned > 4L * kMaxSequenceImages) break;
    const std::string name = entry.path().filename().string();
    if (!IsImageName(name) || !entry.is_regular_file(ec)) continue;
    if (const auto n = SplitNumber(name)) {
      groups[{n->prefix, n->suffix}].push_back({n->number, entry.path().string()});
    }
  }
  if (ec) throw core::InputError(folder, 0, "", "cannot list the folder: " + ec.message());
  if (groups.empty()) {
    throw core::InputError(folder, 0, "",
                           "the folder holds no numbered image (.jpg, .png, .bmp, .tif)");
  }
  if (groups.size() > 1) {
    std::string which;
    for (const auto& g : groups) which += " " + g.first.first + "N" + g.first.second;
    throw core::InputError(folder, 0, "",
                           "the folder holds " + std::to_string(groups.size()) +
                               " image sequences (" + which.substr(1) +
                               "): give the first image of one, or a pattern like img%03d.jpg");
  }
  auto& members = groups.begin()->second;
  if (static_cast<int>(members.size()) > kMaxSequenceImages) {
    throw core::InputError(folder, 0, "",
                           "more than " + std::to_string(kMaxSequenceImages) + " images");
  }
  std::sort(members.begin(), members.end());
  std::vector<std::string> names;
  for (const auto& m : members) names.push_back(m.second);
  return names;
}

// The image files of a sequence given as a path (pattern, numbered image or
// folder).
std::vector<std::string> SequenceFiles(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return FolderSequence(path);
  if (path.find('%') != std::string::npos) {
    const std::optional<Numbered> pattern = ParsePattern(path);
    if (!pattern) {
      throw core::InputError(path, 0, "",
                             "not an image pattern: expected one integer conversion like %03d or "
                             "%d (a literal % is %%)");
    }
    for (long start = 0; start < 10; ++start) {
      Numbered first = *pattern;
      first.number = start;
      if (FileExists(Join(first, start))) return FollowSequence(first, FileExists);
    }
    throw core::InputError(path, 0, "", "no image matches the pattern (numbers 0-9 tried first)");
  }
  if (!fs::exists(path, ec)) throw NoSuchFile(path);
  core::RequireRegularFile(path, "image");  // a FIFO, a device: refused before any open
  const std::optional<Numbered> n = SplitNumber(path);
  if (!n) return {path};
  return FollowSequence(*n, FileExists);
}

bool IsImageSequence(const ClipSource& source) {
  if (!source.archive.empty()) return true;
  std::error_code ec;
  return fs::is_directory(source.path, ec) || source.path.find('%') != std::string::npos ||
         IsImageName(source.path);
}

cv::VideoCapture OpenVideo(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw NoSuchFile(path);
  core::RequireRegularFile(path, "video");  // a FIFO would block FFmpeg's open forever
  cv::VideoCapture cap;
  try {
    cap.open(path, cv::CAP_FFMPEG);
  } catch (const cv::Exception& e) {
    throw core::InputError(path, 0, "", "cannot decode the video: " + e.msg);
  }
  if (!cap.isOpened()) {
    throw core::InputError(path, 0, "",
                           "cannot decode: not a video, or its header is damaged or missing (a "
                           "truncated file whose index is at the end cannot be read at all)");
  }
  return cap;
}

class VideoClip final : public Clip {
 public:
  explicit VideoClip(const std::string& path) : cap_(OpenVideo(path)), path_(path) {
    info_.width_px = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_WIDTH));
    info_.height_px = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_HEIGHT));
    const double frames = cap_.get(cv::CAP_PROP_FRAME_COUNT);
    info_.frames = frames > 0 ? static_cast<int>(std::lround(frames)) : -1;
    info_.nominal_fps = cap_.get(cv::CAP_PROP_FPS);
    info_.time_source = "container timestamps";
    if (info_.width_px <= 0 || info_.height_px <= 0) {
      throw core::InputError(path, 0, "", "the video names no image size");
    }
  }

  bool Read(Decoded& out) override {
    // The container's timestamps are read on the first frame: on the
    // decoding thread, overlapping the tracking of nothing yet, but off the
    // caller's.
    if (index_ == 0) container_times_ = ContainerFrameTimes(path_);
    bool ok = false;
    try {
      ok = cap_.read(out.bgr);
    } catch (const cv::Exception&) {
      ok = false;
    }
    if (!ok || out.bgr.empty()) return false;
    if (out.bgr.channels() == 1) cv::cvtColor(out.bgr, out.bgr, cv::COLOR_GRAY2BGR);
    out.t_s =
        FrameTime(container_times_, index_, cap_.get(cv::CAP_PROP_POS_MSEC) / 1000.0, last_t_);
    if (out.t_s) last_t_ = *out.t_s;
    ++index_;
    return true;
  }

 private:
  cv::VideoCapture cap_;
  std::string path_;
  std::vector<double> container_times_;
  int index_ = 0;
  double last_t_ = 0.0;
};

class ImageClip final : public Clip {
 public:
  explicit ImageClip(const ClipSource& source) : source_(source) {
    if (source.archive.empty()) {
      names_ = SequenceFiles(source.path);
    } else {
      zip_ = std::make_unique<core::ZipArchive>(source.archive,
                                                "Tracker bundle (.trz, a zip archive)");
      const auto exists = [this](const std::string& name) { return zip_->Find(name).has_value(); };
      if (!exists(source.path)) {
        throw core::InputError(source.Name(), 0, "", "the bundle holds no such image");
      }
      const std::optional<Numbered> n = SplitNumber(source.path);
      names_ = n ? FollowSequence(*n, exists) : std::vector<std::string>{source.path};
    }
    if (!(source.frame_interval_s > 0.0) || !std::isfinite(source.frame_interval_s)) {
      throw core::InputError(source.Name(), 0, "--fps",
                             "an image sequence has no frame times: give --fps, or a Tracker "
                             "project (--trk) whose frame interval applies");
    }
    Decoded first;
    if (!Load(0, first)) {
      throw core::InputError(
          source_.archive.empty() ? names_[0] : source_.archive + ":" + names_[0], 0, "",
          "cannot decode the image");
    }
    info_.image_sequence = true;
    info_.width_px = first.bgr.cols;
    info_.height_px = first.bgr.rows;
    info_.frames = static_cast<int>(names_.size());
    info_.nominal_fps = 1.0 / source.frame_interval_s;
    char text[160];
    std::snprintf(text, sizeof text, "frame index x %.3f ms (%s)", 1e3 * source.frame_interval_s,
                  source.interval_from.empty() ? "given" : source.interval_from.c_str());
    info_.time_source = text;
  }

  bool Read(Decoded& out) override {
    if (next_ >= names_.size()) return false;
    if (!Load(next_, out)) {
      // An image of the sequence that does not decode (empty, damaged):
      // named, not a quiet end of the clip.
      throw core::InputError(
          source_.archive.empty() ? names_[next_] : source_.archive + ":" + names_[next_], 0, "",
          "frame " + std::to_string(next_) +
              " of the sequence: cannot decode the image (empty "
              "or damaged)");
    }
    if (out.bgr.cols != info_.width_px || out.bgr.rows != info_.height_px) {
      throw core::InputError(
          source_.archive.empty() ? names_[next_] : source_.archive + ":" + names_[next_], 0, "",
          "frame " + std::to_string(next_) + " of the sequence is " + std::to_string(out.bgr.cols) +
              "x" + std::to_string(out.bgr.rows) + " pixels, its first " +
              std::to_string(info_.width_px) + "x" + std::to_string(info_.height_px) +
              ": one sequence is of one image size");
    }
    ++next_;
    return true;
  }

 private:
  bool Load(std::size_t k, Decoded& out) const {
    std::string bytes;
    if (zip_) {
      bytes = zip_->Read(*zip_->Find(names_[k]), static_cast<std::size_t>(kMaxImageBytes));
    } else {
      std::ifstream in(names_[k], std::ios::binary);
      if (!in) return false;
      bytes.resize(static_cast<std::size_t>(kMaxImageBytes) + 1);
      in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      if (in.gcount() > kMaxImageBytes) {
        throw core::InputError(names_[k], 0, "",
                               "larger than " + std::to_string(kMaxImageBytes) + " bytes");
      }
      bytes.resize(static_cast<std::size_t>(in.gcount()));
    }
    const std::string name =
        source_.archive.empty() ? names_[k] : source_.archive + ":" + names_[k];
    try {
      CheckImageHeader(std::string_view(bytes).substr(0, 256 << 10), name);
      CheckJpegIntact(bytes, name);
    } catch (const core::InputError& e) {
      throw core::InputError(e.file(), 0, "",
                             "frame " + std::to_string(k) + " of the sequence: " + e.message());
    }
    try {
      const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8UC1, bytes.data());
      out.bgr = cv::imdecode(raw, cv::IMREAD_COLOR);
    } catch (const cv::Exception&) {
      out.bgr.release();
    }
    if (out.bgr.empty()) return false;
    out.t_s = static_cast<double>(k) * source_.frame_interval_s;
    return true;
  }

  ClipSource source_;
  std::unique_ptr<core::ZipArchive> zip_;
  std::vector<std::string> names_;
  std::size_t next_ = 0;
};

}  // namespace

std::unique_ptr<Clip> OpenClip(const ClipSource& source) {
  if (IsImageSequence(source)) return std::make_unique<ImageClip>(source);
  return std::make_unique<VideoClip>(source.path);
}

ClipInfo ProbeClip(const ClipSource& source) { return OpenClip(source)->info(); }

}  // namespace crashlab::video
