// The crashlab subcommands. Each Add*Command registers its flags on the app
// and the callback that runs it; a callback fills the pipeline stage's
// options, calls it once and prints its result (cli/print.h).
//
// Three executables share them, each loading only the libraries its commands
// need: `crashlab` runs `simulate` and hands every other command to the
// executable beside it that holds it (CommandInfo::executable), so a command
// starts as fast as its libraries allow.
#pragma once

#include <CLI/CLI.hpp>
#include <string_view>

namespace crashlab::cli {

struct CommandInfo {
  const char* name;
  const char* description;
  // The executable that runs it: "crashlab" (core and sim only: starts in a
  // few milliseconds), "crashlab-fit" (also estimation, Ceres) or
  // "crashlab-video" (every command: OpenCV, FFmpeg).
  const char* executable;
};

// Every command, in the order --help lists them.
const CommandInfo* FindCommand(std::string_view name);
extern const CommandInfo kCommands[];
extern const int kCommandCount;

// A subcommand of `app` named `name`, with its description from kCommands.
CLI::App* AddSubcommand(CLI::App& app, std::string_view name);

// Parses and runs; returns the exit code. Bad input (core::InputError, a
// flag CLI11 rejects) gives 2, an internal error or any other exception 1
// with the command being run; never an abort.
int RunApp(CLI::App& app, int argc, char** argv);

// The app's name and description, the same in every executable.
void DescribeApp(CLI::App& app);

// What each executable does first, before any thread starts: interrupts clean
// up staged outputs (core/interrupt.h), and a file-size limit (ulimit -f)
// makes writes fail (EFBIG), like a full disk, instead of killing the process.
void PrepareProcess();

// The first half of PrepareProcess, for `crashlab` before it hands a command
// on by execv: SIGINT, SIGTERM and SIGHUP blocked (they wait, pending, for
// the cleanup thread the next executable starts) and SIGXFSZ ignored.
void BlockInterrupts();

void AddSimulateCommand(CLI::App& app);
void AddMomentumCommand(CLI::App& app);
void AddFitCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddCalibrateCommand(CLI::App& app);
void AddMarkersCommand(CLI::App& app);
void AddTrackCommand(CLI::App& app);
void AddReconstructCommand(CLI::App& app);
void AddDemoCommand(CLI::App& app);
void AddIdentifyCommand(CLI::App& app);
void AddExperimentCommand(CLI::App& app);
void AddReportCommand(CLI::App& app);
void AddHomeworkCommand(CLI::App& app);
void AddBatchCommand(CLI::App& app);
void AddMergeCommand(CLI::App& app);
void AddSweepCommand(CLI::App& app);

}  // namespace crashlab::cli
