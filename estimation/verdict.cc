#include "estimation/verdict.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/estimate.h"

namespace crashlab::estimation {
namespace {

// Decimals that show two significant digits of `sigma` (core::SigmaDecimals),
// at most `most`.
int Decimals(double sigma, int most) {
  return sigma > 0 && std::isfinite(sigma) ? std::min(core::SigmaDecimals(sigma), most) : 1;
}

// "11.1 +- 9.7 %" (a fraction as a percentage, rounded to its sigma).
std::string PercentPlusMinus(double value, double sigma) {
  const int d = Decimals(100.0 * sigma, 3);
  char text[96];
  std::snprintf(text, sizeof text, "%.*f +- %.*f %%", d, 100.0 * value, d, 100.0 * sigma);
  return text;
}

std::string Percent(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f %%", decimals, 100.0 * value);
  return text;
}

bool HasInterval(const Estimate& e) {
  return e.sigma && std::isfinite(*e.sigma) && std::isfinite(e.value) && std::isfinite(e.lower) &&
         std::isfinite(e.upper);
}

// The interval as a sentence's range, "0.0 to 30.1 %", its lower end at
// least `floor_at`.
std::string Range(const Estimate& e, double floor_at) {
  const int d = Decimals(100.0 * e.sigma.value_or(0.0), 3);
  char text[96];
  std::snprintf(text, sizeof text, "%.*f to %.*f %%", d, 100.0 * std::max(e.lower, floor_at), d,
                100.0 * e.upper);
  return text;
}

}  // namespace

const char* MomentumVerdictName(MomentumVerdict v) {
  switch (v) {
    case MomentumVerdict::kConserved:
      return "conserved";
    case MomentumVerdict::kNotConserved:
      return "not conserved";
    case MomentumVerdict::kCannotTell:
      break;
  }
  return "cannot tell";
}

const char* EnergyVerdictName(EnergyVerdict v) {
  switch (v) {
    case EnergyVerdict::kElastic:
      return "elastic";
    case EnergyVerdict::kInelastic:
      return "inelastic";
    case EnergyVerdict::kGained:
      return "gained";
    case EnergyVerdict::kCannotTell:
      break;
  }
  return "cannot tell";
}

MomentumVerdict JudgeMomentum(const Estimate& d) {
  if (!HasInterval(d)) return MomentumVerdict::kCannotTell;
  if (d.upper <= kConservedTolerance) return MomentumVerdict::kConserved;
  if (d.lower > kConservedTolerance) return MomentumVerdict::kNotConserved;
  return MomentumVerdict::kCannotTell;
}

EnergyVerdict JudgeEnergy(const Estimate& f) {
  if (!HasInterval(f)) return EnergyVerdict::kCannotTell;
  if (f.lower >= -kElasticTolerance && f.upper <= kElasticTolerance) return EnergyVerdict::kElastic;
  if (f.lower > kElasticTolerance) return EnergyVerdict::kInelastic;
  if (f.upper < -kElasticTolerance) return EnergyVerdict::kGained;
  return EnergyVerdict::kCannotTell;
}

bool RestitutionDetermined(const Estimate& e) {
  if (!HasInterval(e)) return false;
  const double lo = std::clamp(e.lower, 0.0, 1.0), hi = std::clamp(e.upper, 0.0, 1.0);
  return hi - lo <= kRestitutionUndetermined;
}

std::string MomentumSentence(const Estimate& d) {
  const std::string tolerance = Percent(kConservedTolerance, 0);
  if (!HasInterval(d)) {
    return "momentum changed " + Percent(d.value, 1) +
           ", without an uncertainty: this clip cannot tell whether it is conserved";
  }
  const std::string change = PercentPlusMinus(d.value, *d.sigma);
  // The change is a magnitude: its interval starts at 0 at the least.
  const std::string range = Range(d, 0.0);
  switch (JudgeMomentum(d)) {
    case MomentumVerdict::kConserved:
      return "momentum conserved: changed " + change + " (95 % interval " + range + ", within " +
             tolerance + ")";
    case MomentumVerdict::kNotConserved:
      return "momentum not conserved: changed " + change + " (95 % interval " + range +
             ", beyond " + tolerance +
             "): a force other than the collision (motors, floor, a tether, a wall) acted across "
             "the fit windows";
    case MomentumVerdict::kCannotTell:
      break;
  }
  return "momentum changed " + change + ": this clip cannot tell whether it is conserved (95 % " +
         "interval " + range + ", across the " + tolerance + " tolerance)";
}

std::string EnergySentence(const Estimate& f) {
  const std::string tolerance = Percent(kElasticTolerance, 0);
  if (!HasInterval(f)) {
    return Percent(f.value, 1) +
           " of the kinetic energy lost, without an uncertainty: this clip cannot tell elastic "
           "from inelastic";
  }
  const std::string lost = PercentPlusMinus(f.value, *f.sigma);
  const std::string range = Range(f, -1e300);
  switch (JudgeEnergy(f)) {
    case EnergyVerdict::kElastic:
      return "elastic: " + lost + " of the kinetic energy lost (95 % interval " + range +
             ", within " + tolerance + ")";
    case EnergyVerdict::kInelastic:
      return "inelastic: " + lost + " of the kinetic energy lost (95 % interval " + range +
             ", beyond " + tolerance + ")";
    case EnergyVerdict::kGained:
      return "kinetic energy gained (" + lost + " lost, 95 % interval " + range +
             "): something other than the collision pushed";
    case EnergyVerdict::kCannotTell:
      break;
  }
  return lost + " of the kinetic energy lost: this clip cannot tell elastic from inelastic (95 % " +
         "interval " + range + ", across the " + tolerance + " tolerance)";
}

std::string RestitutionSentence(const Estimate& e) {
  if (!std::isfinite(e.value)) return "restitution undefined";
  char text[160];
  if (!RestitutionDetermined(e)) {
    if (!HasInterval(e)) {
      std::snprintf(text, sizeof text, "restitution %.2f, without an uncertainty", e.value);
    } else {
      std::snprintf(text, sizeof text,
                    "restitution not determined by this clip: anything from %.2f to %.2f fits",
                    std::clamp(e.lower, 0.0, 1.0), std::clamp(e.upper, 0.0, 1.0));
    }
    return text;
  }
  const int d = Decimals(*e.sigma, 4);
  std::snprintf(text, sizeof text, "e = %.*f +- %.*f", d, e.value, d, *e.sigma);
  return text;
}

}  // namespace crashlab::estimation
