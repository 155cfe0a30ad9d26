// crashlab render: a scenario simulated and rendered to footage.mp4, with its
// camera.yaml, truth.csv and the simulation's files.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/output_dir.h"
#include "core/scenario.h"
#include "pipeline/progress.h"
#include "sim/simulation.h"
#include "video/camera.h"
#include "video/render.h"

namespace crashlab::pipeline {

struct RenderOptions {
  std::string scenario;  // scenario file
  std::string out;       // output folder
  // The scenario's camera block, overridden where given.
  std::optional<int> width_px, height_px;
  std::optional<double> fps, tilt_deg, camera_height_m, fov_deg;
  std::vector<double> distortion;  // k1,k2,p1,p2[,k3]; empty: the scenario's
  video::RenderOptions render;     // fps and seed come from the scenario
  // Throws core::InputError naming the flag for a value out of range.
  void Check() const;
};

struct RenderedScene {
  sim::SimResult fine;    // every physics step (what was rendered)
  sim::SimResult result;  // at the scenario's output rate (what trajectory.csv holds)
  video::Camera camera;
  video::RenderResult rendered;
};

// Simulates `scenario` and stages footage.mp4, camera.yaml, truth.csv,
// trajectory.csv, events.json and scenario.resolved.yaml in `out` (under
// `prefix`, "" or a subfolder such as "render/"). The camera
// is the scenario's camera block (defaults where it has none). Throws
// core::InputError when the footage cannot be written whole (a full disk).
RenderedScene RenderScene(const core::Scenario& scenario, const video::RenderOptions& options,
                          const std::string& source, core::OutputDir& out,
                          const std::string& prefix, const Progress& progress);

struct RenderOutput {
  core::Scenario scenario;  // with the flags' camera settings
  RenderedScene scene;
};

// Loads the scenario, applies the flags (checked like the file's fields),
// renders into options.out, committed.
RenderOutput Render(const RenderOptions& options, const Progress& progress);

}  // namespace crashlab::pipeline
