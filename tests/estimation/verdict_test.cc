// The verdicts' rules (estimation/verdict.h) on the cases that decide them:
// each answer reached, and the boundaries on the right side.
#include "estimation/verdict.h"

#include <gtest/gtest.h>

#include <string>

namespace crashlab::estimation {
namespace {

Estimate At(double value, double sigma) { return MakeEstimate(value, sigma, 1.959964); }

TEST(Verdict, MomentumInThreeWords) {
  // The tethered clip: 11.1 +- 9.7 %, its 95 % interval from 0 to 30 %,
  // across the 5 % tolerance: neither answer.
  EXPECT_EQ(JudgeMomentum(At(0.111, 0.097)), MomentumVerdict::kCannotTell);
  const std::string tethered = MomentumSentence(At(0.111, 0.097));
  EXPECT_NE(tethered.find("momentum changed 11.1 +- 9.7 %: this clip cannot tell"),
            std::string::npos)
      << tethered;
  // Within the tolerance at 95 %: conserved, even if significantly above 0.
  EXPECT_EQ(JudgeMomentum(At(0.02, 0.01)), MomentumVerdict::kConserved);
  EXPECT_EQ(JudgeMomentum(At(0.001, 0.02)), MomentumVerdict::kConserved);  // 0.1 + 3.9 < 5
  // The whole interval beyond it: not conserved.
  EXPECT_EQ(JudgeMomentum(At(0.119, 0.012)), MomentumVerdict::kNotConserved);
  EXPECT_NE(
      MomentumSentence(At(0.119, 0.012)).find("momentum not conserved: changed 11.9 +- 1.2 %"),
      std::string::npos);
  // Just across either end of the tolerance.
  EXPECT_EQ(JudgeMomentum(At(0.03, 0.011)), MomentumVerdict::kCannotTell);  // upper 5.2 %
  EXPECT_EQ(JudgeMomentum(At(0.07, 0.011)), MomentumVerdict::kCannotTell);  // lower 4.8 %
  // Without a sigma: cannot tell.
  Estimate bare;
  bare.value = 0.0;
  EXPECT_EQ(JudgeMomentum(bare), MomentumVerdict::kCannotTell);
}

TEST(Verdict, EnergyInThreeWords) {
  EXPECT_EQ(JudgeEnergy(At(0.01, 0.01)), EnergyVerdict::kElastic);
  EXPECT_EQ(JudgeEnergy(At(0.30, 0.05)), EnergyVerdict::kInelastic);
  EXPECT_EQ(JudgeEnergy(At(-0.30, 0.05)), EnergyVerdict::kGained);
  EXPECT_EQ(JudgeEnergy(At(0.08, 0.06)), EnergyVerdict::kCannotTell);
  EXPECT_NE(EnergySentence(At(0.08, 0.06)).find("this clip cannot tell elastic from inelastic"),
            std::string::npos);
}

TEST(Verdict, RestitutionSpanningMostOfItsRangeIsNotDetermined) {
  // 0.41 +- 0.41: the interval, clipped, 0 to 1.
  EXPECT_FALSE(RestitutionDetermined(At(0.41, 0.41)));
  EXPECT_EQ(RestitutionSentence(At(0.41, 0.41)),
            "restitution not determined by this clip: anything from 0.00 to 1.00 fits");
  EXPECT_TRUE(RestitutionDetermined(At(0.56, 0.05)));
  EXPECT_EQ(RestitutionSentence(At(0.56, 0.05)), "e = 0.560 +- 0.050");
  // A profile interval (asymmetric), 0.12 wide: determined.
  Estimate e = At(0.34, 0.024);
  e.lower = 0.285;
  e.upper = 0.378;
  EXPECT_TRUE(RestitutionDetermined(e));
}

}  // namespace
}  // namespace crashlab::estimation
