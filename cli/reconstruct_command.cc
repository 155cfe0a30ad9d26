// crashlab reconstruct VIDEO ...: track, then fit, into one output folder.
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/print.h"
#include "cli/progress.h"
#include "pipeline/reconstruct.h"

namespace crashlab::cli {

void AddReconstructCommand(CLI::App& app) {
  struct Args {
    pipeline::ReconstructOptions options;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = AddSubcommand(app, "reconstruct");
  AddTrackOptions(cmd, a->options.track);
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->add_flag("--no-report{false}", a->options.report,
                "Do not write the folder's page (report.html; by default it is written, as by "
                "crashlab report)");
  AddFitOptions(cmd, a->options.fit);
  cmd->callback([a] {
    pipeline::ReconstructOutput output;
    {
      ProgressBars bars(a->quiet);
      output = pipeline::Reconstruct(a->options, bars.Callback());
    }
    const pipeline::TrackOptions& t = a->options.track;
    PrintTrack(output.tracked, t.video, t.out, t.overlay, t.trk_out, a->quiet);
    if (!a->quiet) PrintFit(output.fitted, t.out, output.tracked.warnings);
    if (output.report && !a->quiet) {
      std::printf("page: %s (open it in a browser)\n", output.report->path.c_str());
    }
    if (!output.report_error.empty()) {
      std::fprintf(stderr, "crashlab: warning: the page was not written: %s\n",
                   output.report_error.c_str());
    }
  });
}

}  // namespace crashlab::cli
