// The summary a class reads first (report/sections.h): the question the
// folder answers and its answer in a sentence, each body's mass, speed,
// momentum and kinetic energy before and after with σ and their totals, and
// the momentum diagram a textbook draws (vectors tail to head, their sum).
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>

#include "core/estimate.h"
#include "core/units.h"
#include "report/sections.h"

namespace crashlab::report {
namespace {

const char* const kArrow = " \xE2\x86\x92 ";
const char* const kPm = " \xC2\xB1 ";
const char* const kDeg = "\xC2\xB0";

// A value and its 1σ (none: exact, as the simulator's numbers are).
struct Est {
  double value = NAN;
  std::optional<double> sigma;
};

Est EstOf(const JsonNode& e) {
  if (!e.IsObject()) return {e.NumberOrNull().value_or(NAN), std::nullopt};
  return {e["value"].NumberOrNull().value_or(NAN), e["sigma"].NumberOrNull()};
}

// One body's motion on one side of the impact.
struct Motion {
  Est speed, direction_deg, vx, vy;
};

struct Body {
  std::string name;
  double mass_kg = 0;
  Motion before, after;
};

// The bodies of one source (the fitted simulation's pulse, the kinematic
// windows, the simulator), and where their numbers come from.
struct Bodies {
  std::vector<Body> list;
  std::string source;
};

// The direction of (vx, vy) [deg from +x, counter-clockwise] with σ from the
// components' (independent) σ.
Est DirectionOf(const Est& vx, const Est& vy) {
  const double v2 = vx.value * vx.value + vy.value * vy.value;
  Est d{core::DegFromRad(std::atan2(vy.value, vx.value)), std::nullopt};
  if (vx.sigma && vy.sigma && v2 > 0) {
    d.sigma = core::DegFromRad(std::hypot(vy.value * *vx.sigma, vx.value * *vy.sigma) / v2);
  }
  return d;
}

// A fitted state of reconstruction.json (vehicles.NAME.pre_impact, ...).
Motion FromState(const JsonNode& s) {
  Motion m;
  m.speed = EstOf(s["speed_mps"]);
  m.vx = EstOf(s["vx_mps"]);
  m.vy = EstOf(s["vy_mps"]);
  m.direction_deg = DirectionOf(m.vx, m.vy);
  return m;
}

// The pulse's {speed_mps, heading_deg} (impact.before.NAME): the components
// and their σ from the speed's and the direction's, taken as independent.
Motion FromPulse(const JsonNode& p) {
  Motion m;
  m.speed = EstOf(p["speed_mps"]);
  m.direction_deg = EstOf(p["heading_deg"]);
  const double h = core::RadFromDeg(m.direction_deg.value), v = m.speed.value;
  m.vx = {v * std::cos(h), std::nullopt};
  m.vy = {v * std::sin(h), std::nullopt};
  if (m.speed.sigma && m.direction_deg.sigma) {
    const double sv = *m.speed.sigma, sh = core::RadFromDeg(*m.direction_deg.sigma);
    m.vx.sigma = std::hypot(std::cos(h) * sv, v * std::sin(h) * sh);
    m.vy.sigma = std::hypot(std::sin(h) * sv, v * std::cos(h) * sh);
  }
  return m;
}

Motion FromVelocity(const JsonNode& v) {
  Motion m;
  m.vx = {v["vx_mps"].Number(), std::nullopt};
  m.vy = {v["vy_mps"].Number(), std::nullopt};
  m.speed = {std::hypot(m.vx.value, m.vy.value), std::nullopt};
  m.direction_deg = DirectionOf(m.vx, m.vy);
  return m;
}

Bodies WindowBodies(const JsonNode& rec) {
  Bodies b;
  const JsonNode vehicles = rec["vehicles"];
  bool beside = false;
  for (const std::string& n : vehicles.Keys()) {
    // With simulation in the loop the windows' states are beside the answer.
    const JsonNode v = vehicles[n];
    beside = v.Has("window_fit");
    const JsonNode w = beside ? v["window_fit"] : v;
    b.list.push_back(
        {n, v["mass_kg"].Number(), FromState(w["pre_impact"]), FromState(w["post_impact"])});
  }
  b.source = std::string("reconstruction.json") + kArrow +
             (beside ? "vehicles.NAME.window_fit.{pre_impact, post_impact}"
                     : "vehicles.NAME.{pre_impact, post_impact}") +
             ": speed_mps, vx_mps, vy_mps; mass_kg";
  return b;
}

// The fitted simulation's pulse, where the impact carries before and after
// (simulation in the loop); nullopt otherwise.
std::optional<Bodies> PulseBodies(const JsonNode& rec) {
  const JsonNode im = rec["impact"];
  if (!im.Has("before") || !im.Has("after")) return std::nullopt;
  Bodies b;
  const JsonNode vehicles = rec["vehicles"];
  for (const std::string& n : im["before"].Keys()) {
    if (!im["after"].Has(n) || !vehicles.Has(n)) return std::nullopt;
    b.list.push_back({n, vehicles[n]["mass_kg"].Number(), FromPulse(im["before"][n]),
                      FromPulse(im["after"][n])});
  }
  b.source = std::string("reconstruction.json") + kArrow +
             "impact.{before, after}.NAME: speed_mps, heading_deg; vehicles.NAME.mass_kg";
  return b;
}

std::optional<Bodies> SimulatedBodies(const Folder& f, const JsonNode& c) {
  Bodies b;
  for (std::size_t k = 0; k < c["vehicles"].Size(); ++k) {
    const std::string n = c["vehicles"].At(k).String();
    const auto m = std::find_if(f.masses_kg.begin(), f.masses_kg.end(),
                                [&](const auto& e) { return e.first == n; });
    if (m == f.masses_kg.end()) return std::nullopt;
    b.list.push_back({n, m->second, FromVelocity(c["before"][n]), FromVelocity(c["after"][n])});
  }
  if (b.list.empty()) return std::nullopt;
  b.source = c.Source() + ": before, after (vx_mps, vy_mps); masses from scenario.resolved.yaml";
  return b;
}

// ---- per body and totals -------------------------------------------------

Est Times(const Est& e, double k) {
  return {k * e.value, e.sigma ? std::optional<double>(std::abs(k) * *e.sigma) : std::nullopt};
}

// ½ m v², σ = m v σ_v.
Est KineticEnergy(double m, const Est& v) {
  Est e{0.5 * m * v.value * v.value, std::nullopt};
  if (v.sigma) e.sigma = m * std::abs(v.value) * *v.sigma;
  return e;
}

struct Totals {
  Est px, py, p, direction_deg, ke;
};

// Sums of independent terms: the σ in quadrature, none where one has none.
Est Sum(const std::vector<Est>& terms) {
  Est s{0, 0.0};
  for (const Est& t : terms) {
    s.value += t.value;
    if (!t.sigma) s.sigma.reset();
    if (s.sigma) s.sigma = std::hypot(*s.sigma, *t.sigma);
  }
  return s;
}

Totals TotalsOf(const std::vector<Body>& bodies, bool after) {
  std::vector<Est> px, py, ke;
  for (const Body& b : bodies) {
    const Motion& m = after ? b.after : b.before;
    px.push_back(Times(m.vx, b.mass_kg));
    py.push_back(Times(m.vy, b.mass_kg));
    ke.push_back(KineticEnergy(b.mass_kg, m.speed));
  }
  Totals t;
  t.px = Sum(px);
  t.py = Sum(py);
  t.ke = Sum(ke);
  const double p = std::hypot(t.px.value, t.py.value);
  t.p = {p, std::nullopt};
  if (t.px.sigma && t.py.sigma && p > 0) {
    t.p.sigma = std::hypot(t.px.value * *t.px.sigma, t.py.value * *t.py.sigma) / p;
  }
  t.direction_deg = DirectionOf(t.px, t.py);
  return t;
}

// ---- rounding ----------------------------------------------------------------

// Decimal places a number is printed to: those of two significant figures
// of its σ, or three significant figures of the value without one
// (negative: rounded to tens, hundreds...).
int Places(const Est& e) {
  if (e.sigma && *e.sigma > 0 && std::isfinite(*e.sigma)) return core::SigmaPlaces(*e.sigma);
  if (!std::isfinite(e.value) || e.value == 0) return 3;
  return std::clamp(2 - static_cast<int>(std::floor(std::log10(std::abs(e.value)))), -15, 15);
}

std::string Fixed(double v, int places) {
  char buf[64];
  if (places >= 0) {
    std::snprintf(buf, sizeof buf, "%.*f", std::min(places, 15), v);
  } else {
    const double unit = std::pow(10.0, -places);
    std::snprintf(buf, sizeof buf, "%.0f", std::round(v / unit) * unit);
  }
  std::string s = buf;
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

// "0.617 ± 0.011": the value at `places` (INT_MIN: its own), the σ to two
// significant figures.
std::string Shown(const Est& e, int places = INT_MIN) {
  if (!std::isfinite(e.value)) return "n/a";
  const int p = places == INT_MIN ? Places(e) : places;
  if (!e.sigma) return Fixed(e.value, p);
  return Fixed(e.value, p) + kPm + Fixed(*e.sigma, Places({*e.sigma, e.sigma}));
}

// The values of `parts` and of their `total` at one decimal place (the
// coarsest any of them supports), the parts rounded so that they add up to
// the rounded total as printed (largest remainders first).
struct Column {
  int places = 0;
  std::vector<double> parts;
  double total = 0;
};

Column AddingUp(const std::vector<Est>& parts, const Est& total) {
  Column c;
  c.places = Places(total);
  for (const Est& e : parts) {
    if (e.sigma) c.places = std::min(c.places, Places(e));
  }
  const double unit = std::pow(10.0, -c.places);
  const auto fits = [&](double v) { return std::isfinite(v) && std::abs(v / unit) < 1e15; };
  if (!fits(total.value) ||
      !std::all_of(parts.begin(), parts.end(), [&](const Est& e) { return fits(e.value); })) {
    // Nothing to add up (a value the file does not give, or beyond any
    // rounding): as they are.
    for (const Est& e : parts) c.parts.push_back(e.value);
    c.total = total.value;
    return c;
  }
  const long long want = std::llround(total.value / unit);
  long long have = 0;
  std::vector<std::pair<double, std::size_t>> remainders;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const double units = parts[i].value / unit;
    c.parts.push_back(std::floor(units));
    have += static_cast<long long>(c.parts.back());
    remainders.push_back({units - std::floor(units), i});
  }
  std::sort(remainders.begin(), remainders.end(), std::greater<>());
  for (std::size_t k = 0; have < want && k < remainders.size(); ++k, ++have) {
    c.parts[remainders[k].second] += 1;
  }
  for (double& p : c.parts) p *= unit;
  c.total = static_cast<double>(want) * unit;
  return c;
}

// `value` (already rounded) at `places`, its σ at the same place unless
// that would show it as zero (then at its own two significant figures).
std::string ShownAt(double value, const Est& e, int places) {
  if (!e.sigma || std::abs(*e.sigma) < 0.5 * std::pow(10.0, -places)) {
    return Shown({value, e.sigma}, places);
  }
  return Fixed(value, places) + kPm + Fixed(*e.sigma, places);
}

// ---- the sentence --------------------------------------------------------

std::string PercentOf(const JsonNode& e) {
  const Est p = Times(EstOf(e), 100.0);
  return Shown(p) + " %";
}

std::string MomentumClause(const std::string& verdict, const JsonNode& change) {
  const std::string pct = PercentOf(change);
  if (verdict == "conserved") {
    return "momentum is conserved within what this clip can measure: the total changed " + pct;
  }
  if (verdict == "not conserved") {
    return "momentum is not conserved: the total changed " + pct +
           ", more than this clip's uncertainty allows, so a force other than the collision "
           "acted (the motors, the floor, a tether, a wall)";
  }
  return "this clip cannot tell whether momentum is conserved: the total changed " + pct +
         ", too uncertain to decide";
}

// `lost`: the fraction of the kinetic energy lost that the verdict judged;
// `window`: the kinematic windows' impact.
std::string EnergyClause(const std::string& verdict, const JsonNode& lost, const JsonNode& window) {
  const std::string pct = PercentOf(lost);
  if (verdict == "elastic") {
    return "the collision is elastic: " + pct + " of the kinetic energy was lost, as good as none";
  }
  if (verdict == "inelastic") {
    return "the collision is inelastic: " + pct + " of the kinetic energy was lost";
  }
  if (verdict == "gained") {
    return "kinetic energy was gained (" + pct +
           " lost): something other than the collision pushed";
  }
  if (window.Has("restitution_of_window") && window["restitution_of_window"].Bool()) {
    return "this clip cannot tell whether the collision is elastic: the bodies stayed together "
           "after contact, so the speeds after are the pair's, not a rebound";
  }
  return "this clip cannot tell whether the collision is elastic: " + pct +
         " of the kinetic energy was lost, too uncertain to decide";
}

std::string Names(const Bodies& b) {
  std::string s;
  for (std::size_t i = 0; i < b.list.size(); ++i) {
    s += (i == 0 ? "" : i + 1 == b.list.size() ? " and " : ", ") + b.list[i].name;
  }
  return s;
}

// ---- the table -----------------------------------------------------------

Cell Number(const std::string& text, const std::string& source) { return {text, source, true}; }

void SideRows(Table& t, const Bodies& b, bool after, const std::string& what) {
  std::vector<Est> ke;
  for (const Body& body : b.list) {
    ke.push_back(KineticEnergy(body.mass_kg, after ? body.after.speed : body.before.speed));
  }
  const Totals tot = TotalsOf(b.list, after);
  const Column col = AddingUp(ke, tot.ke);
  const std::string side = after ? "after" : "before";
  for (std::size_t i = 0; i < b.list.size(); ++i) {
    const Body& body = b.list[i];
    const Motion& m = after ? body.after : body.before;
    const Est p = Times(m.speed, body.mass_kg);
    t.rows.push_back({Cell{body.name, "", false}, Cell{side, "", false},
                      Number(FormatNumber(body.mass_kg, 4), "mass_kg"),
                      Number(Shown(m.speed), what + ": speed of " + body.name),
                      Number(Shown(m.direction_deg), what + ": direction of travel"),
                      Number(Shown(p), "m v; \xCF\x83 = m \xCF\x83_v"),
                      Number(ShownAt(col.parts[i], ke[i], col.places),
                             "\xC2\xBD m v\xC2\xB2; \xCF\x83 = m v \xCF\x83_v")});
  }
  t.rows.push_back({Cell{"total", "", false}, Cell{side, "", false}, Cell{"", "", false},
                    Cell{"", "", false},
                    Number(Shown(tot.direction_deg), "the direction of the total momentum"),
                    Number(Shown(tot.p), "|\xCE\xA3 m v| (a vector sum, from vx and vy)"),
                    Number(ShownAt(col.total, tot.ke, col.places),
                           "\xCE\xA3 \xC2\xBD m v\xC2\xB2 (the rows above add up to it)")});
}

bool Exact(const Bodies& b) {
  return std::none_of(b.list.begin(), b.list.end(),
                      [](const Body& body) { return body.before.speed.sigma.has_value(); });
}

Table BodyTable(const Bodies& b) {
  Table t;
  const std::string pm = Exact(b) ? "" : " \xC2\xB1 1\xCF\x83";
  t.header = {"body",
              "",
              "mass [kg]",
              "speed [m/s]" + pm,
              "direction of travel [deg]" + pm,
              "momentum p = m v [kg m/s]" + pm,
              "kinetic energy \xC2\xBD m v\xC2\xB2 [J]" + pm};
  SideRows(t, b, false, b.source);
  SideRows(t, b, true, b.source);
  t.source = b.source;
  return t;
}

std::string TotalsText(const Bodies& b) {
  const Totals before = TotalsOf(b.list, false), after = TotalsOf(b.list, true);
  return "total momentum " + Shown(before.p) + " kg m/s at " + Shown(before.direction_deg) + kDeg +
         " before, " + Shown(after.p) + " kg m/s at " + Shown(after.direction_deg) + kDeg +
         " after; total kinetic energy " + Shown(before.ke) + " J before, " + Shown(after.ke) +
         " J after";
}

// The pulse's own energy lost (rotation included) as a share of the
// kinetic energy before it, σ from both (taken as independent).
std::string PulseEnergyText(const JsonNode& impact, const Bodies& pulse) {
  if (!impact.Has("energy_lost_J")) return "";
  const Est lost = EstOf(impact["energy_lost_J"]);
  const Est before = TotalsOf(pulse.list, false).ke;
  if (!std::isfinite(lost.value) || !(before.value > 0)) return "";
  Est share{100 * lost.value / before.value, std::nullopt};
  if (lost.sigma && before.sigma) {
    share.sigma = std::abs(share.value) * std::hypot(*lost.sigma / std::max(lost.value, 1e-300),
                                                     *before.sigma / before.value);
  }
  return " The pulse itself loses " + Shown(lost) +
         " J (impact.energy_lost_J, rotation included), " + Shown(share) +
         " % of the kinetic energy before it.";
}

// ---- the diagram -----------------------------------------------------------

// Each side's vectors tail to head from its own origin, and their sum; the
// after side to the right of the before side, on one scale.
std::string MomentumDiagram(const Folder& f, const Bodies& b) {
  SvgPlot plot({880,
                460,
                "Momentum: before and after, tail to head, and the total",
                "p along x [kg m/s]",
                "p along y [kg m/s]",
                true,
                {}});
  auto side = [&](bool after, Point origin, bool legend) {
    Point at = origin;
    for (const Body& body : b.list) {
      const Motion& m = after ? body.after : body.before;
      const Point to{at.first + body.mass_kg * m.vx.value, at.second + body.mass_kg * m.vy.value};
      plot.Arrow(at, to,
                 {f.Color(body.name), 2.5, "", 0, legend ? body.name : "",
                  body.name + (after ? " after" : " before") + ": m v"});
      plot.Label({0.5 * (at.first + to.first), 0.5 * (at.second + to.second)}, "p " + body.name,
                 f.Color(body.name));
      at = to;
    }
    plot.Arrow(origin, at,
               {"#000000", 1.5, "6 3", 0, legend ? "total (the sum)" : "",
                std::string("total momentum ") + (after ? "after" : "before")});
    plot.Marker(origin, 3, {"#000000", 1, "", 1, "", ""});
    plot.Label(origin, after ? "after" : "before");
  };
  // Where the after side starts: clear of the before side's rightmost point.
  double before_hi = 0, after_lo = 0, x = 0, span = 1e-12;
  for (const Body& body : b.list) {
    x += body.mass_kg * body.before.vx.value;
    before_hi = std::max(before_hi, x);
    span = std::max(span, std::abs(x));
  }
  x = 0;
  for (const Body& body : b.list) {
    x += body.mass_kg * body.after.vx.value;
    after_lo = std::min(after_lo, x);
    span = std::max(span, std::abs(x));
  }
  side(false, {0, 0}, true);
  side(true, {before_hi - after_lo + 0.3 * span, 0}, false);
  return plot.Render();
}

void AngularMomentumLine(const JsonNode& window, HtmlPage& page) {
  if (!window.Has("angular_momentum")) return;
  const JsonNode a = window["angular_momentum"];
  if (!a.Has("before") || !a.Has("after") || !a.Has("change")) return;
  std::string about = a.Has("about") ? a["about"].String() : "";
  page.Paragraph("Angular momentum of the pair" + (about.empty() ? "" : " about " + about) +
                 " (counter-clockwise positive): " + Shown(EstOf(a["before"])) +
                 " kg m\xC2\xB2/s before, " + Shown(EstOf(a["after"])) + " after, change " +
                 Shown(EstOf(a["change"])) + ".");
  page.Source(a.Source() + ": before, after, change");
}

std::string ForceLine(const JsonNode& impact, const Bodies& b) {
  if (!impact.Has("pdof_deg")) return "";
  std::string s;
  for (const Body& body : b.list) {
    if (!impact["pdof_deg"].Has(body.name)) continue;
    const Est e = EstOf(impact["pdof_deg"][body.name]);
    s += (s.empty() ? "" : "; ") + body.name + " " + Shown(e) + kDeg;
  }
  if (s.empty()) return "";
  return "The direction of the force on each body, from its front (0) and positive from its "
         "left: " +
         s +
         ". Forensic reports call this the PDOF (principal direction of force); the tables "
         "below give it in full.";
}

std::string FrameNote(const Folder& f, bool exact) {
  std::string s =
      exact ? "Directions are counter-clockwise from the floor's x axis. The simulator's numbers "
              "are exact, shown to three significant figures; each side's energies are rounded "
              "to one place, so that the total is the sum of the rows as printed."
            : "Directions are counter-clockwise from the floor's x axis. \xCF\x83 is one standard "
              "deviation: a speed's \xCF\x83_v gives the momentum's m \xCF\x83_v and the kinetic "
              "energy's m v \xCF\x83_v; the totals combine the bodies' (the momentum as the vector "
              "sum of "
              "its x and y parts). Every number is rounded to what its \xCF\x83 supports (\xCF\x83 "
              "to two "
              "significant figures, the value to the same place); each side's energies are rounded "
              "to one "
              "place, so that the total is the sum of the rows as printed.";
  if (f.tracks_json && f.tracks_json->Has("floor_axes_angle_deg")) {
    s += " The floor's x axis is the Tracker project's, turned " +
         Fixed(f.tracks_json->operator[]("floor_axes_angle_deg").Number(), 1) + kDeg +
         " from the image's (tracks.json" + kArrow + "floor_axes_angle_deg).";
  }
  return s;
}

void ReconstructionSummary(const Folder& f, HtmlPage& page) {
  const JsonNode rec = *f.reconstruction;
  const JsonNode im = rec["impact"];
  const JsonNode window = WindowImpact(im);
  const std::optional<Bodies> pulse = PulseBodies(rec);
  const bool fitted = !window.Has("not_fitted");
  if (!pulse && !fitted) {
    page.Heading("Summary");
    page.Lead("No answer: " + window["verdict"].String() + ".");
    page.Source(window["verdict"].Source());
    return;
  }
  const Bodies answer = pulse ? *pulse : WindowBodies(rec);
  page.Heading("Summary");
  page.Paragraph("The question: when " + Names(answer) +
                 " collided (t = " + Fixed((pulse ? im : window)["t_s"].Number(), 3) +
                 " s), was momentum conserved, and how much of the kinetic energy was lost?");
  const std::string vm = im.Has("verdict_momentum") ? im["verdict_momentum"].String() : "";
  const std::string ve = im.Has("verdict_energy") ? im["verdict_energy"].String() : "";
  // The kinetic energy by the pulse where it says (simulation in the loop),
  // momentum by the windows (the simulated contact conserves it).
  const bool pulse_energy = pulse && im.Has("kinetic_energy_lost_relative");
  const JsonNode lost =
      pulse_energy ? im["kinetic_energy_lost_relative"] : window["energy_lost_relative"];
  const std::string momentum =
      fitted ? MomentumClause(vm, window["momentum_change_relative"])
             : "this clip cannot tell whether momentum is conserved: the kinematic windows that "
               "would measure it are not fitted (" +
                   window["not_fitted"].String() + ")";
  page.Lead("The answer: " + momentum + "; " + EnergyClause(ve, lost, window) + ".");
  page.Source(im.Source() + ".verdict_momentum, verdict_energy; " + lost.Source() +
              (fitted ? "; " + window.Source() + ".momentum_change_relative" : std::string()));
  if (pulse) {
    page.Paragraph(
        "With simulation in the loop the answer below is the fitted simulation's collision pulse "
        "(the simulator's contact alone, the motors and the floor left out): the speeds just "
        "before and just after it. The kinematic windows, straight fits of the tracks either "
        "side of the impact, are its check; the verdict above takes the kinetic energy from " +
        std::string(pulse_energy ? "the pulse" : "them") +
        " and momentum from them (the simulated contact conserves it by construction). " +
        (fitted ? "The windows give " + TotalsText(WindowBodies(rec)) + "."
                : "The windows are not fitted: " + window["not_fitted"].String() + ".") +
        PulseEnergyText(im, *pulse));
  } else {
    page.Paragraph(
        "The numbers below are the kinematic windows': the fits of the tracks just before and "
        "just after the impact.");
  }
  page.AddTable(BodyTable(answer));
  page.Source(FrameNote(f, Exact(answer)));
  const std::string force = ForceLine(pulse ? im : window, answer);
  if (!force.empty()) page.Paragraph(force);
  AngularMomentumLine(window, page);
  page.Svg(MomentumDiagram(f, answer));
  page.Source(answer.source +
              ". Each side's arrows are the bodies' momenta, tail to head from a dot; the dashed "
              "arrow from the dot to the last head is their sum, the total momentum. One scale "
              "for both sides.");
}

// Each vehicle's speed at its first row of trajectory.csv: the start the
// scenario stages (a `speed_mps`, or cruising), which the table's speeds at
// the impact are read against. Empty where the trajectory has no velocities.
std::string StartSpeedsLine(const Folder& f) {
  std::string speeds;
  double t0_s = NAN;
  for (const VehiclePath& p : f.simulated) {
    if (p.t_s.empty() || !std::isfinite(p.vx_mps[0]) || !std::isfinite(p.vy_mps[0])) return "";
    t0_s = p.t_s[0];
    speeds += (speeds.empty() ? "" : ", ") + p.name + " " +
              Shown({std::hypot(p.vx_mps[0], p.vy_mps[0]), std::nullopt}) + " m/s";
  }
  if (speeds.empty()) return "";
  std::string drives;
  for (const auto& [name, pwm] : f.fixed_pwm) {
    drives += (drives.empty() ? "" : ", ") + name + " at PWM " + std::to_string(pwm) + " of 255";
  }
  if (!drives.empty()) drives = " Driven at a constant PWM: " + drives + ".";
  return "At the start (t = " + Fixed(t0_s, 3) + " s): " + speeds +
         "; the table gives the speeds just before and just after the impact." + drives;
}

void SimulationSummary(const Folder& f, HtmlPage& page) {
  const JsonNode c = (*f.events)["collisions"].At(0);
  const std::optional<Bodies> b = SimulatedBodies(f, c);
  if (!b) return;
  const Totals before = TotalsOf(b->list, false), after = TotalsOf(b->list, true);
  const double change =
      100 * std::hypot(after.px.value - before.px.value, after.py.value - before.py.value) /
      std::max(before.p.value, 1e-300);
  const double lost = 100 * (before.ke.value - after.ke.value) / std::max(before.ke.value, 1e-300);
  page.Heading("Summary");
  page.Paragraph("The question: when " + Names(*b) +
                 " collided in the simulation (t = " + Fixed(c["t_s"].Number(), 3) +
                 " s), was momentum conserved, and how much of the kinetic energy was lost?");
  const std::string momentum = change < 0.05
                                   ? "momentum is conserved: the total is the same before and after"
                                   : "the total momentum changed " + Fixed(change, 1) + " %";
  const std::string energy =
      lost <= 0.5
          ? "the collision is elastic: " + Fixed(lost, 1) + " % of the kinetic energy was lost"
          : "the collision is inelastic: " + Fixed(lost, 1) + " % of the kinetic energy was lost";
  page.Lead("The answer: " + momentum + "; " + energy +
            " (the simulator's numbers are exact: no \xCF\x83).");
  page.Source(b->source + "; the kinetic energy of translation (events.json" + kArrow +
              "energy_lost_J counts rotation too)");
  const std::string start = StartSpeedsLine(f);
  if (!start.empty()) {
    page.Paragraph(start);
    page.Source("trajectory.csv: vx_mps, vy_mps of each vehicle's first row" +
                std::string(f.fixed_pwm.empty() ? ""
                                                : "; scenario.resolved.yaml: controller pwm "
                                                  "(pwm: auto written as the PWM it solved)"));
  }
  page.AddTable(BodyTable(*b));
  page.Source(FrameNote(f, true));
  const std::string force = ForceLine(c, *b);
  if (!force.empty()) page.Paragraph(force);
  page.Svg(MomentumDiagram(f, *b));
  page.Source(b->source +
              ". Each side's arrows tail to head from a dot; the dashed arrow is "
              "their sum. One scale for both sides.");
}

}  // namespace

void SummarySection(const Folder& f, HtmlPage& page) {
  if (f.reconstruction && f.reconstruction->Has("impact")) {
    ReconstructionSummary(f, page);
  } else if (!f.reconstruction && f.events && f.events->Has("collisions") &&
             (*f.events)["collisions"].Size() > 0) {
    SimulationSummary(f, page);
  }
}

}  // namespace crashlab::report
