// A momentum answer in words, and students' answers graded: every slip the
// grader names, and answers either side of the tolerance.
#include "estimation/momentum_answer.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace crashlab::estimation {
namespace {

// The textbook problem of docs/momentum.md: 8.4626 m/s at -146.40 deg,
// 87 820 J lost.
constexpr const char* kCarsStick = R"(
bodies:
  - name: car1
    mass_kg: 1200
    before: {speed_mps: 8.0, heading_deg: -90}
    after: {joined: car2}
  - name: car2
    mass_kg: 850
    before: {speed_mps: 17.0, heading_deg: 180}
    after: {speed_mps: unknown, heading_deg: unknown}
)";

struct Graded {
  MomentumProblem problem = ParseMomentumProblem(kCarsStick, "problem.yaml");
  MomentumSolution solution = SolveMomentum(problem);
  MomentumGrade operator()(const std::string& answer) const {
    return GradeMomentumAnswer(problem, solution, answer);
  }
};

TEST(MomentumAnswer, SignificantFiguresAsWritten) {
  const struct {
    const char* text;
    int figures;
  } cases[] = {{"8.0", 2},  {"17.0", 3}, {"0.050", 2}, {"1.20e3", 3}, {"17", 2},
               {"1200", 0}, {"0", 0},    {"-3.25", 3}, {"abc", 0},    {"850.", 3}};
  for (const auto& c : cases) EXPECT_EQ(SignificantFigures(c.text), c.figures) << c.text;
  EXPECT_EQ(ParseMomentumProblem(kCarsStick, "p.yaml").significant_figures, 2);
}

TEST(MomentumAnswer, RoundsToFigures) {
  EXPECT_EQ(RoundToFigures(87820.0, 2), "88000");
  EXPECT_EQ(RoundToFigures(0.01234, 2), "0.012");
  EXPECT_EQ(RoundToFigures(9.96, 2), "10");
  EXPECT_EQ(RoundToFigures(8.4626, 3), "8.46");
  EXPECT_EQ(RoundToFigures(-146.4, 3), "-146");
}

// The issue's complaints: an elastic 1-D problem is exactly determined (the
// momentum across the line is 0 = 0) and loses exactly 0 J, not -5.6e-17.
TEST(MomentumAnswer, OneDimensionalElasticIsExactlyDeterminedAndConserves) {
  const MomentumProblem p = ParseMomentumProblem(R"(
elastic: true
bodies:
  - name: a
    mass_kg: 2.0
    before: {speed_mps: 3.0, heading_deg: 0}
    after: {speed_mps: unknown, heading_deg: 0}
  - name: b
    mass_kg: 1.0
    before: {speed_mps: 0}
    after: {speed_mps: unknown, heading_deg: 0}
)",
                                                 "p.yaml");
  const MomentumSolution s = SolveMomentum(p);
  EXPECT_TRUE(s.one_dimensional);
  EXPECT_EQ(s.equations, 2);
  EXPECT_EQ(s.determination, "exactly determined");
  EXPECT_EQ(s.energy_lost_j, 0.0);
  const std::string words = MomentumAnswerText(p, s);
  EXPECT_NE(words.find("a after the impact: 1.0 m/s at 0 deg (due east)"), std::string::npos)
      << words;
  EXPECT_NE(words.find("b after the impact: 4.0 m/s"), std::string::npos) << words;
  EXPECT_NE(words.find("kinetic energy conserved: 9.0 J"), std::string::npos) << words;
  EXPECT_TRUE(GradeMomentumAnswer(p, s, "b: 4.0 m/s").correct);
  EXPECT_TRUE(GradeMomentumAnswer(p, s, "a: -1.0 m/s at 180 deg").correct);
  EXPECT_TRUE(GradeMomentumAnswer(p, s, "energy lost: 0 J").correct);
}

// Either side of the 2 % and 2 deg tolerance, around the exact key.
TEST(MomentumAnswer, ToleranceEdges) {
  const Graded grade;
  EXPECT_TRUE(grade("car2: 8.30 m/s at -146.4 deg").correct);   // -1.9 %
  EXPECT_FALSE(grade("car2: 8.28 m/s at -146.4 deg").correct);  // -2.2 %
  EXPECT_TRUE(grade("car2: 8.46 m/s at -144.5 deg").correct);   // 1.9 deg
  EXPECT_FALSE(grade("car2: 8.46 m/s at -144.2 deg").correct);  // 2.2 deg
  EXPECT_TRUE(grade("car2 after: 846 cm/s at -146.4 deg").correct);
  EXPECT_TRUE(grade("car2: 8.46 m/s at -146.4\xc2\xb0").correct);
  EXPECT_FALSE(grade("car2: 8.46 m/s").correct);  // the heading is an unknown
  EXPECT_TRUE(grade("energy lost: 8.78e4 J").correct);
  EXPECT_TRUE(grade("energy lost: 87.8 kJ").correct);
}

TEST(MomentumAnswer, NamesTheLikelySlip) {
  const Graded grade;
  const struct {
    const char* answer;
    const char* slip;
  } cases[] = {
      {"car2: 846 m/s at -146.4 deg", "cm/s written as m/s"},
      {"car2: 30.5 m/s at -146.4 deg", "km/h"},
      {"car2: 8.46 m/s at -123.6 deg", "measured from north"},
      {"car2: 8.46 m/s at 146.4 deg", "measured clockwise"},
      {"car2: 8.46 m/s at 33.6 deg", "reversed"},
      {"car2: 8.46 m/s at -2.555 deg", "radians"},
      {"car2: 7.05 m/s at 180 deg", "momentum of car1 before the impact is left out"},
      {"car2: 11.7 m/s", "added as numbers, not as vectors"},
      {"energy lost: -87820 J", "the sign"},
      {"energy lost: 87.82 J", "in kJ, not J"},
      {"energy lost: 175640 J", "the 1/2"},
      {"energy lost: 3351 J", "not squared"},
      {"energy lost: 160750 J", "the kinetic energy before"},
  };
  for (const auto& c : cases) {
    const MomentumGrade g = grade(c.answer);
    EXPECT_FALSE(g.correct) << c.answer;
    EXPECT_NE(g.slip.find(c.slip), std::string::npos) << c.answer << " -> '" << g.slip << "'";
  }
  // The angle from the nearest axis: a key north of west.
  const MomentumProblem west = ParseMomentumProblem(R"(
bodies:
  - name: a
    mass_kg: 1.0
    before: {speed_mps: 2.0, heading_deg: 90}
    after: {joined: b}
  - name: b
    mass_kg: 1.0
    before: {speed_mps: 3.0, heading_deg: 180}
    after: {speed_mps: unknown, heading_deg: unknown}
)",
                                                    "p.yaml");
  const MomentumSolution s = SolveMomentum(west);  // 1.80 m/s at 146.3 deg
  const MomentumGrade g = GradeMomentumAnswer(west, s, "b: 1.80 m/s at 33.7 deg");
  EXPECT_NE(g.slip.find("without its quadrant"), std::string::npos) << g.slip;
}

TEST(MomentumAnswer, UnreadableAnswersNameTheFlag) {
  const Graded grade;
  for (const char* bad : {"8.46 m/s", "car9: 1 m/s", "car2: fast", "car2: 1 furlong/s",
                          "car2: 1 m/s at north", "energy lost: 5 cal", "car2: 1 m/s at 3 deg x"}) {
    try {
      grade(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--answer"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace crashlab::estimation
