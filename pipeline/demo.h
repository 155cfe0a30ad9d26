// crashlab demo: the whole pipeline on a bundled scenario. Simulate and
// render a crash, track both vehicles in the footage, reconstruct the
// collision (a kinematic fit of the tracks, and simulation in the loop).
#pragma once

#include <string>

#include "core/scenario.h"
#include "pipeline/fit.h"
#include "pipeline/progress.h"
#include "pipeline/render.h"
#include "pipeline/report.h"
#include "pipeline/track.h"

namespace crashlab::pipeline {

// The name the bundled T-bone scenario goes by (its path in the source tree);
// the demo runs it from wherever crashlab runs, compiled in.
inline constexpr const char* kBundledDemoScenario = "datasets/scenarios/t-bone.yaml";

struct DemoOptions {
  // A scenario file; empty or kBundledDemoScenario: the bundled T-bone.
  std::string scenario;
  std::string out = "out/demo";
  double tilt_deg = 0.0;  // camera tilt from straight down [deg]
  bool simulation_fit = true;
  void Check() const;
};

struct DemoOutput {
  core::Scenario scenario;  // as staged (with the demo's camera)
  RenderedScene scene;      // the truth: the simulation, and the footage
  std::string mode;         // the tracking mode used
  TrackOutput tracked;
  FitOutput fitted;
  ReportOutput report;  // the folder's page, written after the rest is committed
};

// Runs every stage into options.out ({render/, tracks.csv,
// reconstruction.json, motion.csv, simulation_fit.json}), committed together,
// then writes its page (report.html).
DemoOutput Demo(const DemoOptions& options, const Progress& progress);

}  // namespace crashlab::pipeline
