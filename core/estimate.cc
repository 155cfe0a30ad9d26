#include "core/estimate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace crashlab::core {
namespace {

std::string Fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos) s = s.substr(s[0] == '-' ? 1 : 0);
  return s;
}

}  // namespace

Estimate Estimate::Scaled(double scale) const {
  Estimate e = *this;
  e.value *= scale;
  if (e.sigma) *e.sigma *= scale;
  e.lower *= scale;
  e.upper *= scale;
  return e;
}

nlohmann::ordered_json EstimateJson(const Estimate& e, double scale) {
  using Json = nlohmann::ordered_json;
  const Estimate s = e.Scaled(scale);
  const bool sigma = s.sigma && std::isfinite(*s.sigma);
  Json j;
  j["value"] = std::isfinite(s.value) ? Json(s.value) : Json(nullptr);
  j["sigma"] = sigma ? Json(*s.sigma) : Json(nullptr);
  j["interval_95"] = sigma && std::isfinite(s.lower) && std::isfinite(s.upper)
                         ? Json::array({s.lower, s.upper})
                         : Json(nullptr);
  return j;
}

std::string FormatGrouped(double value, int significant) {
  if (!std::isfinite(value)) return "n/a";
  const int figures = std::clamp(significant, 1, 15);
  if (std::abs(value) < 1000.0) {
    char small[32];
    std::snprintf(small, sizeof small, "%.*g", figures, value);
    return small;
  }
  const double scale = std::pow(10.0, std::floor(std::log10(std::abs(value))) - (figures - 1));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f", std::abs(std::round(value / scale) * scale));
  const std::string digits = buf;
  std::string out = value < 0 ? "-" : "";
  for (std::size_t k = 0; k < digits.size(); ++k) {
    if (k > 0 && (digits.size() - k) % 3 == 0) out += ',';
    out += digits[k];
  }
  return out;
}

int SigmaPlaces(double sigma) {
  int places = std::clamp(1 - static_cast<int>(std::floor(std::log10(sigma))), -15, 15);
  // Rounded up to a power of ten (0.0995 to 0.100), a place fewer.
  if (places > -15 && std::round(sigma * std::pow(10.0, places)) >= 100.0) --places;
  return places;
}

int SigmaDecimals(double sigma) { return std::clamp(SigmaPlaces(sigma), 0, 12); }

std::string FormatEstimate(const Estimate& e, double scale, int decimals, bool ascii) {
  const Estimate s = e.Scaled(scale);
  if (!std::isfinite(s.value)) return "n/a";
  const bool sigma = s.sigma && std::isfinite(*s.sigma);
  const char* pm = ascii ? " +- " : " \xC2\xB1 ";
  const std::string none = ascii ? " (sigma n/a)" : " (\xCF\x83 n/a)";
  if (decimals < 0 && sigma && *s.sigma > 0) {
    // Two significant figures of sigma, the value to the same place.
    decimals = SigmaDecimals(*s.sigma);
  }
  if (decimals < 0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g", s.value);
    return std::string(buf) + (sigma ? std::string(pm) + "0" : none);
  }
  return Fixed(s.value, decimals) + (sigma ? std::string(pm) + Fixed(*s.sigma, decimals) : none);
}

}  // namespace crashlab::core
