// Simulate-and-render, shared by `crashlab render` and `crashlab demo`.
#pragma once

#include <filesystem>

#include "core/scenario.h"
#include "sim/simulation.h"
#include "video/camera.h"
#include "video/render.h"

namespace crashlab::cli {

struct RenderedScene {
  sim::SimResult fine;    // every physics step (what was rendered)
  sim::SimResult result;  // at the scenario's output rate (what trajectory.csv holds)
  video::Camera camera;
  video::RenderResult rendered;
};

// Simulates `scenario` and writes footage.mp4, camera.yaml, truth.csv,
// trajectory.csv, events.json and scenario.resolved.yaml into `out`. The
// camera is the scenario's camera block (defaults where it has none).
RenderedScene RenderScene(const core::Scenario& scenario, const video::RenderOptions& options,
                          const std::filesystem::path& out, bool quiet);

}  // namespace crashlab::cli
