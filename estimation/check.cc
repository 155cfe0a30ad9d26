#include "estimation/check.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace crashlab::estimation::internal {

void CheckField(bool ok, const std::string& field, double value, const std::string& expected,
                const std::string& file, int line) {
  if (ok && std::isfinite(value)) return;
  std::ostringstream text;
  text << "expected " << expected << ", got " << value;
  throw core::InputError(file, line, field, text.str());
}

void CheckField(bool ok, const std::string& field, int value, const std::string& expected) {
  if (ok) return;
  throw core::InputError("", 0, field, "expected " + expected + ", got " + std::to_string(value));
}

void CheckPositionSigma(const std::string& field, double sigma_m, const std::string& zero_means,
                        const std::string& file, int line) {
  const bool in_range = sigma_m >= kMinPositionSigmaM && sigma_m <= kMaxPositionSigmaM;
  const bool zero = !zero_means.empty() && sigma_m == 0.0;
  std::ostringstream range;
  range << "a sigma from " << kMinPositionSigmaM << " to " << kMaxPositionSigmaM << " m";
  CheckField(in_range || zero, field, sigma_m,
             zero_means.empty() ? range.str() : "0 (" + zero_means + ") or " + range.str(), file,
             line);
}

void CheckTrackPoint(const TrackPoint& p, const std::string& source) {
  CheckField(true, "t_s", p.t_s, "a finite time", source, p.line);
  CheckField(true, "x_m", p.x_m, "a finite position", source, p.line);
  CheckField(true, "y_m", p.y_m, "a finite position", source, p.line);
  CheckPositionSigma("sigma_m", p.sigma_m, "not given", source, p.line);
}

}  // namespace crashlab::estimation::internal
