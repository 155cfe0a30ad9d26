#include "estimation/momentum_answer.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/units.h"
#include "homework/grading.h"

namespace crashlab::estimation {
namespace {

using core::InputError;
using core::kDegPerRad;

std::string Printf(const char* fmt, double x, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, fmt, decimals, x);
  return text;
}

// A heading in (-180, 180] [deg].
double WrapDeg(double deg) {
  deg = std::remainder(deg, 360.0);
  return deg <= -180.0 ? deg + 360.0 : deg;
}

// The heading's decimals: whole degrees for two significant figures, tenths
// beyond.
int HeadingDecimals(int figures) { return figures >= 3 ? 1 : 0; }

// "34 deg south of west": the angle from the east-west axis, and the quadrant.
std::string Compass(double heading_deg, int decimals) {
  const double h = WrapDeg(heading_deg);
  const double half_unit = 0.5 * std::pow(10.0, -decimals);
  const struct {
    double at;
    const char* name;
  } cardinal[] = {{0, "due east"},
                  {90, "due north"},
                  {180, "due west"},
                  {-90, "due south"},
                  {-180, "due west"}};
  for (const auto& c : cardinal) {
    if (std::abs(h - c.at) < half_unit) return c.name;
  }
  const double from_axis = std::abs(h) < 90.0 ? std::abs(h) : 180.0 - std::abs(h);
  const char* side = h > 0.0 ? "north" : "south";
  const char* axis = std::abs(h) < 90.0 ? "east" : "west";
  return Printf("%.*f", from_axis, decimals) + " deg " + side + " of " + axis;
}

// A speed and heading; a negative speed turns the heading round.
struct Velocity2 {
  double speed_mps = 0.0;
  double heading_deg = 0.0;
  std::optional<double> speed_sigma;
  std::optional<double> heading_sigma_deg;
};

Velocity2 Normalised(const MomentumVelocity& v) {
  Velocity2 out{v.speed_mps, v.heading_rad * kDegPerRad, v.speed_sigma_mps, std::nullopt};
  if (v.heading_sigma_rad) out.heading_sigma_deg = *v.heading_sigma_rad * kDegPerRad;
  if (std::abs(out.speed_mps) < 1e-9) out.speed_mps = 0.0;  // a root's round-off
  if (out.speed_mps < 0.0) {
    out.speed_mps = -out.speed_mps;
    out.heading_deg += 180.0;
  }
  out.heading_deg = WrapDeg(out.heading_deg);
  return out;
}

// "8.46 +- 0.35" (the sigma to 2 figures, the value to its decimals) or the
// value to `figures`.
std::string ValueText(double x, std::optional<double> sigma, int figures) {
  if (sigma && *sigma > 0.0) {
    const int place = static_cast<int>(std::floor(std::log10(*sigma))) - 1;  // 2 figures
    const double unit = std::pow(10.0, place);
    const int decimals = std::max(0, -place);
    return Printf("%.*f", std::round(x / unit) * unit, decimals) + " +- " +
           Printf("%.*f", std::round(*sigma / unit) * unit, decimals);
  }
  return RoundToFigures(x, figures);
}

std::string VelocityText(const Velocity2& v, int figures) {
  if (v.speed_mps == 0.0) return "at rest";
  const int d = HeadingDecimals(figures);
  std::string text = ValueText(v.speed_mps, v.speed_sigma, figures) + " m/s at ";
  if (v.heading_sigma_deg && *v.heading_sigma_deg > 0.0) {
    text += ValueText(v.heading_deg, v.heading_sigma_deg, figures);
  } else {
    text += Printf("%.*f", v.heading_deg, d);
  }
  return text + " deg (" + Compass(v.heading_deg, d) + ")";
}

const char* PhaseName(int phase) { return phase == 0 ? "before the impact" : "after the impact"; }

const MomentumVelocity& PhaseOf(const MomentumBodyResult& b, int phase) {
  return phase == 0 ? b.before : b.after;
}

bool Solved(const MomentumVelocity& v) { return v.speed_solved || v.heading_solved; }

}  // namespace

void MomentumAnswerOptions::Check() const {
  if (!(speed_rtol > 0.0 && speed_rtol <= 1.0)) {
    throw InputError("", 0, "--rtol", "expected a tolerance above 0 and at most 100 %");
  }
  if (!(energy_rtol > 0.0 && energy_rtol <= 1.0)) {
    throw InputError("", 0, "--rtol", "expected a tolerance above 0 and at most 100 %");
  }
  if (!(heading_atol_deg > 0.0 && heading_atol_deg <= 90.0)) {
    throw InputError("", 0, "--atol-deg", "expected a heading tolerance in (0, 90] deg");
  }
}

std::string RoundToFigures(double x, int figures) {
  if (x == 0.0 || !std::isfinite(x)) return Printf("%.*f", x, 0);
  const int exponent = static_cast<int>(std::floor(std::log10(std::abs(x))));
  const double unit = std::pow(10.0, exponent - figures + 1);
  const double rounded = std::round(x / unit) * unit;
  // Rounding up may add a digit (9.96 -> 10.0): decimals from the rounded value.
  const int e2 = static_cast<int>(std::floor(std::log10(std::abs(rounded))));
  return Printf("%.*f", rounded, std::max(0, figures - 1 - e2));
}

std::string MomentumAnswerText(const MomentumProblem& problem, const MomentumSolution& solution) {
  const int figures = problem.significant_figures;
  std::ostringstream out;
  // A body joined to another is named with it, on its line.
  auto joined_to = [&](std::size_t b, int phase) {
    const MomentumMotion& m = phase == 0 ? problem.bodies[b].before : problem.bodies[b].after;
    return m.kind == MomentumMotion::Kind::kJoined ? m.joined : std::string();
  };
  auto solved_lines = [&](const std::vector<MomentumBodyResult>& bodies, const char* prefix) {
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      for (int phase : {0, 1}) {
        const MomentumVelocity& v = PhaseOf(bodies[b], phase);
        if (!Solved(v) || !joined_to(b, phase).empty()) continue;
        std::string with;
        for (std::size_t o = 0; o < bodies.size(); ++o) {
          if (joined_to(o, phase) == bodies[b].name) with += " and " + bodies[o].name;
        }
        out << prefix << bodies[b].name << with << " " << PhaseName(phase)
            << (with.empty() ? "" : " (together)") << ": " << VelocityText(Normalised(v), figures)
            << "\n";
      }
    }
  };
  if (solution.unknowns == 0) out << "no unknowns: every velocity is given\n";
  solved_lines(solution.bodies, "");
  const double lost = solution.energy_lost_j;
  if (lost == 0.0) {
    out << "kinetic energy conserved: " << RoundToFigures(solution.energy_before_j, figures)
        << " J before and after\n";
  } else {
    out << (lost > 0.0 ? "energy lost: " : "energy gained: ")
        << ValueText(std::abs(lost), solution.energy_lost_sigma_j, figures) << " J ("
        << RoundToFigures(solution.energy_before_j, figures) << " J before, "
        << RoundToFigures(solution.energy_after_j, figures) << " J after"
        << (lost < 0.0 ? "; more after than before: check the given values" : "") << ")\n";
  }
  out << solution.determination << ": " << solution.unknowns << " unknown"
      << (solution.unknowns == 1 ? "" : "s") << ", " << solution.equations << " equation"
      << (solution.equations == 1 ? "" : "s") << " ("
      << (solution.one_dimensional ? "momentum along the one line of motion" : "momentum x and y")
      << (solution.elastic ? ", kinetic energy" : "") << ")";
  if (solution.determination == "over-determined") {
    out << "; the given values miss conservation by "
        << RoundToFigures(solution.momentum_residual_kg_mps, 2) << " kg m/s ("
        << RoundToFigures(100.0 * solution.momentum_residual_relative, 2) << " %)";
  }
  out << "\n";
  for (const auto& alternative : solution.alternatives) {
    bool passing = true;  // every body keeps its velocity: no collision
    for (const MomentumBodyResult& b : alternative) {
      const Velocity2 v0 = Normalised(b.before), v1 = Normalised(b.after);
      passing = passing && std::abs(v0.speed_mps - v1.speed_mps) < 1e-6 &&
                (v0.speed_mps == 0.0 || std::abs(WrapDeg(v0.heading_deg - v1.heading_deg)) < 1e-4);
    }
    if (passing) {
      out << "(the equations' other root, every body keeping its velocity, is no collision)\n";
    } else {
      solved_lines(alternative, "also a solution: ");
    }
  }
  out << "rounded to " << figures << " significant figures, as the given data\n";
  return out.str();
}

namespace {

// A student's answer as read: a velocity (heading optional) or an energy.
struct ReadAnswer {
  std::string subject;
  bool energy = false;
  std::size_t body = 0;
  int phase = 1;
  double value = 0.0;                 // speed [m/s] or energy [J]
  std::optional<double> heading_deg;  // velocities only
};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

[[noreturn]] void Unreadable(const std::string& answer, const std::string& why) {
  throw InputError("", 0, "--answer", "cannot read '" + answer + "': " + why);
}

// The answer read as homework's grading reads every answer (homework/grading.h:
// numbers, units, "at" headings, a label before a colon), then its label
// matched to a body of the problem (or the energy lost).
ReadAnswer Read(const MomentumProblem& problem, const MomentumSolution& solution,
                const std::string& answer) {
  std::string why;
  const std::optional<homework::ParsedAnswer> p = homework::ParseAnswer(answer, &why);
  if (!p) Unreadable(answer, why);
  if (p->label.empty()) {
    Unreadable(answer, "expected 'NAME: SPEED m/s at HEADING deg' or 'energy lost: ENERGY J'");
  }
  if (p->is_text) Unreadable(answer, "expected a number, not '" + p->text + "'");
  ReadAnswer a;
  a.subject = Lower(p->label);
  const double si = p->unit ? p->unit->si_per_unit : 1.0;
  a.value = p->number.value * si;
  if (a.subject == "energy lost" || a.subject == "energy" || a.subject == "kinetic energy lost") {
    a.energy = true;
    if (p->heading) Unreadable(answer, "an energy has no direction");
    if (p->unit && p->unit->dimension != homework::Dimension::kEnergy) {
      Unreadable(answer, "'" + p->unit->name + "' is not an energy unit (J, kJ)");
    }
    return a;
  }
  if (p->unit && p->unit->dimension != homework::Dimension::kSpeed) {
    Unreadable(answer, "'" + p->unit->name + "' is not a speed unit (m/s, cm/s, km/h)");
  }
  std::string name = a.subject;
  a.phase = -1;
  for (int phase : {0, 1}) {
    const std::string word = phase == 0 ? " before" : " after";
    if (name.size() > word.size() && name.ends_with(word)) {
      name.resize(name.size() - word.size());
      a.phase = phase;
    }
  }
  const auto it = std::find_if(problem.bodies.begin(), problem.bodies.end(),
                               [&](const MomentumBody& b) { return Lower(b.name) == Trim(name); });
  if (it == problem.bodies.end()) {
    std::string names;
    for (const auto& b : problem.bodies) names += (names.empty() ? "" : ", ") + b.name;
    Unreadable(answer, "no body named '" + Trim(name) + "' (bodies: " + names + ")");
  }
  a.body = static_cast<std::size_t>(it - problem.bodies.begin());
  if (a.phase < 0) {
    a.phase =
        Solved(solution.bodies[a.body].before) && !Solved(solution.bodies[a.body].after) ? 0 : 1;
  }
  if (p->heading) {
    // A bare heading is degrees.
    a.heading_deg =
        p->heading->value * (p->heading_unit ? p->heading_unit->si_per_unit * kDegPerRad : 1.0);
  }
  if (a.value < 0.0) {  // a signed speed along a line
    a.value = -a.value;
    a.heading_deg = a.heading_deg.value_or(0.0) + 180.0;
  }
  return a;
}

bool Near(double a, double b, double tolerance) { return std::abs(a - b) <= tolerance; }

double AngleOff(double a_deg, double b_deg) { return std::abs(WrapDeg(a_deg - b_deg)); }

// The slip explaining a wrong velocity, or "".
std::string VelocitySlip(const MomentumProblem& problem, const ReadAnswer& a, const Velocity2& key,
                         double speed_tol, double heading_tol) {
  const double s = a.value, k = key.speed_mps;
  const bool speed_ok = Near(s, k, speed_tol);
  const struct {
    double ratio;
    const char* slip;
  } scale[] = {{100.0, "the speed is 100 times the key's: cm/s written as m/s (units)"},
               {0.01, "the speed is 1/100 of the key's: a length in cm taken for m (units)"},
               {1000.0, "the speed is 1000 times the key's: mm/s written as m/s (units)"},
               {3.6, "the speed is 3.6 times the key's: km/h, not m/s (units)"}};
  if (!speed_ok) {
    for (const auto& u : scale) {
      if (Near(s, u.ratio * k, u.ratio * speed_tol)) return u.slip;
    }
  }
  if (a.heading_deg && !Near(AngleOff(*a.heading_deg, key.heading_deg), 0.0, heading_tol)) {
    const double h = *a.heading_deg, kh = key.heading_deg;
    const double from_axis = std::abs(kh) < 90.0 ? std::abs(kh) : 180.0 - std::abs(kh);
    if (AngleOff(h, 90.0 - kh) <= heading_tol) {
      return "the heading is measured from north (a compass bearing); crashlab's headings are "
             "from +x (east), counter-clockwise";
    }
    if (AngleOff(h, -kh) <= heading_tol) {
      return "the heading is measured clockwise; headings turn counter-clockwise from +x";
    }
    if (AngleOff(h, kh + 180.0) <= heading_tol) {
      return "the direction is reversed (a sign): it moves the other way";
    }
    if (AngleOff(h, from_axis) <= heading_tol) {
      return "the angle from the nearest axis (" + Compass(kh, 1) +
             ") without its quadrant: give the heading from +x, counter-clockwise";
    }
    if (Near(h, kh / kDegPerRad, heading_tol / kDegPerRad)) {
      return "the heading is in radians: give it in degrees";
    }
  }
  // Slips of the method: the problem solved a wrong way.
  auto variant_explains = [&](const std::function<void(MomentumProblem&)>& change) {
    MomentumProblem wrong = problem;
    change(wrong);
    try {
      const Velocity2 v = Normalised(PhaseOf(SolveMomentum(wrong).bodies[a.body], a.phase));
      return Near(s, v.speed_mps, speed_tol) &&
             (!a.heading_deg || AngleOff(*a.heading_deg, v.heading_deg) <= heading_tol);
    } catch (const std::exception&) {
      return false;
    }
  };
  for (std::size_t j = 0; j < problem.bodies.size(); ++j) {
    const MomentumMotion& m = problem.bodies[j].before;
    if (m.kind != MomentumMotion::Kind::kVelocity || !m.speed_mps || *m.speed_mps == 0.0) continue;
    if (variant_explains([&](MomentumProblem& p) { p.bodies[j].before.speed_mps = 0.0; })) {
      return "the momentum of " + problem.bodies[j].name +
             " before the impact is left out (one body's momentum only): total momentum is "
             "the sum over every body";
    }
  }
  if (variant_explains([](MomentumProblem& p) {
        for (MomentumBody& b : p.bodies) {
          for (MomentumMotion* m : {&b.before, &b.after}) {
            if (m->heading_rad) m->heading_rad = 0.0;
          }
        }
      })) {
    return "the speeds are added as numbers, not as vectors: add the momentum's x and y parts";
  }
  return "";
}

// The slip explaining a wrong energy lost, or "".
std::string EnergySlip(const MomentumSolution& solution, double e, double tol) {
  const double lost = solution.energy_lost_j;
  double lost_unsquared = 0.0;
  for (const MomentumBodyResult& b : solution.bodies) {
    lost_unsquared +=
        0.5 * b.mass_kg * (std::abs(b.before.speed_mps) - std::abs(b.after.speed_mps));
  }
  const struct {
    double value;
    const char* slip;
  } slips[] = {
      {-lost, "the sign: energy lost is before - after"},
      {lost / 1e3, "the energy is in kJ, not J (units)"},
      {lost * 1e3, "the energy is 1000 times the key's: J written as kJ (units)"},
      {2.0 * lost, "the 1/2 of 1/2 m v^2 is left out"},
      {lost_unsquared, "kinetic energy with the speed not squared (1/2 m v, not 1/2 m v^2)"},
      {solution.energy_before_j, "the kinetic energy before, not the energy lost"},
      {solution.energy_after_j, "the kinetic energy after, not the energy lost"},
  };
  for (const auto& s : slips) {
    if (Near(e, s.value, std::max(tol, 1e-3 * std::abs(s.value)))) return s.slip;
  }
  for (const MomentumBodyResult& b : solution.bodies) {
    const double one =
        0.5 * b.mass_kg *
        (b.before.speed_mps * b.before.speed_mps - b.after.speed_mps * b.after.speed_mps);
    if (Near(e, one, tol)) return "only " + b.name + "'s kinetic energy: sum over every body";
  }
  return "";
}

std::string Percent(double x) { return Printf("%.*g", 100.0 * x, 3) + " %"; }

}  // namespace

std::string MomentumGrade::Text() const {
  std::string t = (correct ? "correct: " : "not correct: ") + question + ": " + answer + "; key " +
                  key + ", within " + tolerance;
  if (!feedback.empty()) t += "\n  " + feedback;
  if (!slip.empty()) t += "\n  likely slip: " + slip;
  return t + "\n";
}

MomentumGrade GradeMomentumAnswer(const MomentumProblem& problem, const MomentumSolution& solution,
                                  const std::string& answer, const MomentumAnswerOptions& options) {
  options.Check();
  const ReadAnswer a = Read(problem, solution, answer);
  const int figures = problem.significant_figures;
  MomentumGrade g;
  if (a.energy) {
    const double key = solution.energy_lost_j;
    const double sigma = solution.energy_lost_sigma_j.value_or(0.0);
    const double tol = std::max(
        {options.energy_rtol * std::abs(key), 2.0 * sigma, 1e-9 * solution.energy_before_j});
    g.question = "energy lost";
    g.answer = Trim(answer.substr(answer.find(':') + 1));
    g.key = ValueText(key, solution.energy_lost_sigma_j, figures) + " J";
    g.tolerance = Percent(options.energy_rtol) + (sigma > 0.0 ? " or 2 sigma" : "");
    g.correct = Near(a.value, key, tol);
    if (!g.correct) g.slip = EnergySlip(solution, a.value, tol);
    return g;
  }
  const MomentumBodyResult& body = solution.bodies[a.body];
  const MomentumVelocity& raw = PhaseOf(body, a.phase);
  const Velocity2 key = Normalised(raw);
  const double speed_tol =
      std::max(options.speed_rtol * key.speed_mps, 2.0 * key.speed_sigma.value_or(0.0));
  const double heading_tol =
      std::max(options.heading_atol_deg, 2.0 * key.heading_sigma_deg.value_or(0.0));
  g.question = body.name + " " + PhaseName(a.phase);
  g.answer = Trim(answer.substr(answer.find(':') + 1));
  g.key = VelocityText(key, figures);
  g.tolerance = Percent(options.speed_rtol) + " and " +
                Printf("%.*g", options.heading_atol_deg, 3) + " deg" +
                (key.speed_sigma || key.heading_sigma_deg ? " (or 2 sigma)" : "");
  const bool speed_ok = Near(a.value, key.speed_mps, speed_tol);
  const bool heading_needed = raw.heading_solved && key.speed_mps > 0.0;
  const bool heading_ok =
      a.heading_deg
          ? AngleOff(*a.heading_deg, key.heading_deg) <= heading_tol || key.speed_mps == 0.0
          : !heading_needed;
  g.correct = speed_ok && heading_ok;
  std::vector<std::string> notes;
  if (!speed_ok) {
    notes.push_back("speed " + Percent(std::abs(a.value / key.speed_mps - 1.0)) +
                    (a.value > key.speed_mps ? " too high" : " too low"));
  }
  if (!heading_ok) {
    notes.push_back(
        a.heading_deg
            ? "heading " + RoundToFigures(AngleOff(*a.heading_deg, key.heading_deg), 3) + " deg off"
            : "the heading is missing: it is one of the unknowns");
  }
  for (const auto& n : notes) g.feedback += (g.feedback.empty() ? "" : "; ") + n;
  if (!g.correct) g.slip = VelocitySlip(problem, a, key, speed_tol, heading_tol);
  return g;
}

}  // namespace crashlab::estimation
