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

std::string FormatEstimate(const Estimate& e, double scale, int decimals, bool ascii) {
  const Estimate s = e.Scaled(scale);
  if (!std::isfinite(s.value)) return "n/a";
  const bool sigma = s.sigma && std::isfinite(*s.sigma);
  const char* pm = ascii ? " +- " : " \xC2\xB1 ";
  const std::string none = ascii ? " (sigma n/a)" : " (\xCF\x83 n/a)";
  if (decimals < 0 && sigma && *s.sigma > 0) {
    // Two significant figures of sigma, the value to the same place.
    decimals = std::clamp(1 - static_cast<int>(std::floor(std::log10(*s.sigma))), 0, 12);
  }
  if (decimals < 0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4g", s.value);
    return std::string(buf) + (sigma ? std::string(pm) + "0" : none);
  }
  return Fixed(s.value, decimals) + (sigma ? std::string(pm) + Fixed(*s.sigma, decimals) : none);
}

}  // namespace crashlab::core
