// Tracks back to Tracker: crashlab's tracks written as point-mass tracks into
// a copy of a Tracker project, so that a teacher opens them in Tracker beside
// the hand marks (`crashlab track ... --trk-out`, docs/tracking.md).
#pragma once

#include <string>
#include <vector>

#include "video/tracker.h"
#include "video/trk.h"

namespace crashlab::video {

// The project `xml_text` (read from `source`, already checked by ParseTrk as
// `project`) with one PointMass track per vehicle added to its tracks, named
// "crashlab NAME", in the layout Tracker writes: a point per found row, in
// Tracker's pixels of the project's frame size (the video's `video_width_px`
// x `video_height_px` scaled back). `video_path`, when not empty, replaces
// the clip's path (so that the copy finds the video from where it is
// written). The project's own tracks and settings are kept. Throws
// core::InputError naming `source` when the text has no tracks collection.
std::string TrkWithTracks(const std::string& xml_text, const std::string& source,
                          const TrkProject& project, const std::vector<std::string>& names,
                          const TrackResult& result, int video_width_px, int video_height_px,
                          const std::string& video_path);

}  // namespace crashlab::video
