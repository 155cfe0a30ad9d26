// The tracking pipeline shared by `crashlab track` and `crashlab reconstruct`:
// its options, and a run that writes tracks.csv (and overlay.mp4).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "video/tracker.h"

namespace crashlab::cli {

struct TrackArgs {  // every option of `crashlab track`
  std::string video;
  std::string camera;
  std::string trk;
  std::string trk_unit;
  std::string vehicles;
  std::string mode = "color";
  int count = 0;  // 0: as many as vehicles
  std::string out;
  bool overlay = false;
  bool quiet = false;
};

// Registers the options of `crashlab track` (video, --camera/--trk, --vehicles,
// --mode, --count, --out, --overlay, --quiet) on `cmd`.
void AddTrackOptions(CLI::App* cmd, TrackArgs& args);

struct TrackingOutput {
  std::vector<std::string> names;  // vehicle names, in the vehicles file's order
  video::TrackResult result;
};

// Validates everything, tracks, maps to the floor and writes tracks.csv (and
// overlay.mp4) into args.out; prints the gaps and a summary unless quiet.
// Throws core::InputError for bad input, and after writing the tracks for a
// truncated video.
TrackingOutput RunTracking(const TrackArgs& args);

}  // namespace crashlab::cli
