// Grading: tolerance, credit, partial bands and the slip that explains a
// wrong answer.
#include "homework/grading.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/units.h"

namespace crashlab::homework {
namespace {

using core::kPi;
using core::kRadPerDeg;
using core::WrapAngle;

double Difference(Dimension d, double a, double b) {
  return d == Dimension::kAngle ? std::abs(WrapAngle(a - b)) : std::abs(a - b);
}

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// The generic slips of a value of dimension `d`: what a student gets from
// the key by a common mistake, each with its feedback.
std::vector<Slip> GenericSlips(Dimension d, double v, const std::string& unit) {
  std::vector<Slip> s;
  if (d == Dimension::kAngle) {
    s.push_back({"from-north",
                 "the angle looks measured from north (90 deg - heading); headings here are from "
                 "+x (east), counter-clockwise",
                 kPi / 2.0 - v});
    s.push_back({"sign",
                 "the angle has the wrong sign: measured clockwise? Headings here are "
                 "counter-clockwise from +x",
                 -v});
    s.push_back({"sign", "the direction is reversed (180 deg off): a sign", v + kPi});
    s.push_back({"deg-rad",
                 "the number is the angle in radians, read as degrees: write the unit (rad) or "
                 "give degrees",
                 v * kRadPerDeg});
    s.push_back(
        {"deg-rad", "the number is the angle in degrees, given as radians", v / kRadPerDeg});
    return s;
  }
  if (d == Dimension::kText) return s;
  if (d != Dimension::kDimensionless) {
    const std::string si = unit.empty() ? "SI" : unit;
    s.push_back({"units",
                 "the answer is 100 times the key: centimetres taken for metres (" + si + ")?",
                 100.0 * v});
    s.push_back(
        {"units", "the answer is 1/100 of the key: metres taken for centimetres?", 0.01 * v});
    s.push_back({"units",
                 "the answer is 1000 times the key: millimetres (or grams) taken "
                 "for metres (kilograms)?",
                 1000.0 * v});
    s.push_back(
        {"units", "the answer is 1/1000 of the key: grams taken for kilograms?", 0.001 * v});
  }
  if (d == Dimension::kEnergy) {
    s.push_back({"half", "the answer is twice the key: the 1/2 of 1/2 m v^2 left out?", 2.0 * v});
    s.push_back({"half", "the answer is half the key: a 1/2 too many?", 0.5 * v});
  }
  s.push_back({"sign", "the sign is wrong", -v});
  return s;
}

// The slip among `slips` that explains `answer` best: within the tolerance
// (scaled to the slip's size) and not itself within twice the tolerance of
// the key (a slip that gives the right answer explains nothing).
const Slip* FindSlip(const std::vector<Slip>& slips, Dimension d, double key, double tol,
                     double answer) {
  const Slip* best = nullptr;
  double best_score = 1.0;
  for (const Slip& s : slips) {
    if (!std::isfinite(s.value_si) || Difference(d, s.value_si, key) <= 2.0 * tol) continue;
    const double scale = d == Dimension::kAngle || key == 0.0
                             ? 1.0
                             : std::max(1.0, std::abs(s.value_si) / std::abs(key));
    const double score = Difference(d, answer, s.value_si) / (tol * scale);
    if (score <= best_score) {
      best_score = score;
      best = &s;
    }
  }
  return best;
}

struct Part {
  double credit = 0.0;
  double error = 0.0, tolerance = 0.0;
  const Slip* slip = nullptr;
};

Part GradePart(double answer, double key, double tol, Dimension d, const GradingRule& rule,
               const std::vector<Slip>& slips) {
  Part p;
  p.error = Difference(d, answer, key);
  p.tolerance = tol;
  if (p.error <= tol) {
    p.credit = 1.0;
    return p;
  }
  for (const Band& b : rule.partial) {
    if (p.error <= b.within * tol) {
      p.credit = b.credit;
      break;
    }
  }
  p.slip = FindSlip(slips, d, key, tol, answer);
  return p;
}

Grade Unreadable(const std::string& why) {
  Grade g;
  g.feedback = "could not read the answer: " + why;
  return g;
}

std::string Verdict(const Part& p, Dimension d, const std::string& unit, const char* what) {
  const double shown = d == Dimension::kAngle ? p.error / kRadPerDeg : p.error;
  const double tol = d == Dimension::kAngle ? p.tolerance / kRadPerDeg : p.tolerance;
  const std::optional<Unit> u = FindUnit(unit);
  const double f = d == Dimension::kAngle ? 1.0 : (u ? u->si_per_unit : 1.0);
  const std::string uname = d == Dimension::kAngle ? "deg" : (u ? u->name : unit);
  std::string s = std::string(what) + " off by " + Num(shown / f) + " " + uname + " (tolerance " +
                  Num(tol / f) + " " + uname + ")";
  if (p.slip) return "likely slip (" + p.slip->kind + "): " + p.slip->feedback + "; " + s;
  return s;
}

}  // namespace

double Tolerance(const KeyValue& key, const GradingRule& rule, double answer_sigma_si) {
  const double v = std::abs(key.value_si);
  double tol = std::max(1e-9 * v, 1e-12);
  if (rule.rtol) tol = std::max(tol, *rule.rtol * v);
  if (rule.atol_si) tol = std::max(tol, *rule.atol_si);
  if (rule.sigfigs && v > 0.0) {
    tol = std::max(tol, 0.5 * std::pow(10.0, std::floor(std::log10(v)) - *rule.sigfigs + 1));
  }
  if (rule.sigma_k) {
    const double s = key.sigma_si.value_or(0.0);
    tol = std::max(tol, *rule.sigma_k * std::hypot(s, answer_sigma_si));
  }
  return tol;
}

Grade GradeAnswer(std::string_view text, const KeyValue& key, const GradingRule& rule,
                  double answer_sigma_si) {
  std::string why;
  const std::optional<ParsedAnswer> a = ParseAnswer(text, &why);
  if (!a) return Unreadable(why);
  Grade g;
  if (key.dimension == Dimension::kText) {
    if (!a->is_text)
      return Unreadable("a word was asked (such as '" + key.text + "'), not a number");
    g.credit = a->text == key.text ? 1.0 : 0.0;
    g.feedback = g.credit == 1.0 ? "correct" : "wrong: not '" + a->text + "'";
    return g;
  }
  if (a->is_text) return Unreadable("a number was asked, not '" + a->text + "'");
  const std::optional<Unit> unit = a->unit ? a->unit : FindUnit(key.unit);
  const Dimension d = unit ? unit->dimension : key.dimension;
  if (d != key.dimension) {
    g.slip = "units";
    g.feedback = std::string("units: a ") + DimensionName(key.dimension) + " was asked, but '" +
                 unit->name + "' is a " + DimensionName(d);
    return g;
  }
  g.answer_si = a->number.value * (unit ? unit->si_per_unit : 1.0);
  g.tolerance_si = Tolerance(key, rule, answer_sigma_si);
  std::vector<Slip> slips = key.slips;
  for (Slip& s : GenericSlips(key.dimension, key.value_si, key.unit)) slips.push_back(s);
  const Part m = GradePart(*g.answer_si, key.value_si, g.tolerance_si, key.dimension, rule, slips);
  g.credit = m.credit;
  std::vector<std::string> notes;
  if (m.credit < 1.0) notes.push_back(Verdict(m, key.dimension, key.unit, "the value is"));
  std::vector<Slip> heading_slips;  // outlives the Part that points into it
  if (key.heading_rad) {
    Part h;
    if (!a->heading) {
      h.credit = 0.0;
      notes.push_back("the direction is missing (write '... at HEADING deg')");
    } else {
      const double hf = a->heading_unit ? a->heading_unit->si_per_unit : kRadPerDeg;
      double htol = std::max(rule.heading_atol_rad, 1e-9);
      if (rule.sigma_k) htol = std::max(htol, *rule.sigma_k * key.heading_sigma_rad.value_or(0.0));
      heading_slips = GenericSlips(Dimension::kAngle, *key.heading_rad, "deg");
      h = GradePart(a->heading->value * hf, *key.heading_rad, htol, Dimension::kAngle, rule,
                    heading_slips);
      if (h.credit < 1.0) notes.push_back(Verdict(h, Dimension::kAngle, "deg", "the direction is"));
    }
    g.credit = std::min(g.credit, h.credit);
    if (h.slip && g.slip.empty()) g.slip = h.slip->kind;
  }
  if (m.slip) g.slip = m.slip->kind;
  if (notes.empty()) {
    g.feedback = "correct";
  } else {
    g.feedback = g.credit > 0.0 ? "partly right: " : "wrong: ";
    for (std::size_t i = 0; i < notes.size(); ++i) g.feedback += (i ? "; " : "") + notes[i];
  }
  if (g.credit == 1.0 && rule.sigfigs && a->number.significant_figures < *rule.sigfigs) {
    g.feedback += " (written with " + std::to_string(a->number.significant_figures) +
                  " significant figures, " + std::to_string(*rule.sigfigs) + " asked)";
  }
  return g;
}

std::string KeyAnswerText(const KeyValue& key, int digits) {
  if (key.dimension == Dimension::kText) return key.text;
  std::string s = FormatInUnit(key.value_si, key.unit, digits);
  if (key.heading_rad) {
    char b[40];
    if (digits >= 10) {
      std::snprintf(b, sizeof b, " at %.10g deg", *key.heading_rad / kRadPerDeg);
    } else {
      std::snprintf(b, sizeof b, " at %.*f deg", std::max(1, digits - 3),
                    *key.heading_rad / kRadPerDeg);
    }
    s += b;
  }
  return s;
}

void GradingRule::Check(const std::string& source, int line, const std::string& field) const {
  auto fail = [&](const std::string& f, const std::string& m) {
    throw core::InputError(source, line, field + "." + f, m);
  };
  if (!rtol && !atol_si && !sigfigs && !sigma_k)
    fail("rtol", "a rule needs at least one of rtol, atol, sigfigs, sigma");
  if (rtol && !(std::isfinite(*rtol) && *rtol >= 0.0 && *rtol <= 10.0))
    fail("rtol", "expected a number in [0, 10]");
  if (atol_si && !(std::isfinite(*atol_si) && *atol_si >= 0.0 && *atol_si <= 1e6))
    fail("atol", "expected a number in [0, 1e6]");
  if (sigfigs && (*sigfigs < 1 || *sigfigs > 15)) fail("sigfigs", "expected 1 to 15");
  if (sigma_k && !(std::isfinite(*sigma_k) && *sigma_k > 0.0 && *sigma_k <= 100.0))
    fail("sigma", "expected a number in (0, 100]");
  if (!(std::isfinite(heading_atol_rad) && heading_atol_rad >= 0.0 && heading_atol_rad <= kPi))
    fail("heading_atol_deg", "expected a number in [0, 180]");
  double last_within = 1.0, last_credit = 1.0;
  for (std::size_t i = 0; i < partial.size(); ++i) {
    const Band& b = partial[i];
    const std::string f = "partial[" + std::to_string(i) + "]";
    if (!(std::isfinite(b.within) && b.within > last_within && b.within <= 1000.0))
      fail(f + ".within", "expected a number above 1 (and above the band before), at most 1000");
    if (!(std::isfinite(b.credit) && b.credit > 0.0 && b.credit < last_credit))
      fail(f + ".credit", "expected a number in (0, 1), below the band before's");
    last_within = b.within;
    last_credit = b.credit;
  }
}

}  // namespace crashlab::homework
