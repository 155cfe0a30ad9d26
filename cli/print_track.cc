// PrintTrack: in crashlab-video only (it reads the tracker's summary).
#include <cstdio>
#include <filesystem>

#include "cli/print.h"
#include "pipeline/track.h"

namespace crashlab::cli {

void PrintTrack(const pipeline::TrackOutput& output, const std::string& video,
                const std::string& out, bool overlay, bool trk_out, bool quiet) {
  if (!quiet) {
    for (const std::string& note : output.notes) {
      std::fprintf(stderr, "crashlab: note: %s\n", note.c_str());
    }
  }
  for (const std::string& w : output.warnings) {
    std::fprintf(stderr, "crashlab: warning: %s\n", w.c_str());
  }
  // Gaps are reported, never filled.
  for (const video::TrackGap& g : output.result.summary.gaps) {
    std::fprintf(stderr,
                 "crashlab: warning: vehicle '%s' not found in frames %d-%d (t=%.3f-%.3f s): gap "
                 "rows in tracks.csv\n",
                 output.names[static_cast<std::size_t>(g.vehicle)].c_str(), g.first_frame,
                 g.last_frame, g.first_t_s, g.last_t_s);
  }
  if (quiet) return;
  std::printf("mode: %s%s%s\n", output.mode.c_str(), output.mode_reason.empty() ? "" : " (",
              output.mode_reason.empty() ? "" : (output.mode_reason + ")").c_str());
  std::printf("%s: %s\n", video.c_str(), output.result.summary.BriefReport().c_str());
  std::printf("wrote %s (and tracks.json)%s%s\n",
              (std::filesystem::path(out) / "tracks.csv").string().c_str(),
              overlay ? ", overlay.mp4" : "", trk_out ? ", tracks.trk (open it in Tracker)" : "");
}

}  // namespace crashlab::cli
