// crashlab track CLIP --camera|--trk ... --vehicles FILE --out DIR, and the
// track options that `reconstruct` shares.
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/print.h"
#include "cli/progress.h"
#include "pipeline/track.h"

namespace crashlab::cli {

void AddTrackOptions(CLI::App* cmd, pipeline::TrackOptions& o, bool with_io) {
  if (with_io) {
    cmd->add_option("video", o.video,
                    "The footage: a video file (times from its container), an image sequence "
                    "(img%03d.jpg, the first numbered image, or a folder of them) or a Tracker "
                    "bundle (.trz, which brings its own --trk)")
        ->required();
  }
  cmd->add_option("--fps", o.fps,
                  "Image sequences: frames per second (default: the Tracker project's frame "
                  "interval)");
  cmd->add_option("--camera", o.camera, "Camera model (OpenCV FileStorage YAML, camera.yaml)");
  cmd->add_option("--trk", o.trk,
                  "Tracker project (.trk) whose calibration maps pixels to the floor");
  cmd->add_option(
      "--trk-mass-unit", o.trk_mass_unit,
      "Mass unit (g or kg) of the Tracker project's masses, to use them for vehicles whose file "
      "gives no mass_kg (without it they are not used: they have no unit)");
  cmd->add_option(
      "--trk-unit", o.trk_unit,
      "Length unit of the .trk's coordinates when the file names none (m, cm, mm, in, ft, ...)");
  if (with_io) {
    cmd->add_option("--vehicles", o.vehicles,
                    "Scenario or vehicles-only YAML: names, markers (colour or ArUco id) and "
                    "heights (the marker plane)")
        ->required();
  }
  cmd->add_option("--mode", o.mode,
                  "auto (default): chosen from the vehicles file, said in the summary; color: a "
                  "marker colour per vehicle; aruco: an ArUco tag (DICT_4X4_50, marker.aruco_id) "
                  "per vehicle, which also gives its heading; appearance: objects followed by "
                  "their looks, each found by its own colour or none; motion: unmarked moving "
                  "silhouettes against the median background")
      ->check(CLI::IsMember({"auto", "color", "aruco", "appearance", "motion"}));
  cmd->add_option("--init", o.init,
                  "Appearance mode: a vehicle's position NAME:u,v (pixels, in the first frame) "
                  "or NAME:u,v@FRAME (in that 0-based frame; it is followed from there on); "
                  "repeat per vehicle; default: found in the first frame where it is whole, by "
                  "its colour (or its difference from the background) and size");
  cmd->add_option_function<std::vector<std::string>>(
         "--init-from-trk",
         [&o](const std::vector<std::string>& tracks) {
           o.init_from_trk = true;
           for (const std::string& t : tracks) {
             if (!t.empty()) o.init_from_trk_tracks.push_back(t);  // a bare flag gives ""
           }
         },
         "Appearance mode: start each vehicle at the first hand mark (in whichever frame) of "
         "the Tracker project's track of its name (by default only tracks marked from frame "
         "0); or, with VEHICLE=TRACK (repeat per vehicle: --init-from-trk 'A=mass A'), of the "
         "track named so; the vehicles without such a track are found")
      ->expected(0, 1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->type_name("[VEHICLE=TRACK]");
  cmd->add_option("--count", o.count,
                  "Motion mode: number of moving objects (default: the vehicles' count)")
      ->check(CLI::Range(1, 6));
  if (with_io) {
    cmd->add_option("--out", o.out, "Output directory (created if missing)")->required();
  }
  cmd->add_flag("--overlay", o.overlay, "Also write overlay.mp4 with the detections drawn");
  cmd->add_flag("--trk-out", o.trk_out,
                "Also write tracks.trk: the Tracker project (--trk or the .trz's) with crashlab's "
                "tracks added as point masses (\"crashlab NAME\"), to open in Tracker beside the "
                "hand marks");
}

void AddTrackCommand(CLI::App& app) {
  struct Args {
    pipeline::TrackOptions options;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = AddSubcommand(app, "track");
  AddTrackOptions(cmd, a->options);
  cmd->add_flag("--keep-truncated", a->options.keep_truncated,
                "A clip cut short or damaged part-way: keep the tracks up to the failure "
                "(flagged 'truncated'), exit 0 with a warning (otherwise exit 2, nothing written)");
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->callback([a] {
    pipeline::TrackOutput output;
    {
      ProgressBars bars(a->quiet);
      output = pipeline::Track(a->options, bars.Callback());
    }
    PrintTrack(output, a->options.video, a->options.out, a->options.overlay, a->options.trk_out,
               a->quiet);
    if (output.result.summary.truncated) {
      std::fprintf(stderr,
                   "crashlab: warning: %s: %s; the tracks up to it are kept, flagged "
                   "'truncated'\n",
                   a->options.video.c_str(), output.result.summary.truncation.c_str());
    }
  });
}

}  // namespace crashlab::cli
