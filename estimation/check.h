// Internal to estimation/: the checks behind its Options::Check() and behind
// the values that enter through its readers. Each throws core::InputError
// naming the field and what was expected.
#pragma once

#include <string>

#include "estimation/motion_fit.h"

namespace crashlab::estimation::internal {

// Throws core::InputError(file, line, field, "expected <expected>, got
// <value>") unless `ok` holds and `value` is finite (NaN and infinities never
// pass, whatever `ok` says).
void CheckField(bool ok, const std::string& field, double value, const std::string& expected,
                const std::string& file = "", int line = 0);
void CheckField(bool ok, const std::string& field, int value, const std::string& expected);

// A position sigma [m] within [kMinPositionSigmaM, kMaxPositionSigmaM], or 0
// where `zero_means` says what 0 stands for (empty: 0 is not allowed).
void CheckPositionSigma(const std::string& field, double sigma_m, const std::string& zero_means,
                        const std::string& file = "", int line = 0);

// One observed position as it enters a fit: finite time and position, and a
// sigma_m of 0 (not given) or in range. Names `source` and the point's line.
void CheckTrackPoint(const TrackPoint& p, const std::string& source);

}  // namespace crashlab::estimation::internal
