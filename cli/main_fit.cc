// crashlab-fit: the commands that need estimation (Ceres) but no video;
// `crashlab` hands it `fit` and `momentum` (cli/main.cc).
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
  AddMomentumCommand(app);
  AddFitCommand(app);
  return RunApp(app, argc, argv);
}
