// crashlab: forensic analysis of robot car crashes. See README.md.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "cli/commands.h"
#include "core/error.h"

int main(int argc, char** argv) {
  CLI::App app{
      "crashlab: stage, film, track and reconstruct crashes between two Braitenberg robots.\n"
      "Run 'crashlab COMMAND --help' for a command's options."};
  app.require_subcommand(1);
  crashlab::cli::AddSimulateCommand(app);
  crashlab::cli::AddRenderCommand(app);
  crashlab::cli::AddCalibrateCommand(app);
  crashlab::cli::AddMarkersCommand(app);
  crashlab::cli::AddTrackCommand(app);
  crashlab::cli::AddMomentumCommand(app);
  crashlab::cli::AddFitCommand(app);
  crashlab::cli::AddReconstructCommand(app);
  crashlab::cli::AddDemoCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : crashlab::core::kExitBadInput;
  } catch (const crashlab::core::InputError& e) {
    std::fprintf(stderr, "crashlab: error: %s\n", e.what());
    return crashlab::core::kExitBadInput;
  }
  return 0;
}
