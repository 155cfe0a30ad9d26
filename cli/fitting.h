// The collision fit shared by `crashlab fit`, `crashlab reconstruct` and
// `crashlab demo`: its options, and a run that writes reconstruction.json.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "estimation/reconstruction.h"

namespace crashlab::cli {

// Registers the fit-window and noise options of `crashlab fit` on `cmd`.
void AddFitOptions(CLI::App* cmd, estimation::ReconstructionOptions& options);

// Reconstructs the collision in `tracks` with the vehicles (masses, sizes)
// of `vehicles_path`, writes out/reconstruction.json and prints a summary
// unless quiet. Throws core::InputError for bad input.
estimation::Reconstruction RunFitting(const estimation::TracksFile& tracks,
                                      const std::string& vehicles_path,
                                      const estimation::ReconstructionOptions& options,
                                      const std::filesystem::path& out, bool quiet);

}  // namespace crashlab::cli
