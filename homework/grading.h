// Grading one answer against one key value: reading what a student wrote
// ("0.42", "0.42 m/s", "42 cm/s", "12.0 m/s at 53 deg", "controller: love"),
// its units, the grading rule (rtol / atol / sigfigs / sigma: k, partial-credit
// bands), and, for a wrong answer, the common slip that explains it (cm for
// m, degrees from north instead of from +x, a sign, momentum of one body
// only, kinetic energy with the speed not squared, degrees for radians ...).
//
// Pure functions of their arguments; no I/O, no OpenCV or Ceres. A student's
// answer is untrusted: nothing here throws for it (an unreadable answer is a
// Grade with no credit and feedback saying why). Bad rules or keys, which
// come from the teacher's files, are core::InputError (GradingRule::Check).
//
// SI inside: metres, m/s, radians, joules, kg m/s (= N s), kilograms. Headings
// are counter-clockwise from +x (east). A bare number is read in the
// question's unit (KeyValue::unit).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace crashlab::homework {

enum class Dimension {
  kDimensionless,  // restitution, ratios
  kLength,         // m
  kSpeed,          // m/s
  kAngle,          // rad
  kEnergy,         // J
  kMomentum,       // kg m/s = N s (impulse too)
  kMass,           // kg
  kText,           // a word: "love"
};
// "speed", "length", ... for messages.
const char* DimensionName(Dimension d);

// A unit a student or a spec may write, with its dimension and SI factor.
struct Unit {
  std::string name;  // as canonical text: "m/s", "cm/s", "deg", "N s"
  Dimension dimension = Dimension::kDimensionless;
  double si_per_unit = 1.0;
};
// The unit written as `text` ("m/s", "cm/s", "deg", "°", "rad", "N s", "Ns",
// "kg m/s", "kg*m/s", "J", "kJ", "m", "cm", "mm", "km/h", "kg", "g", ""
// for dimensionless), or nullopt when unknown. Case matters ("m" is not "M").
std::optional<Unit> FindUnit(std::string_view text);

// A number as written: its value and how many significant figures it shows
// (trailing zeros of an integer without a decimal point do not count).
struct WrittenNumber {
  double value = 0.0;
  int significant_figures = 0;
};

// What a student wrote, read.
struct ParsedAnswer {
  std::string label;  // "car2" of "car2: 12 m/s"; empty when none
  bool is_text = false;
  std::string text;  // is_text: the word, lower case, trimmed ("love")
  WrittenNumber number;
  std::optional<Unit> unit;              // as written; nullopt: a bare number
  std::optional<WrittenNumber> heading;  // "... at 53 deg"
  std::optional<Unit> heading_unit;      // nullopt: bare (read as degrees)
};

// Longest answer read [bytes]; longer is unreadable.
inline constexpr std::size_t kMaxAnswerBytes = 256;

// Reads an answer. Returns nullopt and sets `*error` (when given) to why for
// text that is not an answer: empty, longer than kMaxAnswerBytes, not UTF-8
// text, a number that is not finite, an unknown unit, trailing text.
std::optional<ParsedAnswer> ParseAnswer(std::string_view text, std::string* error = nullptr);

// A wrong value that a known slip produces, precomputed by whoever knows the
// problem (momentum of one body only, kinetic energy with v not squared). The
// generic slips (units, sign, angle conventions, the half in 1/2 m v^2) are
// tried by GradeAnswer itself from the key alone.
struct Slip {
  std::string kind;      // short tag: "units", "sign", "from-north", "one-body", "v-not-squared"
  std::string feedback;  // what the student likely did, a sentence
  double value_si = 0.0;
};

// One question's key for one student.
struct KeyValue {
  Dimension dimension = Dimension::kSpeed;
  double value_si = 0.0;                    // numeric keys (for a vector: its magnitude)
  std::optional<double> sigma_si;           // crashlab's 1-sigma of value_si, when it has one
  std::optional<double> heading_rad;        // a vector answer: its direction too
  std::optional<double> heading_sigma_rad;  // and that direction's 1-sigma
  std::string text;                         // kText: the expected word (lower case)
  std::string unit = "m/s";  // the question's unit: for a bare number and for messages
  std::vector<Slip> slips;   // problem-specific slips
};

// A partial-credit band: an answer within `within` times the tolerance (and
// not within the tolerance) gets `credit`.
struct Band {
  double within = 2.0;  // > 1
  double credit = 0.5;  // in (0, 1)
};

// How close is right. The tolerance is the largest of the given parts (any
// may be left out, at least one must be given):
//   rtol * |key|, atol, half a unit in the sigfigs-th significant figure of
//   the key, sigma_k * (the key's sigma, combined in quadrature with the
//   answer's own sigma where the answer comes with one: a student's .trk fit),
// and never below 1e-9 * |key| (round-off of a written key).
// A heading (vector answers, and angle questions graded by atol) is graded
// by `heading_atol_rad` and sigma_k with the heading's sigma.
struct GradingRule {
  std::optional<double> rtol;           // relative, >= 0
  std::optional<double> atol_si;        // absolute, SI, >= 0
  std::optional<int> sigfigs;           // 1-15
  std::optional<double> sigma_k;        // > 0
  double heading_atol_rad = 0.0349066;  // 2 deg, for the heading of a vector answer
  std::vector<Band> partial;            // sorted by `within`, credit decreasing
  // Throws core::InputError naming `source`, `line` and `field` + ".rtol" etc.
  // for a value out of range, or no part given.
  void Check(const std::string& source, int line, const std::string& field) const;
};

struct Grade {
  double credit = 0.0;              // in [0, 1]
  double tolerance_si = 0.0;        // of the magnitude (numeric keys)
  std::optional<double> answer_si;  // the answer in SI, when readable and numeric
  std::string slip;                 // Slip::kind of the slip that explains it, or empty
  std::string feedback;             // one line for the student
};

// The tolerance `rule` gives for `key` [SI]; `answer_sigma_si` is the
// answer's own 1-sigma (0: none).
double Tolerance(const KeyValue& key, const GradingRule& rule, double answer_sigma_si = 0.0);

// Grades `answer` (a student's text) against `key` under `rule`. Never throws
// for the answer: unreadable text, a unit of the wrong dimension and a wrong
// value all give credit 0 (or a band's) with feedback saying which, and, for
// a wrong value that a slip explains, the slip (Grade::slip, and the
// feedback starts "likely slip (KIND): ").
Grade GradeAnswer(std::string_view answer, const KeyValue& key, const GradingRule& rule,
                  double answer_sigma_si = 0.0);

// The key written as an answer ("0.4245 m/s", "8.46 m/s at -146.4 deg",
// "love"), to `digits` significant figures (a heading to as many decimal
// places less three, at least one): at 10, grading it gives full credit; at
// 4, what a person reads (key.csv's answer column, the graded table).
std::string KeyAnswerText(const KeyValue& key, int digits = 10);
// The significant figures of a key where a person reads it.
inline constexpr int kKeyDigits = 4;

// `value_si` in `unit` (a FindUnit name), as text with `digits` significant
// figures, without an exponent from 1 up to 1e15 ("58810 J", not "5.881e+04 J").
std::string FormatInUnit(double value_si, const std::string& unit, int digits);

}  // namespace crashlab::homework
