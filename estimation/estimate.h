// An estimated value with its 1-sigma and confidence interval, as every
// estimator of estimation/ reports it.
#pragma once

#include <optional>

namespace crashlab::estimation {

// A value with its 1-sigma and confidence interval (value +- z sigma, or
// asymmetric where a profile says so). sigma is unset when the fit has no
// valid covariance.
struct Estimate {
  double value = 0.0;
  std::optional<double> sigma;
  double lower = 0.0, upper = 0.0;  // = value when sigma is unset
};

// `value` with its `sigma` and the symmetric interval value +- z sigma (z from
// TwoSidedZ); without a sigma the interval is the value itself.
inline Estimate MakeEstimate(double value, std::optional<double> sigma, double z) {
  Estimate e;
  e.value = value;
  e.sigma = sigma;
  e.lower = sigma ? value - z * *sigma : value;
  e.upper = sigma ? value + z * *sigma : value;
  return e;
}

}  // namespace crashlab::estimation
