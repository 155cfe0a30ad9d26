// An estimated value with its 1-sigma and 95 % interval: the one shape every
// estimate of crashlab takes, in memory, in its JSON files and in its text.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace crashlab::core {

// A value with its 1-sigma and confidence interval (value +- z sigma, or
// asymmetric where a profile says so). sigma is unset when the estimator has
// no valid covariance; then lower = upper = value.
struct Estimate {
  double value = 0.0;
  std::optional<double> sigma;
  double lower = 0.0, upper = 0.0;  // = value when sigma is unset

  // The same estimate in other units: every field times `scale` (> 0), so
  // Scaled(kDegPerRad) turns radians into degrees.
  Estimate Scaled(double scale) const;
};

// z of a two-sided 95 % interval of a normal distribution.
inline constexpr double kZ95 = 1.959963984540054;

// `value` with its `sigma` and the symmetric interval value +- z sigma (z from
// estimation's TwoSidedZ, 1.96 for 95 %); without a sigma the interval is the
// value itself.
inline Estimate MakeEstimate(double value, std::optional<double> sigma, double z) {
  Estimate e;
  e.value = value;
  e.sigma = sigma;
  e.lower = sigma ? value - z * *sigma : value;
  e.upper = sigma ? value + z * *sigma : value;
  return e;
}

// The JSON of every estimate in every output file (docs/formats.md):
// {"value": v, "sigma": s, "interval_95": [lo, hi]} times `scale`; sigma and
// interval_95 are null without a sigma, and a value that is not finite is
// null.
nlohmann::ordered_json EstimateJson(const Estimate& e, double scale = 1.0);

// `value` as a person reads it: `significant` figures, without an exponent;
// from 1000 on rounded to them and grouped by thousands ("1,690,000", "-323,000");
// "n/a" for NaN or infinity.
std::string FormatGrouped(double value, int significant = 3);

// The decimal places that two significant figures of `sigma` (> 0, finite)
// take, 0 to 12: 0.0237 -> 3 (0.024), 0.0995 -> 2 (it rounds to 0.10), 36 -> 0.
int SigmaDecimals(double sigma);
// The same rule without the clamp to 0-12: the decimal place of two
// significant figures of `sigma`, negative from 100 on (236 -> -1: tens),
// -15 to 15.
int SigmaPlaces(double sigma);

// The text of every estimate printed for a person: "0.432 ± 0.013", sigma to
// two significant figures and the value rounded to the same decimal place
// (what the sigma supports); "0.4323 (σ n/a)" without a sigma (four
// significant figures), "n/a" for a value that is not finite. `decimals` >= 0
// fixes the decimal places of both instead. `ascii` writes "+-" for "±" and
// "sigma" for "σ" (what the commands print on a terminal).
std::string FormatEstimate(const Estimate& e, double scale = 1.0, int decimals = -1,
                           bool ascii = false);

}  // namespace crashlab::core
