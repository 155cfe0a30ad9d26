// crashlab-video: every crashlab command, the video ones included; `crashlab`
// hands it the commands that need video (cli/main.cc).
#include "cli/commands.h"

int main(int argc, char** argv) {
  using namespace crashlab::cli;
  PrepareProcess();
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
  AddIdentifyCommand(app);
  AddExperimentCommand(app);
  AddReportCommand(app);
  AddHomeworkCommand(app);
  AddBatchCommand(app);
  AddSweepCommand(app);
  AddMergeCommand(app);
  return RunApp(app, argc, argv);
}
