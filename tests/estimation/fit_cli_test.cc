// `crashlab fit` end to end on a simulated crash: the reconstruction against
// the simulator's own impact report (events.json).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../e2e/e2e_util.h"

namespace crashlab::e2e {
namespace {

namespace fs = std::filesystem;

TEST(FitCli, ReconstructsTheSimulatedTBone) {
  const fs::path sim = TempDir("fit_sim"), out = TempDir("fit_out");
  ASSERT_EQ(
      RunCrashlab("simulate datasets/scenarios/t-bone.yaml -q --out " + sim.string()).exit_code, 0);
  const RunResult r =
      RunCrashlab("fit " + (sim / "trajectory.csv").string() +
                  " --vehicles datasets/scenarios/t-bone.yaml --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rec = nlohmann::json::parse(ReadFile(out / "reconstruction.json"));
  const auto events = nlohmann::json::parse(ReadFile(sim / "events.json"));
  ASSERT_FALSE(events["collisions"].empty());
  const auto& truth = events["collisions"][0];
  const auto& impact = rec["impact"];
  std::printf(
      "t-bone: impact %.4f s (simulator %.4f s); delta-v red %.3f blue %.3f m/s "
      "(simulator, impulsive phase only: %.3f / %.3f); restitution %.3f (simulator %.3f); "
      "momentum residual %.1f%% of the impulse\n",
      impact["t_s"].get<double>(), truth["t_s"].get<double>(),
      impact["delta_v_mps"]["red"]["value"].get<double>(),
      impact["delta_v_mps"]["blue"]["value"].get<double>(),
      truth["delta_v_mps"]["red"].get<double>(), truth["delta_v_mps"]["blue"].get<double>(),
      impact["restitution"]["value"].get<double>(), truth["restitution"].get<double>(),
      100.0 * impact["momentum_residual_relative"].get<double>());
  // The impact time to one output sample (10 ms).
  EXPECT_NEAR(impact["t_s"].get<double>(), truth["t_s"].get<double>(), 0.011);
  // Velocities just before the impact: the simulator's centre-of-mass velocity.
  for (const char* name : {"red", "blue"}) {
    const auto& pre = rec["vehicles"][name]["pre_impact"];
    const auto& before = truth["before"][name];
    EXPECT_NEAR(pre["vx_mps"]["value"].get<double>(), before["vx_mps"].get<double>(), 0.005)
        << name;
    EXPECT_NEAR(pre["vy_mps"]["value"].get<double>(), before["vy_mps"].get<double>(), 0.005)
        << name;
    EXPECT_NEAR(rec["vehicles"][name]["initial"]["t_s"].get<double>(), 0.0, 1e-9);
  }
  // The start pose and speed; t-bone.yaml starts both robots cruising: red
  // (love) at 0.42452 m/s, blue (constant PWM) at 0.33555 m/s, trajectory.csv's
  // first rows. Blue's model is exact (measured: 1e-7); red's within 0.1 %:
  // its integer PWM, which the model sees only on average (measured: 0.06 %).
  EXPECT_NEAR(rec["vehicles"]["red"]["initial"]["x_m"]["value"].get<double>(), -0.8, 0.01);
  EXPECT_NEAR(rec["vehicles"]["blue"]["initial"]["y_m"]["value"].get<double>(), -0.78, 0.01);
  EXPECT_NEAR(rec["vehicles"]["red"]["initial"]["speed_mps"]["value"].get<double>(), 0.42452,
              0.0004);
  EXPECT_NEAR(rec["vehicles"]["blue"]["initial"]["speed_mps"]["value"].get<double>(), 0.33555,
              0.00001);
  // The robots keep pushing after the impact, and the fit says that its
  // restitution is the post-impact window's, not the rebound's.
  bool says_window = false;
  for (const auto& w : rec["warnings"]) {
    says_window =
        says_window || w.get<std::string>().find("not the rebound's") != std::string::npos;
  }
  EXPECT_TRUE(says_window) << r.output;
  EXPECT_TRUE(impact["restitution_of_window"].get<bool>());
  // A whole scenario makes the Braitenberg model a candidate before the impact.
  for (const char* name : {"red", "blue"}) {
    const std::string why = rec["vehicles"][name]["model_selection"]["pre_impact"];
    EXPECT_NE(why.find("(Braitenberg, 4)"), std::string::npos) << why;
  }
  // Delta-v over the fit windows. The post-impact window (0.15 s) sees the
  // collision pulse and then the motors pushing the pair on, which undo
  // part of the pulse's change as the window goes on. So the window's Δv
  // (a line, or the parabola BIC may pick, run back to the impact) lies
  // between the simulator's own change over the window (the mean velocity
  // of trajectory.csv's noise-free positions across it, minus the velocity
  // just before) and the pulse's Δv, which the pushing has not yet eroded:
  // asserted with 5 % either side for the fit's extrapolation (measured:
  // red 0.187 between 0.131 and 0.2375, blue 0.166 against 0.169 and 0.2375).
  std::map<std::string, std::vector<std::array<double, 3>>> rows;  // t, x, y
  {
    std::istringstream in(ReadFile(sim / "trajectory.csv"));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::istringstream fields(line);
      for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
      rows[f[1]].push_back({std::stod(f[0]), std::stod(f[2]), std::stod(f[3])});
    }
  }
  const double t_impact = impact["t_s"].get<double>();
  for (const char* name : {"red", "blue"}) {
    const auto& track = rows[name];
    std::array<double, 3> first{}, last{};
    bool have = false;
    for (const auto& r : track) {
      if (r[0] <= t_impact || r[0] > t_impact + 0.15 + 1e-9) continue;
      if (!have) first = r;
      last = r;
      have = true;
    }
    ASSERT_TRUE(have) << name;
    const double vx = (last[1] - first[1]) / (last[0] - first[0]);
    const double vy = (last[2] - first[2]) / (last[0] - first[0]);
    const auto& before = truth["before"][name];
    const double window_dv =
        std::hypot(vx - before["vx_mps"].get<double>(), vy - before["vy_mps"].get<double>());
    const double dv = impact["delta_v_mps"][name]["value"].get<double>();
    std::printf(
        "%s: delta-v over the windows %.4f m/s; the simulator's over the same window %.4f, "
        "its pulse's %.4f\n",
        name, dv, window_dv, truth["delta_v_mps"][name].get<double>());
    const double pulse_dv = truth["delta_v_mps"][name].get<double>();
    EXPECT_GT(dv, 0.95 * std::min(window_dv, pulse_dv)) << name;
    EXPECT_LT(dv, 1.05 * std::max(window_dv, pulse_dv)) << name;
  }
  // Restitution of the window: the simulator has the pair in contact
  // through the whole post-impact window (contact_end_s), so their centres
  // close at about 0 after it: a restitution near 0, within 0.05 (the
  // accuracy a teacher grades against) or 3 of its sigmas.
  ASSERT_GT(truth["contact_end_s"].get<double>(), t_impact + 0.15);
  const double e = impact["restitution"]["value"].get<double>();
  const double e_sigma = impact["restitution"]["sigma"].get<double>();
  EXPECT_LT(std::abs(e), std::max(0.05, 3.0 * e_sigma)) << e << " +- " << e_sigma;
}

TEST(FitCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = TempDir("fit_bad");
  WriteFile(dir / "tracks.csv", "t_s,vehicle,x_m,y_m\n0,red,0,0\n0.1,purple,0,0\n");
  const RunResult r =
      RunCrashlab("fit " + (dir / "tracks.csv").string() +
                  " --vehicles datasets/scenarios/t-bone.yaml --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("tracks.csv:3: vehicle: no vehicle named 'purple'"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "reconstruction.json"));
}

// Values that once crashed `crashlab fit` (a segmentation fault in the
// covariance's SVD for a noise sigma of 1e-200 m, from the flag or the
// tracks' sigma_m; an abort on an internal check for --exposure-ms nan) are
// bad input: exit code 2, the field named, nothing written.
TEST(FitCli, ValuesThatCrashedAreBadInput) {
  const fs::path dir = TempDir("fit_crashers");
  const fs::path sim = dir / "sim";
  ASSERT_EQ(
      RunCrashlab("simulate datasets/scenarios/t-bone.yaml -q --out " + sim.string()).exit_code, 0);
  const std::string trajectory = (sim / "trajectory.csv").string();
  const std::string rest =
      " --vehicles datasets/scenarios/t-bone.yaml --out " + (dir / "out").string();

  const RunResult noise = RunCrashlab("fit " + trajectory + " --noise-sigma-m 1e-200" + rest);
  EXPECT_EQ(noise.exit_code, 2) << noise.output;
  EXPECT_NE(noise.output.find("fit.noise_sigma_m: expected 0"), std::string::npos) << noise.output;

  // The trajectory with a sigma_m column of 1e-200 m.
  std::istringstream rows(ReadFile(sim / "trajectory.csv"));
  std::string line, tiny;
  for (int n = 0; std::getline(rows, line); ++n)
    tiny += line + (n == 0 ? ",sigma_m\n" : ",1e-200\n");
  WriteFile(dir / "tracks.csv", tiny);
  const RunResult column = RunCrashlab("fit " + (dir / "tracks.csv").string() + rest);
  EXPECT_EQ(column.exit_code, 2) << column.output;
  EXPECT_NE(column.output.find("tracks.csv:2: sigma_m: expected 0 (not given)"), std::string::npos)
      << column.output;

  const RunResult exposure =
      RunCrashlab("fit " + trajectory + " --simulation-fit --exposure-ms nan" + rest);
  EXPECT_EQ(exposure.exit_code, 2) << exposure.output;
  EXPECT_NE(exposure.output.find("--exposure-ms: expected a finite number in [0, 1000], got nan"),
            std::string::npos)
      << exposure.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "reconstruction.json"));
}

// --simulation-fit on the simulator's own trajectory (noise-free, 100 Hz):
// simulation_fit.json beside reconstruction.json, the starts recovered.
TEST(FitCli, SimulationFitRecoversTheTBoneStarts) {
  const fs::path sim = TempDir("fit_simfit_sim"), out = TempDir("fit_simfit_out");
  ASSERT_EQ(
      RunCrashlab("simulate datasets/scenarios/t-bone.yaml -q --out " + sim.string()).exit_code, 0);
  const RunResult r = RunCrashlab("fit " + (sim / "trajectory.csv").string() +
                                  " --vehicles datasets/scenarios/t-bone.yaml --simulation-fit "
                                  "--starts 1 --out " +
                                  out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("simulation in the loop ("), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(out / "reconstruction.json"));
  const auto fit = nlohmann::json::parse(ReadFile(out / "simulation_fit.json"));
  // Truth: the trajectory's rows at t = 0 (t_s,vehicle,x_m,y_m,heading_deg,vx_mps,vy_mps,...).
  std::istringstream rows(ReadFile(sim / "trajectory.csv"));
  std::string line;
  std::getline(rows, line);  // header
  for (int i = 0; i < 2 && std::getline(rows, line); ++i) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    ASSERT_GE(f.size(), 7u) << line;
    const std::string& name = f[1];
    const double speed = std::hypot(std::stod(f[5]), std::stod(f[6]));
    const double heading = std::stod(f[4]);
    const auto& v = fit["vehicles"][name];
    ASSERT_TRUE(v.contains("supply_v")) << "auto start speed: the t-bone's robots cruise";
    const double fitted_speed = v["speed_mps"]["value"].get<double>();
    const double fitted_heading = v["heading_deg"]["value"].get<double>();
    std::printf("%s: start speed %.4f m/s (true %.4f), heading %.3f deg (true %.3f)\n",
                name.c_str(), fitted_speed, speed, fitted_heading, heading);
    // The simulator's own noise-free tracks: far inside #4's 1 % and 0.5 deg.
    EXPECT_NEAR(fitted_speed, speed, 0.002 * speed) << name;
    EXPECT_NEAR(fitted_heading, heading, 0.1) << name;
    EXPECT_GT(v["speed_mps"]["sigma"].get<double>(), 0.0) << name;
  }
  EXPECT_GT(fit["observations"].get<int>(), 100);
  EXPECT_LT(fit["rms_residual_m"].get<double>(), 0.001);

  // Rerun into the same directory without --simulation-fit: the old
  // simulation_fit.json goes, rather than sit beside the new reconstruction
  // as if it were of its tracks.
  const RunResult again =
      RunCrashlab("fit " + (sim / "trajectory.csv").string() +
                  " --vehicles datasets/scenarios/t-bone.yaml --out " + out.string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_TRUE(fs::exists(out / "reconstruction.json"));
  EXPECT_FALSE(fs::exists(out / "simulation_fit.json"));
  EXPECT_NE(again.output.find("removed"), std::string::npos) << again.output;
}

TEST(FitCli, SimulationFitNeedsAWholeScenario) {
  const fs::path dir = TempDir("fit_simfit_bad");
  const fs::path sim = dir / "sim";
  ASSERT_EQ(
      RunCrashlab("simulate datasets/scenarios/t-bone.yaml -q --out " + sim.string()).exit_code, 0);
  // Robots described by a vehicles-only file: their drive is not in it.
  WriteFile(dir / "vehicles.yaml",
            "vehicles:\n  - {name: red, body: robot}\n  - {name: blue, body: robot}\n");
  const RunResult r = RunCrashlab("fit " + (sim / "trajectory.csv").string() + " --vehicles " +
                                  (dir / "vehicles.yaml").string() + " --simulation-fit --out " +
                                  (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("vehicles.yaml:2: body: 'red' is a robot"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("simulation in the loop needs a whole scenario"), std::string::npos)
      << r.output;
  // Nothing is written, not even the kinematic reconstruction.
  EXPECT_FALSE(fs::exists(dir / "out" / "reconstruction.json"));
  EXPECT_FALSE(fs::exists(dir / "out" / "simulation_fit.json"));

  const RunResult flag = RunCrashlab("fit " + (sim / "trajectory.csv").string() +
                                     " --vehicles datasets/scenarios/t-bone.yaml "
                                     "--fit-restitution --out " +
                                     (dir / "out").string());
  EXPECT_EQ(flag.exit_code, 2) << flag.output;
  EXPECT_NE(flag.output.find("--fit-restitution requires --simulation-fit"), std::string::npos)
      << flag.output;
}

}  // namespace
}  // namespace crashlab::e2e
