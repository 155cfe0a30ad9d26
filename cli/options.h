// Flags shared by several commands, registered onto the pipeline's options.
#pragma once

#include <CLI/CLI.hpp>

#include "pipeline/fit.h"

namespace crashlab::pipeline {
struct TrackOptions;
}

namespace crashlab::cli {

// A number that is finite and within [lo, hi] (CLI11's Range lets NaN through).
CLI::Validator FiniteRange(double lo, double hi);

// The options of `crashlab fit` (fit windows, noise, simulation in the loop).
void AddFitOptions(CLI::App* cmd, pipeline::FitOptions& options);

// The options of `crashlab track` (video, --camera/--trk, --vehicles, --mode,
// --count, --out, --overlay); without `with_io`, all but the video, the
// vehicles file and the output folder (a command that names those itself).
void AddTrackOptions(CLI::App* cmd, pipeline::TrackOptions& options, bool with_io = true);

}  // namespace crashlab::cli
