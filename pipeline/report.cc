// crashlab report (pipeline/report.h).
#include "pipeline/report.h"

#include <filesystem>
#include <set>
#include <system_error>

#include "core/error.h"
#include "core/input_file.h"
#include "core/output_dir.h"
#include "report/report.h"
#include "video/key_frames.h"

namespace crashlab::pipeline {
namespace fs = std::filesystem;
namespace {

// Where the clip a tracks.json names is now: as written (absolute, or from
// where the tracking ran), else inside the folder by its trailing path
// components ("out/demo/render/footage.mp4" is DIR/render/footage.mp4 once
// the folder has moved). An image-sequence pattern is found by its folder.
std::optional<fs::path> Locate(const std::string& written, const fs::path& folder) {
  const fs::path p(written);
  auto exists = [](const fs::path& c) {
    std::error_code ec;
    const bool pattern = c.filename().string().find('%') != std::string::npos;
    return pattern ? fs::is_directory(c.parent_path().empty() ? "." : c.parent_path(), ec)
                   : fs::exists(c, ec);
  };
  if (exists(p)) return p;
  std::vector<fs::path> parts(p.begin(), p.end());
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (parts[k] == "/" || parts[k].empty()) continue;
    fs::path candidate = folder;
    for (std::size_t i = k; i < parts.size(); ++i) candidate /= parts[i];
    if (exists(candidate)) return candidate;
  }
  return std::nullopt;
}

// The clip of the plan: a file, an image sequence, or an image in a Tracker
// bundle ("archive.trz:entry"); nullopt with a note when it is not found.
std::optional<video::ClipSource> ClipOf(const report::FootagePlan& plan, const fs::path& folder,
                                        std::vector<std::string>& notes) {
  video::ClipSource clip;
  std::string file = plan.clip;
  const std::size_t trz = plan.clip.find(".trz:");
  if (trz != std::string::npos) {
    file = plan.clip.substr(0, trz + 4);
    clip.path = plan.clip.substr(trz + 5);
  }
  const std::optional<fs::path> found = Locate(file, folder);
  if (!found) {
    notes.push_back("The footage tracks.json names (" + plan.clip +
                    ") is not there, nor in this folder: the page has no key frames.");
    return std::nullopt;
  }
  (trz != std::string::npos ? clip.archive : clip.path) = found->string();
  // Frames are matched by index, not time: any interval reads the sequence.
  clip.frame_interval_s = 1.0;
  clip.interval_from = "crashlab report (frames by index)";
  return clip;
}

std::vector<report::KeyFrame> DrawKeyFrames(const report::FolderContents& contents,
                                            const fs::path& folder, int width_px,
                                            std::vector<std::string>& notes) {
  const std::optional<report::FootagePlan> plan = report::PlanKeyFrames(contents);
  if (!plan) return {};
  const std::optional<video::ClipSource> clip = ClipOf(*plan, folder, notes);
  if (!clip) return {};
  std::vector<video::KeyFrameRequest> requests;
  for (const report::KeyFramePlan& k : plan->frames) {
    video::KeyFrameRequest r;
    r.frame_index = k.frame_index;
    for (const report::FrameMark& m : k.marks) {
      video::DrawnMark d;
      d.label = m.label;
      std::copy(std::begin(m.rgb), std::end(m.rgb), d.rgb);
      d.u_px = m.u_px;
      d.v_px = m.v_px;
      d.trail_px = m.trail_px;
      r.marks.push_back(d);
    }
    requests.push_back(r);
  }
  std::vector<std::string> jpegs;
  try {
    video::KeyFramesOptions options;
    options.max_width_px = width_px;
    jpegs = video::KeyFramesJpeg(*clip, requests, options);
  } catch (const core::InputError& e) {
    notes.push_back(std::string("The footage could not be read (") + e.what() +
                    "): the page has no key frames.");
    return {};
  }
  std::vector<report::KeyFrame> frames;
  for (std::size_t i = 0; i < jpegs.size(); ++i) {
    if (jpegs[i].empty()) {
      notes.push_back("The footage ends before frame " +
                      std::to_string(plan->frames[i].frame_index) + ": that key frame is missing.");
      continue;
    }
    frames.push_back({plan->frames[i].caption, jpegs[i], plan->frames[i].source});
  }
  return frames;
}

}  // namespace

void ReportOptions::Check() const {
  if (folder.empty()) throw core::InputError("", 0, "DIR", "give the output folder to report on");
  if (frame_width_px < 64 || frame_width_px > 4096) {
    throw core::InputError("", 0, "--frame-width", "expected a width in [64, 4096] pixels");
  }
}

ReportOutput Report(const ReportOptions& options) {
  options.Check();
  const fs::path folder(options.folder);
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw core::InputError(options.folder, 0, "DIR", "not a folder");
  }
  report::FolderContents contents;
  contents.folder_name = folder.lexically_normal().filename().empty()
                             ? folder.lexically_normal().parent_path().filename().string()
                             : folder.lexically_normal().filename().string();
  ReportOutput output;
  for (const std::string& name : report::KnownFiles()) {
    const fs::path path = folder / name;
    if (!fs::is_regular_file(path, ec)) continue;
    contents.files[name] = core::ReadInputFile(path.string(), name);
    output.files_read.push_back(name);
  }
  std::set<std::string> present;
  for (const auto& [name, text] : contents.files) present.insert(name);
  output.kind = report::DetectFolderKind(present, options.folder).name;
  std::string html;
  try {
    contents.key_frames = DrawKeyFrames(contents, folder, options.frame_width_px, output.notes);
    contents.notes = output.notes;
    html = report::ReportHtml(contents);
  } catch (const core::InputError& e) {
    // The folder's own files are named by their names in it: say where it is.
    if (e.file().empty() || fs::path(e.file()).is_absolute()) throw;
    throw core::InputError((folder / e.file()).string(), e.line(), e.field(), e.message());
  }
  output.path = (folder / "report.html").string();
  output.key_frames = static_cast<int>(contents.key_frames.size());
  core::WriteOutputFile(output.path, html, "DIR");
  return output;
}

}  // namespace crashlab::pipeline
