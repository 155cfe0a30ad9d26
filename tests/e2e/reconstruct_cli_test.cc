// crashlab reconstruct on the real air-table footage: both pucks' speeds
// before and after the impact, with uncertainties, and the momentum balance
// (equal masses). The pucks glide freely after the impact, so the fit after it
// may span 0.3 s (the default, 0.15 s, suits robots that keep pushing).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/units.h"
#include "e2e_util.h"

namespace crashlab::e2e {
namespace {

namespace fs = std::filesystem;
const fs::path kReal = "datasets/real/pucks_collide";

// `crashlab reconstruct` on the real clip with its Tracker calibration.
RunResult ReconstructPucks(const std::string& options, const fs::path& out) {
  return RunCrashlab("reconstruct " + fs::absolute(kReal / "videos/PucksCollide.mp4").string() +
                     " --trk " + fs::absolute(kReal / "PucksCollide.trk").string() +
                     " --trk-unit cm --vehicles datasets/vehicles/pucks.yaml " + options +
                     " --out " + out.string());
}

TEST(ReconstructCli, RealPucksBalanceMomentum) {
  const fs::path out = TempDir("pucks");
  const RunResult r = ReconstructPucks("--post-window-s 0.3", out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out / "tracks.csv"));
  const auto j = nlohmann::json::parse(ReadFile(out / "reconstruction.json"));
  // The pucks fly apart: their restitution is the rebound's, no warning.
  EXPECT_FALSE(j["impact"]["restitution_of_window"].get<bool>());
  for (const auto& w : j["warnings"]) {
    EXPECT_EQ(w.get<std::string>().find("not the rebound's"), std::string::npos) << w;
  }
  double px_before = 0, py_before = 0, px_after = 0, py_after = 0;
  for (const char* name : {"blue", "red"}) {
    const auto& v = j["vehicles"][name];
    // Each an estimate {value, sigma, interval_95} (docs/formats.md).
    const double before = v["pre_impact"]["speed_mps"]["value"];
    const double after = v["post_impact"]["speed_mps"]["value"];
    const double sb = v["pre_impact"]["speed_mps"]["sigma"];
    const double sa = v["post_impact"]["speed_mps"]["sigma"];
    const double hb = core::RadFromDeg(v["pre_impact"]["heading_deg"]["value"]);
    const double ha = core::RadFromDeg(v["post_impact"]["heading_deg"]["value"]);
    std::printf(
        "%s puck: before %.4f +- %.4f m/s at %.1f deg, after %.4f +- %.4f m/s at %.1f deg\n", name,
        before, sb, core::DegFromRad(hb), after, sa, core::DegFromRad(ha));
    // Pucks from a vehicles-only file: no Braitenberg model, and the reason says so.
    const std::string why = v["model_selection"]["pre_impact"];
    EXPECT_NE(why.find("braitenberg not fitted: the vehicles file is not a whole scenario"),
              std::string::npos)
        << why;
    EXPECT_GT(before, 0.2);
    EXPECT_GT(after, 0.2);
    EXPECT_GT(sb, 0.0);
    EXPECT_LT(sb, 0.05);
    EXPECT_GT(sa, 0.0);
    EXPECT_LT(sa, 0.05);
    px_before += before * std::cos(hb);
    py_before += before * std::sin(hb);
    px_after += after * std::cos(ha);
    py_after += after * std::sin(ha);
  }
  // Equal masses: the sum of the velocities is conserved on an air table.
  const double imbalance =
      std::hypot(px_after - px_before, py_after - py_before) / std::hypot(px_before, py_before);
  const double restitution = j["impact"]["restitution"]["value"];
  std::printf(
      "momentum (per unit mass) before (%.4f, %.4f), after (%.4f, %.4f) m/s: imbalance "
      "%.1f %% of the total; residual %.1f %% of the impulse; restitution %.3f +- %.3f\n",
      px_before, py_before, px_after, py_after, 100 * imbalance,
      100 * double(j["impact"]["momentum_residual_relative"]), restitution,
      double(j["impact"]["restitution"]["sigma"]));
  EXPECT_LT(imbalance, 0.05);
  EXPECT_GT(restitution, 0.3);  // air pucks bounce
  EXPECT_LT(restitution, 1.05);
}

// Simulation in the loop needs a whole scenario; reconstruct says so before
// tracking, and writes nothing.
TEST(ReconstructCli, SimulationFitWithAVehiclesOnlyFileFailsBeforeTracking) {
  const fs::path out = TempDir("pucks_simfit");
  const RunResult r = ReconstructPucks("--simulation-fit", out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("simulation in the loop needs a whole scenario"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out / "tracks.csv"));
  EXPECT_FALSE(fs::exists(out / "reconstruction.json"));
}

}  // namespace
}  // namespace crashlab::e2e
