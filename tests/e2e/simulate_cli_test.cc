// The crashlab executable, end to end: outputs, determinism, bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/scenario.h"
#include "e2e_util.h"

namespace crashlab::e2e {
namespace {

namespace fs = std::filesystem;

TEST(SimulateCli, WritesTheThreeOutputsWithTheDocumentedColumns) {
  const fs::path out = TempDir("sim_out");
  const RunResult r = RunCrashlab("simulate datasets/scenarios/t-bone.yaml --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = ReadFile(out / "trajectory.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t_s,vehicle,x_m,y_m,heading_deg,vx_mps,vy_mps,omega_dps,pwm_left,pwm_right,"
            "sensor_left,sensor_right");
  const std::string events = ReadFile(out / "events.json");
  for (const char* key :
       {"\"collisions\"", "\"before\"", "\"after\"", "\"delta_v_mps\"", "\"pdof_deg\"",
        "\"restitution\"", "\"impulse_Ns\"", "\"energy_lost_J\"", "\"point_m\"", "\"normal\""}) {
    EXPECT_NE(events.find(key), std::string::npos) << key;
  }
  EXPECT_TRUE(fs::exists(out / "scenario.resolved.yaml"));
}

TEST(SimulateCli, RerunIsByteIdentical) {
  const fs::path a = TempDir("sim_a"), b = TempDir("sim_b");
  ASSERT_EQ(RunCrashlab("simulate datasets/scenarios/t-bone.yaml -q --out " + a.string()).exit_code,
            0);
  ASSERT_EQ(RunCrashlab("simulate datasets/scenarios/t-bone.yaml -q --out " + b.string()).exit_code,
            0);
  for (const char* f : {"trajectory.csv", "events.json", "scenario.resolved.yaml"}) {
    EXPECT_EQ(ReadFile(a / f), ReadFile(b / f)) << f;
  }
}

TEST(SimulateCli, ResolvedScenarioReproducesTheRun) {
  const fs::path a = TempDir("sim_r1"), b = TempDir("sim_r2");
  ASSERT_EQ(RunCrashlab("simulate datasets/scenarios/t-bone.yaml -q --out " + a.string()).exit_code,
            0);
  ASSERT_EQ(
      RunCrashlab("simulate " + (a / "scenario.resolved.yaml").string() + " -q --out " + b.string())
          .exit_code,
      0);
  for (const char* f : {"trajectory.csv", "events.json", "scenario.resolved.yaml"}) {
    EXPECT_EQ(ReadFile(a / f), ReadFile(b / f)) << f;
  }
}

TEST(SimulateCli, EveryBundledScenarioRunsAndCrashes) {
  for (const auto& entry : fs::directory_iterator("datasets/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    // lamp-robot has one robot: it runs, but has nothing to crash into.
    const bool crash = core::LoadScenario(entry.path().string()).vehicles.size() >= 2;
    const fs::path out = TempDir("sim_bundled");
    const RunResult r = RunCrashlab("simulate " + entry.path().string() + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 0) << entry.path() << "\n" << r.output;
    const std::string events = ReadFile(out / "events.json");
    if (crash) {
      EXPECT_NE(events.find("\"t_s\""), std::string::npos) << entry.path() << ": no collision";
    }
  }
}

struct BadInput {
  const char* what;
  const char* from;
  const char* to;
  const char* message;  // part of what stderr must say, with line and field
};

TEST(SimulateCli, BadInputExitsTwoAndWritesNothing) {
  const std::string good = ReadFile("datasets/scenarios/t-bone.yaml");
  const BadInput cases[] = {
      {"unknown key", "    mass_kg: 0.6\n", "    mass_kg: 0.6\n    wheelz: 2\n",
       "vehicles[0].wheelz: unknown key"},
      {"wrong type", "duration_s: 4.0", "duration_s: four", "duration_s: expected a number"},
      {"missing field", "duration_s: 4.0\n", "", "duration_s: missing required number"},
      {"negative mass", "mass_kg: 0.6", "mass_kg: -0.6",
       "vehicles[0].mass_kg: expected a number in [0.001, 1000]"},
      {"zero duration", "duration_s: 4.0", "duration_s: 0", "duration_s: expected a number > 0"},
      {"overlap", "{x_m: 0.0, y_m: -0.78,", "{x_m: -0.8, y_m: 0.05,", "overlaps vehicle 'red'"},
      {"light inside", "[{x_m: 1.5, y_m: 0.1,", "[{x_m: -0.8, y_m: 0.0,", "inside vehicle 'red'"},
  };
  for (const BadInput& c : cases) {
    std::string text = good;
    const auto pos = text.find(c.from);
    ASSERT_NE(pos, std::string::npos) << c.what;
    text.replace(pos, std::string(c.from).size(), c.to);
    const fs::path dir = TempDir("bad_in");
    const fs::path scenario = dir / "bad.yaml";
    WriteFile(scenario, text);
    const fs::path out = dir / "out";
    const RunResult r = RunCrashlab("simulate " + scenario.string() + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << c.what << "\n" << r.output;
    EXPECT_NE(r.output.find(scenario.string() + ":"), std::string::npos) << c.what << "\n"
                                                                         << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.what << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.what << ": output written";
  }
}

TEST(SimulateCli, MissingScenarioFileAndBadFlags) {
  const fs::path out = TempDir("bad_flags") / "out";
  RunResult r = RunCrashlab("simulate /nonexistent.yaml --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/nonexistent.yaml: cannot open"), std::string::npos) << r.output;
  r = RunCrashlab("simulate datasets/scenarios/t-bone.yaml");
  EXPECT_EQ(r.exit_code, 2) << "missing --out";
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace crashlab::e2e
