// crashlab track VIDEO --camera|--trk ... --vehicles FILE --out DIR, and the
// track options that `reconstruct` shares.
#include <memory>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/print.h"
#include "cli/progress.h"
#include "pipeline/track.h"

namespace crashlab::cli {

void AddTrackOptions(CLI::App* cmd, pipeline::TrackOptions& o) {
  cmd->add_option("video", o.video, "Video file (time from its container timestamps)")->required();
  cmd->add_option("--camera", o.camera, "Camera model (OpenCV FileStorage YAML, camera.yaml)");
  cmd->add_option("--trk", o.trk,
                  "Tracker project (.trk) whose calibration maps pixels to the floor");
  cmd->add_option(
      "--trk-unit", o.trk_unit,
      "Length unit of the .trk's coordinates when the file names none (m, cm, mm, in, ft, ...)");
  cmd->add_option("--vehicles", o.vehicles,
                  "Scenario or vehicles-only YAML: names, markers (colour or ArUco id) and "
                  "heights (the marker plane)")
      ->required();
  cmd->add_option("--mode", o.mode,
                  "color: a marker colour per vehicle; aruco: an ArUco tag (DICT_4X4_50, "
                  "marker.aruco_id) per vehicle, which also gives its heading; motion: unmarked "
                  "moving objects")
      ->check(CLI::IsMember({"color", "aruco", "motion"}));
  cmd->add_option("--count", o.count,
                  "Motion mode: number of moving objects (default: the vehicles' count)")
      ->check(CLI::Range(1, 6));
  cmd->add_option("--out", o.out, "Output directory (created if missing)")->required();
  cmd->add_flag("--overlay", o.overlay, "Also write overlay.mp4 with the detections drawn");
}

void AddTrackCommand(CLI::App& app) {
  struct Args {
    pipeline::TrackOptions options;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = AddSubcommand(app, "track");
  AddTrackOptions(cmd, a->options);
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->callback([a] {
    pipeline::TrackOutput output;
    {
      ProgressBars bars(a->quiet);
      output = pipeline::Track(a->options, bars.Callback());
    }
    PrintTrack(output, a->options.video, a->options.out, a->options.overlay, a->quiet);
  });
}

}  // namespace crashlab::cli
