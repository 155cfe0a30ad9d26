// The verdicts of an impact in words a student reads first: momentum
// conserved or not, the collision elastic or not, and the restitution, each
// in one of three honest answers (yes, no, or "this clip cannot tell") with
// the numbers behind it. The rules (docs/reconstruction.md, "Verdicts"):
//
//   momentum: its relative change d (a magnitude) and d's 95 % interval
//     [lo, hi]. "conserved" when hi <= kConservedTolerance (the whole interval
//     within the tolerance), "not conserved" when lo > kConservedTolerance
//     (the whole interval beyond it), else "cannot tell".
//   kinetic energy: the fraction lost f and its 95 % interval [lo, hi].
//     "elastic" when the interval lies within +-kElasticTolerance, "inelastic"
//     when lo > kElasticTolerance, "gained" when hi < -kElasticTolerance
//     (something other than the collision pushed), else "cannot tell".
//   restitution: its 95 % interval clipped to [0, 1]; wider than
//     kRestitutionUndetermined, "not determined by this clip: anything from a
//     to b fits", else the value and its sigma.
#pragma once

#include <string>

#include "estimation/estimate.h"

namespace crashlab::estimation {

// A physics lab's tolerance for "conserved": 5 % of the momentum before. An
// isolated collision conserves it exactly; the fit windows either side also
// hold the floor's, the air's and the motors' impulse over a few tenths of a
// second, a few per cent on an air table or a gliding robot.
inline constexpr double kConservedTolerance = 0.05;
// The same for "elastic": within 5 % of the kinetic energy before.
inline constexpr double kElasticTolerance = 0.05;
// A restitution interval wider than half of [0, 1] says little: "not
// determined" rather than a value whose error bar spans most of its range.
inline constexpr double kRestitutionUndetermined = 0.5;

enum class MomentumVerdict { kConserved, kNotConserved, kCannotTell };
enum class EnergyVerdict { kElastic, kInelastic, kGained, kCannotTell };

// "conserved", "not conserved", "cannot tell".
const char* MomentumVerdictName(MomentumVerdict v);
// "elastic", "inelastic", "gained", "cannot tell".
const char* EnergyVerdictName(EnergyVerdict v);

// The rules above, on an estimate whose lower/upper are its 95 % interval
// (no sigma: cannot tell).
MomentumVerdict JudgeMomentum(const Estimate& change_relative);
EnergyVerdict JudgeEnergy(const Estimate& lost_relative);
bool RestitutionDetermined(const Estimate& restitution);

// The sentences: "momentum conserved: changed 1.2 +- 0.8 % (95 % within
// 5 %)", "momentum changed 11.1 +- 9.7 %: this clip cannot tell whether it
// is conserved (95 % interval 0.0 to 30.1 %, across the 5 % tolerance)", ...
std::string MomentumSentence(const Estimate& change_relative);
std::string EnergySentence(const Estimate& lost_relative);
// "e = 0.56 +- 0.05", or "restitution not determined by this clip:
// anything from 0.00 to 0.87 fits".
std::string RestitutionSentence(const Estimate& restitution);

}  // namespace crashlab::estimation
