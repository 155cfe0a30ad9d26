// Marker colours: the named hues, explicit hsv() ranges (ParseMarkerColor),
// and a colour as messages show it.
#include <cstdio>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "video/tracker.h"
#include "video/tracker_internal.h"

namespace crashlab::video {
namespace {

struct NamedColor {
  const char* name;
  ColorRange range;
};

// Hue bands in degrees; saturation and value floors kSatMin, kValMin.
const NamedColor kNamedColors[] = {
    {"red", {0.0, 300, 60, kSatMin, 1, kValMin, 1}},
    {"orange", {30.0, 330, 90, kSatMin, 1, kValMin, 1}},
    {"yellow", {60.0, 0, 120, kSatMin, 1, kValMin, 1}},
    {"green", {120.0, 60, 180, kSatMin, 1, kValMin, 1}},
    {"cyan", {180.0, 120, 240, kSatMin, 1, kValMin, 1}},
    {"blue", {225.0, 165, 285, kSatMin, 1, kValMin, 1}},
    {"purple", {275.0, 215, 335, kSatMin, 1, kValMin, 1}},
    {"magenta", {310.0, 250, 10, kSatMin, 1, kValMin, 1}},
    {"pink", {335.0, 275, 35, kSatMin, 1, kValMin, 1}},
};

bool ParseRange(const std::string& text, double lo_limit, double hi_limit, double& lo, double& hi) {
  const auto dash = text.find('-', 1);
  if (dash == std::string::npos) return false;
  try {
    std::size_t n1 = 0, n2 = 0;
    const std::string a = text.substr(0, dash), b = text.substr(dash + 1);
    lo = std::stod(a, &n1);
    hi = std::stod(b, &n2);
    if (a.find_first_not_of(" ", n1) != std::string::npos ||
        b.find_first_not_of(" ", n2) != std::string::npos) {
      return false;
    }
  } catch (const std::exception&) {
    return false;
  }
  return lo >= lo_limit && lo <= hi_limit && hi >= lo_limit && hi <= hi_limit;
}

}  // namespace

std::optional<ColorRange> ParseMarkerColor(const std::string& text) {
  for (const auto& c : kNamedColors) {
    if (text == c.name) return c.range;
  }
  if (text.rfind("hsv(", 0) == 0 && text.size() > 5 && text.back() == ')') {
    std::vector<std::string> parts;
    std::stringstream s(text.substr(4, text.size() - 5));
    std::string part;
    while (std::getline(s, part, ',')) {
      const auto first = part.find_first_not_of(' ');
      const auto last = part.find_last_not_of(' ');
      parts.push_back(first == std::string::npos ? "" : part.substr(first, last - first + 1));
    }
    if (parts.size() != 3) return std::nullopt;
    ColorRange r;
    if (!ParseRange(parts[0], 0, 360, r.hue_min_deg, r.hue_max_deg)) return std::nullopt;
    if (!ParseRange(parts[1], 0, 1, r.saturation_min, r.saturation_max) ||
        r.saturation_min > r.saturation_max) {
      return std::nullopt;
    }
    if (!ParseRange(parts[2], 0, 1, r.value_min, r.value_max) || r.value_min > r.value_max)
      return std::nullopt;
    return r;
  }
  return std::nullopt;
}

std::string ColorText(const ColorRange& r) {
  char buf[128];
  if (r.hue_center_deg) {
    std::snprintf(buf, sizeof buf, "(hue %g deg, saturation >= %g, value >= %g)", *r.hue_center_deg,
                  r.saturation_min, r.value_min);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "hsv(%g-%g, %g-%g, %g-%g)", r.hue_min_deg, r.hue_max_deg,
                r.saturation_min, r.saturation_max, r.value_min, r.value_max);
  return buf;
}

}  // namespace crashlab::video
