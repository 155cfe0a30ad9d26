// The crashlab subcommands. Each Add*Command registers its flags on the app
// and the callback that runs it; the callbacks only parse, call the library
// and print.
#pragma once

#include <CLI/CLI.hpp>

namespace crashlab::cli {

void AddSimulateCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddCalibrateCommand(CLI::App& app);
void AddMarkersCommand(CLI::App& app);
void AddTrackCommand(CLI::App& app);
void AddMomentumCommand(CLI::App& app);
void AddFitCommand(CLI::App& app);
void AddReconstructCommand(CLI::App& app);
void AddDemoCommand(CLI::App& app);

}  // namespace crashlab::cli
