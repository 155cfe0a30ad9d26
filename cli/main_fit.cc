// crashlab-fit: the commands that need estimation (Ceres) but no video;
// `crashlab` hands it `fit` and `momentum` (cli/main.cc).
#include "cli/commands.h"

int main(int argc, char** argv) {
  using namespace crashlab::cli;
  PrepareProcess();
  CLI::App app;
  DescribeApp(app);
  AddSimulateCommand(app);
  AddMomentumCommand(app);
  AddFitCommand(app);
  return RunApp(app, argc, argv);
}
