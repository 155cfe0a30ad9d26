// crashlab report DIR: one self-contained HTML page of an output folder,
// DIR/report.html (docs/report.md). The page is written by report/ (plots as
// inline SVG, no request may leave it); this stage reads the folder's files,
// draws the key frames of the footage its tracks.json names (video/), and
// writes the page atomically.
#pragma once

#include <string>
#include <vector>

namespace crashlab::pipeline {

struct ReportOptions {
  std::string folder;  // the output folder (simulate, track, fit, reconstruct, identify, demo)
  // Key frames wider than this are scaled down [px], 64..4096.
  int frame_width_px = 640;

  // Throws core::InputError naming the field: no folder, a width out of range.
  void Check() const;
};

struct ReportOutput {
  std::string path;  // DIR/report.html
  std::string kind;  // the folder's kind (report::FolderKinds)
  std::vector<std::string> files_read;
  int key_frames = 0;
  std::vector<std::string> notes;  // what the page lacks and why (footage not found, ...)
};

// Throws core::InputError naming the file and field, before anything is
// written, when DIR is not a folder, holds none of the files of a kind, or a
// file is not what its name says (corrupt JSON, a missing field, a CSV without
// its columns). Footage that cannot be found or decoded is not an error: the
// page says so (ReportOutput::notes) and has no key frames.
ReportOutput Report(const ReportOptions& options);

}  // namespace crashlab::pipeline
