// crashlab identify and crashlab experiment from the command line: a
// simulated robot's program identified from its trajectory, the designed
// experiment written, and bad input (no lamps, an unknown controller in a
// hypothesis, a track of a vehicle the scenario lacks) refused with exit 2
// and nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/scenario.h"
#include "core/tracks.h"
#include "tests/e2e/e2e_util.h"

namespace crashlab::e2e {
namespace {
namespace fs = std::filesystem;

// The class's copy (no program: it is the question) and the teacher's (the
// program the footage is staged with).
const std::string kScenario = fs::absolute("datasets/scenarios/lamp-robot.yaml").string();
const std::string kTeacher = fs::absolute("datasets/scenarios/lamp-robot-teacher.yaml").string();

// The lamp robot simulated under `controller`: its trajectory.csv.
fs::path Simulated(const fs::path& dir, const std::string& controller) {
  std::string yaml = ReadFile(kTeacher);
  yaml.replace(yaml.find("controller: love"), 16, "controller: " + controller);
  WriteFile(dir / "staged.yaml", yaml);
  const RunResult r = RunCrashlab("simulate " + (dir / "staged.yaml").string() + " --out " +
                                  (dir / "sim").string() + " -q");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir / "sim" / "trajectory.csv";
}

// Identified with the class's copy of the scenario, which names no program.
TEST(IdentifyCli, NamesTheProgramOfASimulatedRobot) {
  EXPECT_EQ(ReadFile(kScenario).find("controller:"), std::string::npos);
  const fs::path dir = TempDir("identify_cli");
  const fs::path tracks = Simulated(dir, "explorer");
  WriteFile(dir / "guess.yaml", "name: Ana's guess\ncontroller: love\n");
  const RunResult r =
      RunCrashlab("identify " + tracks.string() + " --scenario " + kScenario + " --hypothesis " +
                  (dir / "guess.yaml").string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("best: explorer"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("your hypothesis Ana's guess"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(ReadFile(dir / "out" / "identify.json"));
  EXPECT_EQ(ReadFile(dir / "out" / "tracks.csv"), ReadFile(tracks));  // for its report's plots
  ASSERT_EQ(j["vehicles"].size(), 1u);
  const auto& v = j["vehicles"][0];
  EXPECT_EQ(v["best"], "explorer");
  double total = 0.0;
  for (const auto& h : v["ranking"]) total += h["weight"].get<double>();
  EXPECT_NEAR(total, 1.0, 1e-9);
  EXPECT_TRUE(v.contains("hypothesis_against_custom"));
  // The lamps, and each fitted hypothesis' predicted path at the times of
  // the points fitted: the best one's within a millimetre of the track
  // (0.3 mm noise-free simulation), the others' not.
  ASSERT_EQ(j["lights"].size(), 1u);
  EXPECT_EQ(j["lights"][0]["x_m"], 0.25);
  EXPECT_EQ(j["lights"][0]["y_m"], 0.35);
  const auto table = core::ParseTracksCsv(ReadFile(tracks), tracks.string());
  const auto& observed = table.vehicles.front().points;
  for (const auto& h : v["ranking"]) {
    ASSERT_TRUE(h.contains("path")) << h["controller"];
    const auto& p = h["path"];
    ASSERT_EQ(p["t_s"].size(), v["points"].get<std::size_t>()) << h["controller"];
    ASSERT_EQ(p["x_m"].size(), p["t_s"].size());
    EXPECT_EQ(p["t_s"].front(), v["t0_s"]);
    EXPECT_EQ(p["t_s"].back(), v["t1_s"]);
    double worst = 0.0;
    for (std::size_t i = 0; i < p["t_s"].size(); ++i) {
      ASSERT_EQ(observed[i].t_s, p["t_s"][i].get<double>());
      worst = std::max(worst, std::hypot(p["x_m"][i].get<double>() - observed[i].x_m,
                                         p["y_m"][i].get<double>() - observed[i].y_m));
    }
    const std::string kind = h["kind"];
    if (kind == "explorer" || kind == "custom") {
      EXPECT_LT(worst, 0.001) << kind;
    } else {
      EXPECT_GT(worst, 0.01) << kind;
    }
  }
  // Each fitted parameter is an estimate {value, sigma, interval_95}
  // (docs/formats.md): sigma and interval both numbers or both null; those
  // left at an end of their range are named (the supply scale's: 0.05, 10).
  for (const auto& h : v["ranking"]) {
    if (!h["fitted"].get<bool>()) continue;
    ASSERT_TRUE(h["parameters_at_bound"].is_array()) << h["controller"];
    for (const auto& name : h["parameters_at_bound"]) {
      ASSERT_TRUE(h["parameters"].contains(name)) << name;
      if (name == "supply_scale") {
        const double s = h["parameters"][name.get<std::string>()]["value"];
        EXPECT_TRUE(s == 10.0 || s == 0.05) << h["controller"] << " " << s;
      }
    }
    if (h["kind"] == "fear") {
      EXPECT_EQ(h["parameters_at_bound"].size(), 1u) << h.dump();
    }
    for (const auto& [name, e] : h["parameters"].items()) {
      EXPECT_TRUE(e["value"].is_number()) << name;
      ASSERT_TRUE(e.contains("sigma") && e.contains("interval_95")) << name;
      EXPECT_EQ(e["sigma"].is_null(), e["interval_95"].is_null()) << name;
      if (e["sigma"].is_number()) {
        EXPECT_LE(e["interval_95"][0].get<double>(), e["value"].get<double>()) << name;
        EXPECT_GE(e["interval_95"][1].get<double>(), e["value"].get<double>()) << name;
      }
    }
  }
}

TEST(IdentifyCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = TempDir("identify_cli_bad");
  const fs::path tracks = Simulated(dir, "love");
  auto expect_refused = [&](const std::string& args, const std::string& says) {
    const fs::path out = dir / "out";
    const RunResult r = RunCrashlab(args + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  };
  // A scenario without lamps.
  std::string dark = ReadFile(kScenario);
  dark.erase(dark.find("lights:"),
             dark.find('\n', dark.find("lights:")) - dark.find("lights:") + 1);
  WriteFile(dir / "dark.yaml", dark);
  expect_refused("identify " + tracks.string() + " --scenario " + (dir / "dark.yaml").string(),
                 "no lamps");
  // An unknown controller in a hypothesis.
  WriteFile(dir / "bad.yaml", "controller: curiosity\n");
  expect_refused("identify " + tracks.string() + " --scenario " + kScenario + " --hypothesis " +
                     (dir / "bad.yaml").string(),
                 "unknown controller 'curiosity'");
  // Tracks of vehicles the scenario does not have.
  const RunResult sim =
      RunCrashlab("simulate " + fs::absolute("datasets/scenarios/t-bone.yaml").string() +
                  " --out " + (dir / "tbone").string() + " -q");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  expect_refused(
      "identify " + (dir / "tbone" / "trajectory.csv").string() + " --scenario " + kScenario,
      "does not name");
  // experiment: an unknown hypothesis, and a custom one.
  expect_refused("experiment --scenario " + kScenario + " --hypotheses love,curiosity",
                 "unknown controller 'curiosity'");
  expect_refused("experiment --scenario " + (dir / "dark.yaml").string(), "no lamps");
}

TEST(ExperimentCli, WritesAScenarioThatRuns) {
  const fs::path dir = TempDir("experiment_cli");
  const RunResult r =
      RunCrashlab("experiment --scenario " + kScenario +
                  " --hypotheses love,explorer --grid-m 0.4 --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"scenario.yaml", "experiment.json", "experiment.svg"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  }
  const core::Scenario designed = core::LoadScenario((dir / "out" / "scenario.yaml").string());
  const auto j = nlohmann::json::parse(ReadFile(dir / "out" / "experiment.json"));
  EXPECT_DOUBLE_EQ(designed.lights.front().x_m, j["best"]["lamp_x_m"].get<double>());
  EXPECT_GE(j["best"]["discrimination"].get<double>(),
            j["current"]["discrimination"].get<double>());
  // The program left out of the scenario written, as of the class's copy.
  const std::string yaml = ReadFile(dir / "out" / "scenario.yaml");
  EXPECT_EQ(yaml.find("\n    controller:"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("# controller: left out for the class"), std::string::npos) << yaml;
  // The figure: a file of its own in metres, each hypothesis in the legend
  // with how far it moves, its end marked and named.
  const std::string svg = ReadFile(dir / "out" / "experiment.svg");
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_NE(svg.find(">x [m]</text>"), std::string::npos);
  EXPECT_NE(svg.find(">y [m]</text>"), std::string::npos);
  EXPECT_NE(svg.find("class=\"tick\">0.5</text>"), std::string::npos);
  EXPECT_NE(svg.find(">lamp</text>"), std::string::npos);
  for (const std::string h : {"love", "explorer"}) {
    EXPECT_NE(svg.find(">" + h + " (moves "), std::string::npos) << h;
    EXPECT_NE(svg.find("<title>" + h + ": its end</title>"), std::string::npos) << h;
    EXPECT_NE(svg.find("\">" + h + "</text>"), std::string::npos) << h;
  }
}

}  // namespace
}  // namespace crashlab::e2e
