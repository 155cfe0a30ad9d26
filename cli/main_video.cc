// crashlab-video: every crashlab command, the video ones included; `crashlab`
// hands it the commands that need video (cli/main.cc).
#include <csignal>

#include "cli/commands.h"
#include "core/interrupt.h"

int main(int argc, char** argv) {
  using namespace crashlab::cli;
  crashlab::core::InstallInterruptCleanup();
  // A file-size limit (ulimit -f) makes writes fail (EFBIG), like a full
  // disk, instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app;
  DescribeApp(app);
  AddSimulateCommand(app);
  AddRenderCommand(app);
  AddCalibrateCommand(app);
  AddMarkersCommand(app);
  AddTrackCommand(app);
  AddMomentumCommand(app);
  AddFitCommand(app);
  AddReconstructCommand(app);
  AddDemoCommand(app);
  return RunApp(app, argc, argv);
}
