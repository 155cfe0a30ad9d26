// The report page of an output folder (docs/report.md): one self-contained
// HTML file, plots as inline SVG (report/svg.h), key frames as data: URIs, a
// Content-Security-Policy that lets no request leave it, every number with
// the file and field it came from. No OpenCV here: the key frames come in as
// JPEG bytes (pipeline/report.h decodes and draws them with video/).
//
// The folder's kind is found from the files it holds (FolderKinds, first
// match wins). A new kind (homework's grades, say) is one more entry in that
// table with the files that mark it and the function that writes its
// sections (report/sections.h).
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace crashlab::report {

// Every file a report reads where the folder has it, by its name in the
// folder (a demo's truth lies in "render/").
const std::vector<std::string>& KnownFiles();

// A key frame of the footage, drawn and encoded (pipeline/report.cc).
struct KeyFrame {
  std::string caption;  // "frame 57 (t = 1.900 s): the impact"
  std::string jpeg;     // JPEG bytes
  std::string source;   // where the marks come from: "tracks.csv, frame 57: u_px, v_px"
};

// What the report is made from: the folder's files (name → text, only those
// of KnownFiles that exist) and the key frames, already drawn.
struct FolderContents {
  std::string folder_name;  // shown in the title
  std::map<std::string, std::string> files;
  std::vector<KeyFrame> key_frames;
  std::vector<std::string> notes;  // shown as they are (footage not found, ...)
};

struct FolderKind {
  std::string name;                       // "reconstruct"
  std::vector<std::string> marker_files;  // all present: this kind
  std::string description;                // "footage tracked and reconstructed"
};

// The kinds, most specific first.
const std::vector<FolderKind>& FolderKinds();
// The first kind whose marker files are all `present`; throws core::InputError
// naming `folder` when none is (not an output folder of crashlab).
const FolderKind& DetectFolderKind(const std::set<std::string>& present, const std::string& folder);

// A mark to draw on a key frame: a vehicle where tracks.csv saw it, and the
// path it took in the image up to that frame.
struct FrameMark {
  std::string label;
  unsigned char rgb[3] = {0, 0, 0};
  double u_px = 0, v_px = 0;
  std::vector<std::pair<double, double>> trail_px;
};

struct KeyFramePlan {
  int frame_index = 0;
  double t_s = 0;
  std::string caption;
  std::string source;
  std::vector<FrameMark> marks;
};

// The footage the folder's tracks.json names and the frames worth showing
// (first, the impact's where reconstruction.json has one, last), with the
// marks from tracks.csv; nullopt when the folder has no tracks.json or it
// names no clip. Throws core::InputError naming the file and field for a
// malformed tracks.json, tracks.csv or reconstruction.json.
struct FootagePlan {
  std::string clip;  // as tracks.json gives it ("footage.mp4", "archive.trz:entry")
  bool image_sequence = false;
  std::vector<KeyFramePlan> frames;
};
std::optional<FootagePlan> PlanKeyFrames(const FolderContents& contents);

// The page. Throws core::InputError naming the file and field for a file that
// is not what its name says (bad JSON, a missing or mistyped field, a CSV
// without its columns). The same contents give the same bytes.
std::string ReportHtml(const FolderContents& contents);

}  // namespace crashlab::report
