// crashlab homework make / check as a teacher runs them: help, exit codes
// (0 when the class was graded, bad files listed; 2 only for a bad key, spec,
// roster or flag, with nothing written), YAML answers, and a scenario base
// whose key carries crashlab's reconstruction beside the simulator's truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "core/csv.h"
#include "pipeline/homework.h"
#include "tests/e2e/e2e_util.h"
#include "tests/homework/homework_test_util.h"

namespace crashlab::homework {
namespace {

using e2e::RunCrashlab;
using homework::Json;
using testing::ReadText;
using testing::WriteText;

TEST(HomeworkCli, HelpNamesBothSubcommands) {
  const auto top = RunCrashlab("--help");
  EXPECT_NE(top.output.find("homework"), std::string::npos) << top.output;
  const auto help = RunCrashlab("homework --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("make"), std::string::npos) << help.output;
  EXPECT_NE(help.output.find("check"), std::string::npos) << help.output;
  const auto make = RunCrashlab("homework make --help");
  EXPECT_NE(make.output.find("--roster"), std::string::npos) << make.output;
}

// The README's walk-through: the bundled homework for the bundled roster,
// checked against the bundled example answers: the slips it was written with
// named (cm for m, from north, the sign of the energy lost), a blank left
// without credit, the rest right: 24 of the 30 points.
TEST(HomeworkCli, TheReadmeWalkThrough) {
  testing::ScratchDir dir("hw_readme");
  auto r = RunCrashlab(
      "homework make datasets/homework/momentum.yaml --roster datasets/homework/roster.csv "
      "--out " +
      dir / "hw");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunCrashlab("homework check " + dir / "hw/key.json" +
                  " datasets/homework/answers-example.csv --out " + dir / "graded");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("mean 4.00 of 5 points"), std::string::npos) << r.output;
  const auto grades = testing::ReadGrades(dir.path() / "graded/grades.csv");
  EXPECT_EQ(grades.at("s002/velocity").at("slip"), "units");
  EXPECT_EQ(grades.at("s004/heading").at("slip"), "from-north");
  EXPECT_EQ(grades.at("s004/lost").at("slip"), "sign");
  EXPECT_EQ(grades.at("s006/ke1").at("feedback"), "no answer");
  EXPECT_EQ(grades.at("s006/lost").at("credit"), "1");  // 79.9 kJ
  r = RunCrashlab("report " + dir / "graded");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

// Answers, ids and names a spreadsheet would run as formulas, and an answer
// holding a line break: grades.csv, summary.csv and gradebook.csv hold every
// one as text (a quote mark before = + - @ tab CR, OWASP's rule; plain
// numbers stay numbers), they read back as given, and `crashlab report`
// reads the folder (it once failed: "grades.csv:6: expected 12 fields, got 3").
TEST(HomeworkCli, FormulaAndMultiLineAnswersStayText) {
  testing::ScratchDir dir("hw_formulas");
  WriteText(dir / "roster.csv", "student,name\n-1-1,=1+1\nx2,\"@SUM(A1)\"\n");
  auto r = RunCrashlab("homework make datasets/homework/momentum.yaml --roster " +
                       dir / "roster.csv" + " --out " + dir / "made");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  WriteText(dir / "a.yaml",
            "student: \"-1-1\"\nanswers:\n  heading: \"12 deg\\nor 13\"\n"
            "  p_total: \"-1+cmd|' /C calc'!A0\"\n  velocity: \"-2+3\"\n");
  WriteText(dir / "b.yaml", "student: x2\nanswers:\n  heading: \"=1+1 deg\"\n  lost: -12\n");
  r = RunCrashlab("homework check " + dir / "made/key.json" + " " + dir / "a.yaml" + " " +
                  dir / "b.yaml" + " --out " + dir / "graded");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* file : {"grades.csv", "summary.csv", "gradebook.csv"}) {
    const std::string path = (dir.path() / "graded" / file).string();
    const std::vector<core::CsvRow> rows = core::ParseCsv(ReadText(path), path);
    for (const core::CsvRow& row : rows) {
      for (const std::string& f : row.fields) {
        const bool formula = !f.empty() && std::string("=+-@\t\r").find(f[0]) != std::string::npos;
        EXPECT_TRUE(!formula || core::IsPlainNumber(f)) << file << ":" << row.line << ": " << f;
      }
    }
  }
  const std::string book = ReadText(dir / "graded/gradebook.csv");
  EXPECT_NE(book.find("'=1+1"), std::string::npos) << book;
  const auto grades = testing::ReadGrades(dir.path() / "graded/grades.csv");
  EXPECT_EQ(grades.at("-1-1/heading").at("answer"), "12 deg\nor 13");
  EXPECT_EQ(grades.at("-1-1/p_total").at("answer"), "-1+cmd|' /C calc'!A0");
  EXPECT_EQ(grades.at("-1-1/velocity").at("answer"), "-2+3");
  EXPECT_EQ(grades.at("x2/heading").at("answer"), "=1+1 deg");
  EXPECT_EQ(grades.at("x2/lost").at("answer"), "-12");  // a number, written as one
  r = RunCrashlab("report " + dir / "graded");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(HomeworkCli, ExitCodes) {
  testing::ScratchDir dir("hw_cli");
  WriteText(dir / "roster.csv", "student,name\nx1,X\nx2,Y\n");
  auto r = RunCrashlab("homework make datasets/homework/momentum.yaml --roster " +
                       dir / "roster.csv" + " --out " + dir / "made");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  WriteText(dir / "bad.csv", std::string("\x00\x01\x02", 3));
  WriteText(dir / "x1.yaml", "student: x1\nanswers:\n  heading: 12 deg\n  p_total: 1e3\n");
  r = RunCrashlab("homework check " + dir / "made/key.json" + " " + dir / "bad.csv" + " " +
                  dir / "x1.yaml" + " --out " + dir / "graded");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("bad.csv"), std::string::npos) << r.output;
  const auto grades = testing::ReadGrades(dir.path() / "graded/grades.csv");
  EXPECT_EQ(grades.at("x1/heading").at("answer"), "12 deg");
  EXPECT_EQ(grades.at("x1/p_total").at("answer"), "1e3");
  EXPECT_EQ(grades.at("x2/heading").at("feedback"), "no answer");
  // A bad key: exit 2, nothing written.
  WriteText(dir / "key.json", "[1, 2");
  r = RunCrashlab("homework check " + dir / "key.json" + " --out " + dir / "nothing");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("key.json"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "nothing"));
  // A bad spec names its file, line and field.
  std::string spec = ReadText("datasets/homework/momentum.yaml");
  spec.replace(spec.find("car2.velocity_after"), 19, "car2.velocity_later");
  WriteText(dir / "datasets/spec.yaml", spec);
  WriteText(dir / "datasets/intersection.yaml", ReadText("datasets/homework/intersection.yaml"));
  r = RunCrashlab("homework make " + dir / "datasets/spec.yaml" + " --roster " +
                  dir / "roster.csv" + " --out " + dir / "nothing");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("spec.yaml:17"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("questions[0].quantity"), std::string::npos) << r.output;
  // A roster id that would leave the packs folder.
  WriteText(dir / "evil.csv", "student\n../../etc\n");
  r = RunCrashlab("homework make datasets/homework/momentum.yaml --roster " + dir / "evil.csv" +
                  " --out " + dir / "nothing");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("evil.csv:2"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "nothing"));
}

TEST(HomeworkScenario, KeyHasTruthAndReconstruction) {
  testing::ScratchDir dir("hw_scenario");
  WriteText(dir / "roster.csv", "student\nr1\nr2\n");
  const pipeline::HomeworkMakeOutput made = pipeline::HomeworkMake(
      {"datasets/homework/t-bone.yaml", dir / "roster.csv", dir / "made"}, {});
  EXPECT_EQ(made.base, "scenario");
  const Json key = Json::parse(ReadText(dir / "made/key.json"));
  for (const Json& st : key["students"]) {
    const Json& v = st["key"]["v_red"];
    const double truth = v["truth"]["value"], rec = v["reconstruction"]["value"];
    const double sigma = v["truth"]["sigma"];
    // key.json writes each value as every estimate: in the question's unit.
    EXPECT_EQ(v["truth"]["unit"], "m/s");
    EXPECT_EQ(v["reconstruction"]["unit"], "m/s");
    EXPECT_TRUE(v["truth"]["interval_95"].is_array());
    // The T-bone's red is tracked noise-free from the simulator's trajectory:
    // the fit of the tracks recovers the pre-impact speed within 1 %.
    EXPECT_NEAR(rec, truth, 0.01 * truth) << st["student"];
    EXPECT_GT(sigma, 0.0);
    EXPECT_EQ(st["key"]["program"]["truth"]["text"], "love");
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "made/packs" /
                                        st["student"].get<std::string>() / "trajectory.csv"));
  }
  EXPECT_NE(key["students"][0]["variant"], key["students"][1]["variant"]);
  const pipeline::HomeworkCheckOutput o =
      pipeline::HomeworkCheck({dir / "made/key.json", {dir / "made/key.json"}, dir / "graded"});
  EXPECT_EQ(o.mean_score, o.total_points);
}

// Variants staged by speed (#14 item 7): blue's motors at `pwm: auto`, each
// student's start speed drawn; the simulator solves the PWM that holds it, so
// the key's speed at the impact is the variant's to within half a PWM step
// (1.7 mm/s a step at 0.33 m/s: 0.26 %).
TEST(HomeworkScenario, VariantsStagedBySpeedStrikeAtThatSpeed) {
  testing::ScratchDir dir("hw_speed");
  WriteText(dir / "roster.csv", "student\nq1\nq2\nq3\nq4\n");
  pipeline::HomeworkMake({"datasets/homework/classroom.yaml", dir / "roster.csv", dir / "made"},
                         {});
  const Json key = Json::parse(ReadText(dir / "made/key.json"));
  std::set<double> speeds;
  for (const Json& st : key["students"]) {
    const double asked = st["variant"]["blue.start.speed_mps"];
    const double at_impact = st["key"]["v_blue"]["truth"]["value"];
    std::printf("%s: blue staged at %.3f m/s, strikes at %.4f m/s (%+.2f %%)\n",
                st["student"].get<std::string>().c_str(), asked, at_impact,
                100.0 * (at_impact / asked - 1.0));
    EXPECT_NEAR(at_impact, asked, 0.003 * asked) << st["student"];
    speeds.insert(asked);
  }
  EXPECT_GT(speeds.size(), 1u);
}

// footage: render puts each student's footage in the pack, and nothing that
// gives the answers away (truth.csv, events.json, the resolved scenario).
TEST(HomeworkScenario, RenderedFootageIsInThePack) {
  testing::ScratchDir dir("hw_render");
  std::string spec = ReadText("datasets/homework/t-bone.yaml");
  spec.replace(spec.find("footage: none"), 13, "footage: render");
  spec.replace(spec.find("../scenarios/t-bone.yaml"), 24,
               std::filesystem::absolute("datasets/scenarios/t-bone.yaml").string());
  WriteText(dir / "spec.yaml", spec);
  WriteText(dir / "roster.csv", "student\nr1\n");
  const pipeline::HomeworkMakeOutput made =
      pipeline::HomeworkMake({dir / "spec.yaml", dir / "roster.csv", dir / "made"}, {});
  EXPECT_TRUE(made.rendered);
  const std::filesystem::path footage = dir.path() / "made/packs/r1/footage";
  EXPECT_GT(std::filesystem::file_size(footage / "footage.mp4"), 10000u);
  EXPECT_TRUE(std::filesystem::exists(footage / "camera.yaml"));
  for (const char* f : {"truth.csv", "events.json", "scenario.resolved.yaml", "trajectory.csv"})
    EXPECT_FALSE(std::filesystem::exists(footage / f)) << f;
}

}  // namespace
}  // namespace crashlab::homework
