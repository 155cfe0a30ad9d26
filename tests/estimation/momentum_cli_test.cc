// `crashlab momentum`, end to end: JSON on stdout, --out, exit code 2 on bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../e2e/e2e_util.h"

namespace crashlab::e2e {
namespace {

namespace fs = std::filesystem;

constexpr const char* kProblem = R"(bodies:
  - name: car1
    mass_kg: 1200
    before: {speed_mps: 8.0, heading_deg: -90}
    after: {joined: car2}
  - name: car2
    mass_kg: 850
    before: {speed_mps: 17.0, heading_deg: 180, speed_sigma_mps: 0.5}
    after: {speed_mps: unknown, heading_deg: unknown}
)";

TEST(MomentumCli, PrintsAndWritesTheSolution) {
  const fs::path dir = TempDir("momentum");
  WriteFile(dir / "problem.yaml", kProblem);
  const RunResult r = RunCrashlab("momentum " + (dir / "problem.yaml").string() + " --json --out " +
                                  (dir / "solution.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string json = ReadFile(dir / "solution.json");
  EXPECT_NE(r.output.find(json), std::string::npos);  // same JSON on stdout
  // Read back as docs/momentum.md describes it: each speed and heading an
  // estimate {value, sigma, interval_95}.
  const auto j = nlohmann::ordered_json::parse(json);
  const auto& after = j["bodies"][1]["after"];
  EXPECT_NEAR(after["speed_mps"]["value"].get<double>(), 8.46257, 1e-5) << json;
  EXPECT_NEAR(after["heading_deg"]["value"].get<double>(), -146.40, 0.01) << json;
  const double sigma = after["speed_mps"]["sigma"].get<double>();
  EXPECT_GT(sigma, 0.0) << json;
  EXPECT_NEAR(after["speed_mps"]["interval_95"][1].get<double>() -
                  after["speed_mps"]["interval_95"][0].get<double>(),
              2 * 1.96 * sigma, 1e-3 * sigma);
  EXPECT_TRUE(j["bodies"][0]["before"]["heading_deg"]["sigma"].is_number()) << json;
  EXPECT_TRUE(j["energy_lost_J"]["value"].is_number()) << json;
  const RunResult again = RunCrashlab("momentum " + (dir / "problem.yaml").string() + " --out " +
                                      (dir / "again.json").string());
  EXPECT_EQ(ReadFile(dir / "again.json"), json);
}

// What a teacher reads: the unknowns in words, rounded to the given data's
// figures (8.0 m/s: 2), the joined bodies named together; and a student's
// answer graded, with its likely slip.
TEST(MomentumCli, AnswersInWordsAndGradesAnAnswer) {
  const fs::path dir = TempDir("momentum_words");
  WriteFile(dir / "problem.yaml", kProblem);
  const std::string problem = (dir / "problem.yaml").string();
  const RunResult r = RunCrashlab("momentum " + problem);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(
      r.output.find(
          "car2 and car1 after the impact (together): 8.46 +- 0.17 m/s at -146.40 +- 0.78 deg"),
      std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("south of west"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("exactly determined: 2 unknowns, 2 equations"), std::string::npos);
  const RunResult ok = RunCrashlab("momentum " + problem + " --answer 'car2: 8.5 m/s at -146 deg'");
  EXPECT_NE(ok.output.find("correct: car2 after the impact"), std::string::npos) << ok.output;
  EXPECT_EQ(ok.output.find("not correct"), std::string::npos) << ok.output;
  const RunResult north =
      RunCrashlab("momentum " + problem + " --answer 'car2: 8.46 m/s at -123.6 deg'");
  EXPECT_NE(north.output.find("not correct"), std::string::npos) << north.output;
  EXPECT_NE(north.output.find("measured from north"), std::string::npos) << north.output;
  const RunResult bad = RunCrashlab("momentum " + problem + " --answer 'car7: 1 m/s'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--answer: cannot read 'car7: 1 m/s': no body named 'car7'"),
            std::string::npos)
      << bad.output;
}

TEST(MomentumCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = TempDir("momentum_bad");
  std::string text = kProblem;
  text.replace(text.find("joined: car2"), 12, "joined: car9");
  WriteFile(dir / "problem.yaml", text);
  const RunResult r = RunCrashlab("momentum " + (dir / "problem.yaml").string() + " --out " +
                                  (dir / "solution.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("problem.yaml:5: bodies[0].after.joined: no body named 'car9'"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "solution.json"));
}

// A mass of 1e308 kg once ended in a segmentation fault (every residual NaN).
TEST(MomentumCli, ValuesBeyondTheLimitsExitTwo) {
  const fs::path dir = TempDir("momentum_huge");
  std::string text = kProblem;
  text.replace(text.find("mass_kg: 1200"), 13, "mass_kg: 1e308");
  WriteFile(dir / "problem.yaml", text);
  const RunResult r = RunCrashlab("momentum " + (dir / "problem.yaml").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("problem.yaml:3: bodies[0].mass_kg: expected a mass > 0 and at most 1e6 "
                          "kg, got 1e308"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace crashlab::e2e
