// What the commands print: the results of the pipeline's stages, in words.
#pragma once

#include <string>
#include <vector>

#include "pipeline/fit.h"
#include "pipeline/simulate.h"

namespace crashlab::pipeline {
struct TrackOutput;
}

namespace crashlab::cli {

// The simulation's summary, what `pwm: auto` chose, the start speeds the
// motors will not hold (on stderr), and every contact with the speeds at it.
void PrintSimulation(const pipeline::SimulateOutput& output);

// What `pwm: auto` chose (stdout) and the staging warnings (stderr).
void PrintStaging(const std::vector<sim::StagingNote>& staging);

// The reconstruction (and the simulation fit): impact, each vehicle, the
// warnings but those `printed` already (the tracker's, by PrintTrack); `out`
// is the output folder.
void PrintFit(const pipeline::FitOutput& output, const std::string& out,
              const std::vector<std::string>& printed = {});

// The tracking's summary; notes and gaps go to stderr (printed even when
// quiet, as warnings).
void PrintTrack(const pipeline::TrackOutput& output, const std::string& video,
                const std::string& out, bool overlay, bool trk_out, bool quiet);

}  // namespace crashlab::cli
