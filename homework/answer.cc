// Reading a student's answer: numbers, units, "at" headings, labels, words.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/input_file.h"
#include "core/units.h"
#include "homework/grading.h"

namespace crashlab::homework {
namespace {

struct UnitEntry {
  const char* text;
  const char* canonical;
  Dimension dimension;
  double si_per_unit;
};

const UnitEntry kUnits[] = {
    {"", "", Dimension::kDimensionless, 1.0},
    {"m", "m", Dimension::kLength, 1.0},
    {"cm", "cm", Dimension::kLength, 0.01},
    {"mm", "mm", Dimension::kLength, 0.001},
    {"km", "km", Dimension::kLength, 1000.0},
    {"m/s", "m/s", Dimension::kSpeed, 1.0},
    {"cm/s", "cm/s", Dimension::kSpeed, 0.01},
    {"mm/s", "mm/s", Dimension::kSpeed, 0.001},
    {"km/h", "km/h", Dimension::kSpeed, 1.0 / 3.6},
    {"deg", "deg", Dimension::kAngle, core::kRadPerDeg},
    {"degrees", "deg", Dimension::kAngle, core::kRadPerDeg},
    {"degree", "deg", Dimension::kAngle, core::kRadPerDeg},
    {"\xC2\xB0", "deg", Dimension::kAngle, core::kRadPerDeg},  // the degree sign
    {"rad", "rad", Dimension::kAngle, 1.0},
    {"radians", "rad", Dimension::kAngle, 1.0},
    {"J", "J", Dimension::kEnergy, 1.0},
    {"kJ", "kJ", Dimension::kEnergy, 1000.0},
    {"mJ", "mJ", Dimension::kEnergy, 0.001},
    {"N s", "N s", Dimension::kMomentum, 1.0},
    {"Ns", "N s", Dimension::kMomentum, 1.0},
    {"N*s", "N s", Dimension::kMomentum, 1.0},
    {"N\xC2\xB7s", "N s", Dimension::kMomentum, 1.0},
    {"kg m/s", "kg m/s", Dimension::kMomentum, 1.0},
    {"kg*m/s", "kg m/s", Dimension::kMomentum, 1.0},
    {"kg\xC2\xB7m/s", "kg m/s", Dimension::kMomentum, 1.0},
    {"kgm/s", "kg m/s", Dimension::kMomentum, 1.0},
    {"g cm/s", "g cm/s", Dimension::kMomentum, 1e-5},
    {"kg", "kg", Dimension::kMass, 1.0},
    {"g", "g", Dimension::kMass, 0.001},
};

std::string Trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

// Internal white space runs folded to one space ("kg  m/s" -> "kg m/s").
std::string FoldSpaces(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool space = std::isspace(static_cast<unsigned char>(c));
    if (space && (out.empty() || out.back() == ' ')) continue;
    out += space ? ' ' : c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// A decimal number at the start of `s` (from `pos`): [+-] digits [. digits]
// [e [+-] digits]. Returns the characters read (0: none).
std::size_t ReadNumber(const std::string& s, std::size_t pos, WrittenNumber* out) {
  std::size_t i = pos;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  const std::size_t mantissa = i;
  int digits_before = 0, digits_after = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits_before;
  bool point = false;
  if (i < s.size() && s[i] == '.') {
    point = true;
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits_after;
  }
  if (digits_before + digits_after == 0) return 0;
  const std::size_t mantissa_end = i;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    const std::size_t exp_digits = j;
    while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
    if (j > exp_digits && j - exp_digits <= 4) i = j;
  }
  const std::string text = s.substr(pos, i - pos);
  out->value = std::strtod(text.c_str(), nullptr);
  // Significant figures: from the first non-zero digit; trailing zeros of an
  // integer count only with a decimal point.
  std::string digits;
  for (std::size_t k = mantissa; k < mantissa_end; ++k) {
    if (s[k] != '.') digits += s[k];
  }
  const std::size_t first = digits.find_first_not_of('0');
  if (first == std::string::npos) {
    out->significant_figures = std::max(1, digits_after);
  } else {
    std::size_t last = digits.size();
    if (!point) last = digits.find_last_not_of('0') + 1;
    out->significant_figures = static_cast<int>(last - first);
  }
  return i - pos;
}

bool Fail(std::string* error, const std::string& why) {
  if (error) *error = why;
  return false;
}

// "12.0 m/s" or "53 deg": a number and an optional unit.
bool ReadQuantity(const std::string& s, WrittenNumber* number, std::optional<Unit>* unit,
                  std::string* error) {
  const std::size_t n = ReadNumber(s, 0, number);
  if (n == 0) return Fail(error, "no number in '" + s + "'");
  if (!std::isfinite(number->value)) return Fail(error, "the number is not finite");
  const std::string rest = FoldSpaces(Trim(std::string_view(s).substr(n)));
  if (rest.empty()) {
    unit->reset();
    return true;
  }
  *unit = FindUnit(rest);
  if (!*unit) return Fail(error, "unknown unit '" + rest + "'");
  return true;
}

}  // namespace

const char* DimensionName(Dimension d) {
  switch (d) {
    case Dimension::kDimensionless:
      return "pure number";
    case Dimension::kLength:
      return "length";
    case Dimension::kSpeed:
      return "speed";
    case Dimension::kAngle:
      return "angle";
    case Dimension::kEnergy:
      return "energy";
    case Dimension::kMomentum:
      return "momentum";
    case Dimension::kMass:
      return "mass";
    case Dimension::kText:
      return "word";
  }
  return "?";
}

std::optional<Unit> FindUnit(std::string_view text) {
  for (const UnitEntry& e : kUnits) {
    if (text == e.text) return Unit{e.canonical, e.dimension, e.si_per_unit};
  }
  return std::nullopt;
}

std::optional<ParsedAnswer> ParseAnswer(std::string_view raw, std::string* error) {
  if (raw.size() > kMaxAnswerBytes) {
    Fail(error, "longer than " + std::to_string(kMaxAnswerBytes) + " bytes");
    return std::nullopt;
  }
  if (core::FirstLineNotText(raw) != 0) {
    Fail(error, "not UTF-8 text (binary data or another encoding)");
    return std::nullopt;
  }
  std::string s = Trim(core::WithoutByteOrderMark(raw));
  if (s.empty()) {
    Fail(error, "empty");
    return std::nullopt;
  }
  ParsedAnswer a;
  // A label: "car2: ..." (a name, then a colon).
  if (const std::size_t colon = s.find(':'); colon != std::string::npos) {
    const std::string label = Trim(std::string_view(s).substr(0, colon));
    bool name = !label.empty() && std::isalpha(static_cast<unsigned char>(label[0]));
    for (char c : label) {
      name = name && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
                      c == ' ' || c == '.');
    }
    if (name) {
      a.label = label;
      s = Trim(std::string_view(s).substr(colon + 1));
      if (s.empty()) {
        Fail(error, "nothing after '" + label + ":'");
        return std::nullopt;
      }
    }
  }
  WrittenNumber probe;
  if (ReadNumber(s, 0, &probe) == 0) {  // a word
    a.is_text = true;
    for (char c : FoldSpaces(s))
      a.text += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return a;
  }
  std::string magnitude = s, heading;
  if (const std::size_t at = s.find(" at "); at != std::string::npos) {
    magnitude = Trim(std::string_view(s).substr(0, at));
    heading = Trim(std::string_view(s).substr(at + 4));
  }
  if (!ReadQuantity(magnitude, &a.number, &a.unit, error)) return std::nullopt;
  if (!heading.empty()) {
    WrittenNumber h;
    std::optional<Unit> hu;
    if (!ReadQuantity(heading, &h, &hu, error)) return std::nullopt;
    if (hu && hu->dimension != Dimension::kAngle) {
      Fail(error, "the direction after 'at' is not an angle ('" + hu->name + "')");
      return std::nullopt;
    }
    a.heading = h;
    a.heading_unit = hu;
  }
  return a;
}

std::string FormatInUnit(double value_si, const std::string& unit, int digits) {
  const std::optional<Unit> u = FindUnit(unit);
  const double v = u ? value_si / u->si_per_unit : value_si;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  if (std::strchr(buffer, 'e') != nullptr && std::abs(v) >= 1.0 && std::abs(v) < 1e15) {
    const double step = std::pow(10.0, std::floor(std::log10(std::abs(v))) - (digits - 1));
    std::snprintf(buffer, sizeof buffer, "%.0f", std::round(v / step) * step);
  }
  std::string out = buffer;
  if (u && !u->name.empty()) out += " " + u->name;
  return out;
}

}  // namespace crashlab::homework
