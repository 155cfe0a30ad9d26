#include "video/trz.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/output_dir.h"
#include "core/zip_archive.h"

namespace crashlab::video {
namespace fs = std::filesystem;
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool IsImagePath(const std::string& name) {
  const std::string ext = Lower(fs::path(name).extension().string());
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp" || ext == ".tif" ||
         ext == ".tiff" || ext == ".gif";
}

// A video inside the bundle, copied to a temporary file (FFmpeg reads files);
// removed when the last holder lets go, or on an interrupt.
std::shared_ptr<const std::string> Extract(const core::ZipArchive& zip, long index,
                                           const std::string& entry) {
  static std::atomic<int> counter{0};
  // The entry's extension (FFmpeg may go by it), made safe: it is the user's.
  const std::string ext = fs::path(entry).extension().string();
  const fs::path file =
      fs::temp_directory_path() /
      ("crashlab-trz-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) +
       (ext.size() > 1 ? "." + core::SafeFileName(ext.substr(1)) : std::string()));
  core::RegisterTemporaryPath(file.string());
  auto holder =
      std::shared_ptr<const std::string>(new std::string(file.string()), [](const std::string* p) {
        std::error_code ec;
        fs::remove(*p, ec);
        core::ReleaseTemporaryPath(*p);
        delete p;
      });
  const std::string bytes = zip.Read(index, std::size_t{512} << 20);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    throw core::InputError(file.string(), 0, "",
                           "cannot write the bundle's video to a temporary file");
  }
  return holder;
}

}  // namespace

bool IsTrzPath(const std::string& path) {
  return Lower(fs::path(path).extension().string()) == ".trz";
}

TrzBundle OpenTrz(const std::string& path, const TrkOptions& options) {
  const core::ZipArchive zip(path, "Tracker bundle (.trz, a zip archive)");
  TrzBundle bundle;
  std::vector<std::string> projects;
  for (const std::string& name : zip.Names()) {
    if (Lower(fs::path(name).extension().string()) == ".trk") projects.push_back(name);
  }
  if (projects.empty()) {
    throw core::InputError(path, 0, "", "the bundle holds no Tracker project (.trk)");
  }
  bundle.trk_entry = projects.front();
  if (projects.size() > 1) {
    bundle.note =
        path + " holds " + std::to_string(projects.size()) + " projects; using " + bundle.trk_entry;
  }
  const std::string source = path + ":" + bundle.trk_entry;
  const std::string text = zip.Read(*zip.Find(bundle.trk_entry), kMaxTrkBytes);
  bundle.project = ParseTrk(text, source, options);
  bundle.trk_text = text;
  const std::string& named = bundle.project.video_path;
  if (named.empty()) throw core::InputError(source, 0, "video", "the project names no clip");
  const fs::path entry =
      (fs::path(bundle.trk_entry).parent_path() / fs::path(named)).lexically_normal();
  const std::string entry_name = entry.generic_string();
  if (entry.is_absolute() || entry_name.rfind("..", 0) == 0) {
    throw core::InputError(source, 0, "video",
                           "the clip '" + named + "' lies outside the bundle's folders");
  }
  const std::optional<long> index = zip.Find(entry_name);
  if (!index) {
    throw core::InputError(source, 0, "video",
                           "the project names '" + named + "', which the bundle does not hold");
  }
  if (IsImagePath(entry_name)) {
    bundle.clip.archive = path;
    bundle.clip.path = entry_name;
    bundle.clip.frame_interval_s = bundle.project.delta_t_s;
    bundle.clip.interval_from = "the bundle's .trk";
  } else {
    bundle.extracted = Extract(zip, *index, entry_name);
    bundle.clip.path = *bundle.extracted;
  }
  return bundle;
}

}  // namespace crashlab::video
