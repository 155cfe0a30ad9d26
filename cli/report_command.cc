// crashlab report DIR [--frame-width PX] [-q]
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "pipeline/report.h"

namespace crashlab::cli {

void AddReportCommand(CLI::App& app) {
  struct Args {
    pipeline::ReportOptions options;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = AddSubcommand(app, "report");
  cmd->footer(
      "DIR is an output folder of simulate, render, track, fit, reconstruct, identify or demo; "
      "its kind is found from the files it holds. The page has the paths on the floor (fitted "
      "states with 95 % ellipses), speed against time with the fits' 95 % intervals, the impact "
      "(momentum before and after, direction of force, contact point), key frames of the "
      "footage tracks.json names with the tracked marks drawn in, and the results with their "
      "sigmas and warnings; every number names the file and field it is from. Self-contained: "
      "no script, and its Content-Security-Policy lets no request leave it. See docs/report.md.");
  cmd->add_option("DIR", a->options.folder, "The output folder; report.html is written into it")
      ->required();
  cmd->add_option("--frame-width", a->options.frame_width_px,
                  "Key frames wider than this are scaled down [px] (default 640)");
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->callback([a] {
    const pipeline::ReportOutput out = pipeline::Report(a->options);
    for (const std::string& note : out.notes) std::fprintf(stderr, "note: %s\n", note.c_str());
    if (a->quiet) return;
    std::printf("%s folder: %zu file(s) read, %d key frame(s)\nwrote %s\n", out.kind.c_str(),
                out.files_read.size(), out.key_frames, out.path.c_str());
  });
}

}  // namespace crashlab::cli
