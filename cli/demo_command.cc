// crashlab demo: the whole pipeline on a bundled scenario, and what was
// recovered printed beside the simulator's truth.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/progress.h"
#include "core/estimate.h"
#include "core/units.h"
#include "pipeline/demo.h"

namespace crashlab::cli {
namespace {

// An estimate in a column of the table: "0.4323 +- 0.0013", to the digits
// its sigma supports (core/estimate.h).
std::string PlusMinus(const estimation::Estimate& e, double scale = 1.0) {
  return core::FormatEstimate(e, scale, -1, /*ascii=*/true);
}

// A number without a sigma in a column of the table.
std::string Fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

void PrintDemo(const pipeline::DemoOutput& output, const pipeline::DemoOptions& options) {
  const std::filesystem::path out(options.out);
  const estimation::Reconstruction& rec = output.fitted.reconstruction;
  const std::optional<estimation::SimFitResult>& sim_fit = output.fitted.simulation;
  std::printf("crashlab demo: %s (simulate -> render -> track -> reconstruct)\n",
              output.scenario.name.c_str());
  std::printf("  1. simulated and rendered: %s\n",
              output.scene.rendered.summary.BriefReport().c_str());
  std::printf("  2. tracked (%s mode): %s\n", output.mode.c_str(),
              output.tracked.result.summary.BriefReport().c_str());
  std::printf("  3. reconstructed from the tracks: %s\n",
              (out / "reconstruction.json").string().c_str());
  if (sim_fit) {
    std::printf("  4. simulation in the loop: %d simulations, rms residual %.2f mm: %s\n",
                sim_fit->simulations, 1e3 * sim_fit->rms_residual_m,
                (out / "simulation_fit.json").string().c_str());
  }

  // Truth: the simulator's state at the first frame, and its impact report.
  const std::size_t n = output.scenario.vehicles.size();
  std::printf("\n%-26s %12s %22s %22s\n", "", "true", "fit of the tracks", "simulation in loop");
  for (std::size_t v = 0; v < n; ++v) {
    const auto& s0 = output.scene.fine.trajectory[v];
    const std::string& name = output.scenario.vehicles[v].name;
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
                std::hypot(s0.vx_mps, s0.vy_mps), r ? PlusMinus(r->initial.speed_mps).c_str() : "-",
                f ? PlusMinus(f->speed_mps).c_str() : "-");
    std::printf("%-26s %12.3f %22s %22s\n", (name + " initial heading [deg]").c_str(),
                s0.heading_rad * core::kDegPerRad,
                r ? PlusMinus(r->initial.heading_rad, core::kDegPerRad).c_str() : "-",
                f ? PlusMinus(f->heading_rad, core::kDegPerRad).c_str() : "-");
  }
  if (!output.scene.result.collisions.empty() && rec.impact) {
    const core::ContactEvent& e = output.scene.result.collisions.front();
    const estimation::ImpactEstimate& im = *rec.impact;
    const estimation::CollisionPulseEstimate* pulse = im.pulse ? &*im.pulse : nullptr;
    auto row = [](const std::string& what, double truth, int decimals, const std::string& fit,
                  const std::string& loop) {
      std::printf("%-26s %12.*f %22s %22s\n", what.c_str(), decimals, truth, fit.c_str(),
                  loop.c_str());
    };
    row("impact time [s]", e.t_s, 3, Fixed(im.t_s, 3), pulse ? Fixed(pulse->t_s, 3) : "-");
    for (int k = 0; k < 2; ++k) {
      const std::string& name = output.scenario.vehicles[e.vehicles[k]].name;
      int fit_k = -1, loop_k = -1;
      for (int i = 0; i < 2; ++i) {
        if (rec.vehicles[i].name == name) fit_k = i;
        if (pulse && pulse->vehicles[i] == name) loop_k = i;
      }
      row(name + " delta-v [m/s]", e.delta_v_mps[k], 4,
          fit_k >= 0 ? PlusMinus(im.delta_v_mps[fit_k]) + " w" : "-",
          loop_k >= 0 ? PlusMinus(pulse->delta_v_mps[loop_k]) : "-");
      row(name + " PDOF [deg]", e.pdof_rad[k] * core::kDegPerRad, 1,
          fit_k >= 0 ? Fixed(core::DegFromRad(im.pdof_rad[fit_k]), 1) + " w" : "-",
          loop_k >= 0 ? PlusMinus(pulse->pdof_rad[loop_k], core::kDegPerRad) : "-");
    }
    row("impulse [N s]", e.impulse_ns, 4, PlusMinus(im.impulse_ns) + " w",
        pulse ? PlusMinus(pulse->impulse_ns) : "-");
    const std::string window = im.restitution_of_window ? " *" : " w";
    row("restitution", e.restitution, 3, PlusMinus(im.restitution) + window,
        sim_fit && sim_fit->impact_restitution ? PlusMinus(*sim_fit->impact_restitution) : "-");
    std::printf(
        "  true: the simulator's collision pulse (events.json); w: over the fit windows either "
        "side, so the drive and floor forces in the post-impact window are in it\n");
    if (im.restitution_of_window) {
      std::printf(
          "  * of the post-impact window, where the robots stay together: not the "
          "rebound's\n");
    }
    std::printf("  verdict (%s): %s\n",
                im.pulse ? "kinetic energy and restitution from the simulation in the loop, "
                           "momentum from the fit of the tracks"
                         : "fit of the tracks",
                im.verdict.c_str());
  }
  for (const auto& w : rec.warnings) std::printf("warning (fit): %s\n", w.c_str());
  if (sim_fit) {
    for (const auto& w : sim_fit->warnings)
      std::printf("warning (simulation fit): %s\n", w.c_str());
  }
  std::printf("\nfiles: %s/{render/, tracks.csv, tracks.json, reconstruction.json, motion.csv%s}\n",
              options.out.c_str(), sim_fit ? ", simulation_fit.json" : "");
  std::printf("page: %s (open it in a browser)\n", output.report.path.c_str());
}

}  // namespace

void AddDemoCommand(CLI::App& app) {
  auto a = std::make_shared<pipeline::DemoOptions>();
  CLI::App* cmd = AddSubcommand(app, "demo");
  cmd->add_option("--scenario", a->scenario,
                  "Scenario to stage (default: the bundled T-bone, compiled in)");
  cmd->add_option("--out", a->out, "Output directory")->capture_default_str();
  cmd->add_option("--tilt-deg", a->tilt_deg, "Camera tilt from straight down [deg]")
      ->capture_default_str();
  cmd->add_flag(
      "--skip-simulation-fit", [a](int64_t n) { a->simulation_fit = n == 0; },
      "Leave out simulation in the loop (the slowest step, ~10 s)");
  cmd->callback([a] {
    pipeline::DemoOutput output;
    {
      ProgressBars bars(false);
      output = pipeline::Demo(*a, bars.Callback());
    }
    PrintDemo(output, *a);
  });
}

}  // namespace crashlab::cli
