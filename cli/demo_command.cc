// crashlab demo: the whole pipeline on a bundled scenario. Simulate and render
// a crash, track both vehicles in the footage, reconstruct the collision (a
// kinematic fit of the tracks, and simulation in the loop), and print what was
// recovered beside the simulator's truth.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/fitting.h"
#include "cli/rendering.h"
#include "cli/tracking.h"
#include "core/error.h"
#include "core/scenario.h"
#include "estimation/reconstruction.h"
#include "estimation/sim_fit.h"
#include "video/tracker.h"

namespace crashlab::cli {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct DemoArgs {
  std::string scenario = "datasets/scenarios/t-bone.yaml";
  std::string out = "out/demo";
  double tilt_deg = 0.0;
  bool skip_sim_fit = false;
};

std::string PlusMinus(const estimation::Estimate& e, double scale, int decimals) {
  char text[64];
  if (e.sigma) {
    std::snprintf(text, sizeof(text), "%.*f +- %.*f", decimals, e.value * scale, decimals,
                  *e.sigma * scale);
  } else {
    std::snprintf(text, sizeof(text), "%.*f", decimals, e.value * scale);
  }
  return text;
}

void RunDemo(const DemoArgs& a) {
  core::Scenario scenario = core::LoadScenario(a.scenario);
  core::CameraSpec camera = scenario.camera.value_or(core::CameraSpec{});
  camera.tilt_deg = a.tilt_deg;
  scenario.camera = camera;
  const std::filesystem::path out(a.out);

  std::printf("crashlab demo: %s (simulate -> render -> track -> reconstruct)\n",
              scenario.name.c_str());
  video::RenderOptions render;
  render.fps = camera.fps;
  render.seed = scenario.seed;
  const RenderedScene scene = RenderScene(scenario, render, out / "render", false);
  std::printf("  1. simulated and rendered: %s\n", scene.rendered.summary.BriefReport().c_str());

  TrackArgs track;
  track.video = (out / "render" / "footage.mp4").string();
  track.camera = (out / "render" / "camera.yaml").string();
  track.vehicles = a.scenario;
  bool all_tagged = true;
  for (const auto& v : scenario.vehicles) all_tagged = all_tagged && v.marker.aruco_id >= 0;
  track.mode = all_tagged ? "aruco" : "color";
  track.out = a.out;
  track.quiet = true;
  const TrackingOutput tracked = RunTracking(track);
  std::printf("  2. tracked (%s mode): %s\n", track.mode.c_str(),
              tracked.result.summary.BriefReport().c_str());

  const estimation::TracksFile tracks = estimation::ParseTracksCsv(
      video::TracksCsv(tracked.names, tracked.result), (out / "tracks.csv").string());
  FittingArgs fitting;
  fitting.simulation.enabled = !a.skip_sim_fit;
  fitting.simulation.fit_restitution = true;
  fitting.simulation.start_speed = "cruising";
  fitting.simulation.exposure_s = render.exposure_s;  // the footage's motion blur
  const FittingOutput fitted = RunFitting(tracks, a.scenario, fitting, out, true);
  const estimation::Reconstruction& rec = fitted.reconstruction;
  const std::optional<estimation::SimFitResult>& sim_fit = fitted.simulation;
  std::printf("  3. reconstructed from the tracks: %s\n",
              (out / "reconstruction.json").string().c_str());
  if (sim_fit) {
    std::printf("  4. simulation in the loop: %d simulations, rms residual %.2f mm: %s\n",
                sim_fit->simulations, 1e3 * sim_fit->rms_residual_m,
                (out / "simulation_fit.json").string().c_str());
  }

  // Truth: the simulator's state at the first frame, and its impact report.
  const std::size_t n = scenario.vehicles.size();
  std::printf("\n%-26s %12s %22s %22s\n", "", "true", "fit of the tracks", "simulation in loop");
  for (std::size_t v = 0; v < n; ++v) {
    const auto& s0 = scene.fine.trajectory[v];
    const std::string& name = scenario.vehicles[v].name;
    const estimation::VehicleReconstruction* r = nullptr;
    for (const auto& rv : rec.vehicles) {
      if (rv.name == name) r = &rv;
    }
    const estimation::SimFitVehicle* f = nullptr;
    if (sim_fit) {
      for (const auto& fv : sim_fit->vehicles) {
        if (fv.name == name) f = &fv;
      }
    }
    std::printf("%-26s %12.4f %22s %22s\n", (name + " initial speed [m/s]").c_str(),
                std::hypot(s0.vx_mps, s0.vy_mps),
                r ? PlusMinus(r->initial.speed_mps, 1.0, 4).c_str() : "-",
                f ? PlusMinus(f->speed_mps, 1.0, 4).c_str() : "-");
    std::printf("%-26s %12.3f %22s %22s\n", (name + " initial heading [deg]").c_str(),
                s0.heading_rad * kRadToDeg,
                r ? PlusMinus(r->initial.heading_rad, kRadToDeg, 3).c_str() : "-",
                f ? PlusMinus(f->heading_rad, kRadToDeg, 3).c_str() : "-");
  }
  if (!scene.result.collisions.empty()) {
    const core::ContactEvent& e = scene.result.collisions.front();
    std::printf("%-26s %12.3f %22.3f %22s\n", "impact time [s]", e.t_s, rec.impact.t_s, "-");
    const std::string window = rec.impact.restitution_of_window ? " *" : "";
    std::printf("%-26s %12.3f %22s %22s\n", "restitution", e.restitution,
                (PlusMinus(rec.impact.restitution, 1.0, 3) + window).c_str(),
                sim_fit && sim_fit->impact_restitution
                    ? PlusMinus(*sim_fit->impact_restitution, 1.0, 3).c_str()
                    : "-");
    if (!window.empty()) {
      std::printf(
          "  * of the post-impact window, where the robots stay together: not the "
          "rebound's\n");
    }
  }
  for (const auto& w : rec.warnings) std::printf("warning (fit): %s\n", w.c_str());
  if (sim_fit) {
    for (const auto& w : sim_fit->warnings)
      std::printf("warning (simulation fit): %s\n", w.c_str());
  }
  std::printf("\nfiles: %s/{render/, tracks.csv, reconstruction.json%s}\n", a.out.c_str(),
              sim_fit ? ", simulation_fit.json" : "");
}

}  // namespace

void AddDemoCommand(CLI::App& app) {
  auto a = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "The whole pipeline on a bundled scenario: simulate, render, track, reconstruct; print "
      "the recovered initial speeds, headings and impact beside the truth");
  cmd->add_option("--scenario", a->scenario, "Scenario to stage")->capture_default_str();
  cmd->add_option("--out", a->out, "Output directory")->capture_default_str();
  cmd->add_option("--tilt-deg", a->tilt_deg, "Camera tilt from straight down [deg]")
      ->capture_default_str();
  cmd->add_flag("--skip-simulation-fit", a->skip_sim_fit,
                "Leave out simulation in the loop (the slowest step, ~10 s)");
  cmd->callback([a] { RunDemo(*a); });
}

}  // namespace crashlab::cli
