// Tracker bundles (.trz): a zip archive holding a Tracker project (.trk) and
// the clip it names (an image sequence, or a video file), exactly as teachers
// download Tracker's sample experiments.
#pragma once

#include <memory>
#include <string>

#include "video/clip.h"
#include "video/trk.h"

namespace crashlab::video {

struct TrzBundle {
  std::string trk_entry;  // the project's name in the archive
  TrkProject project;     // read from the archive; source "bundle.trz:name.trk"
  std::string trk_text;   // the project as written
  // The clip the project names: images read from the archive as they are
  // needed (frame interval: the project's), or a video extracted to a
  // temporary file that lives as long as `extracted`.
  ClipSource clip;
  std::shared_ptr<const std::string> extracted;
  std::string note;  // what was chosen, when there was a choice ("" otherwise)
};

// True for a path ending in .trz (any case).
bool IsTrzPath(const std::string& path);

// Opens a bundle. Throws core::InputError naming the archive (and the entry)
// when it is not a zip, holds no .trk, the project is malformed (LoadTrk's
// errors), names no clip or one the archive does not hold, or names a path
// outside the archive's folders.
TrzBundle OpenTrz(const std::string& path, const TrkOptions& options = {});

}  // namespace crashlab::video
