// The report's tables (report/sections.h): warnings, fitted results, the
// impact, simulation in the loop, the simulator's events, the hypotheses,
// where the tracks come from.
#include <algorithm>
#include <cmath>

#include "core/estimate.h"
#include "report/sections.h"

namespace crashlab::report {
namespace {

const char* const kArrow = " \xE2\x86\x92 ";

Cell Num(const JsonNode& n, int digits = 4) {
  const std::optional<double> v = n.NumberOrNull();
  return {v ? FormatNumber(*v, digits) : "n/a", n.Source(), true};
}

// A number of any size without an exponent (FormatGrouped).
Cell Grouped(const JsonNode& n) {
  const std::optional<double> v = n.NumberOrNull();
  return {v ? core::FormatGrouped(*v) : "n/a", n.Source(), true};
}

// "value ± sigma" with both fields named on hovering.
Cell NumSigma(const JsonNode& value, const JsonNode& sigma, int decimals = -1) {
  const std::optional<double> v = value.NumberOrNull();
  return {v ? WithSigma(*v, sigma, decimals) : "n/a",
          value.Source() + " \xC2\xB1 " + sigma.Source(), true};
}

// An interval [lo, hi]: to the decimal places of the estimate's sigma where
// `parent` has one (no more digits than it supports), else four figures.
Cell Interval(const JsonNode& parent, const std::string& key) {
  if (!parent.Has(key)) return {"", "", false};
  const JsonNode iv = parent[key];
  const double sigma = parent.Has("sigma") ? parent["sigma"].NumberOrNull().value_or(0.0) : 0.0;
  const auto text = [&](double x) {
    return sigma > 0 && std::isfinite(sigma) ? FormatFixed(x, core::SigmaDecimals(sigma))
                                             : FormatNumber(x, 4);
  };
  return {"[" + text(iv.At(0).Number()) + ", " + text(iv.At(1).Number()) + "]", iv.Source(), true};
}

Cell Text(const std::string& text, const std::string& source = "") { return {text, source, false}; }

// An estimate {value, sigma, interval_95} (docs/formats.md) as "value ±
// sigma"; a plain number as itself.
Cell Est(const JsonNode& e, int decimals = -1) {
  if (!e.IsObject()) return Num(e);
  return NumSigma(e["value"], e["sigma"], decimals);
}

// An estimate's 95 % interval; empty where it has none.
Cell EstInterval(const JsonNode& e) {
  if (!e.IsObject() || !e.Has("interval_95")) return Text("");
  return Interval(e, "interval_95");
}

// A hypothesis' weight, with a bar as long as it.
Cell WeightCell(const JsonNode& weight) {
  Cell c = Num(weight, 3);
  c.bar = std::clamp(weight.Number(), 0.0, 1.0);
  return c;
}

// The vehicle's states, the answer's and, where the simulation in the loop
// is the answer, the kinematic windows' beside them (window_fit).
void StateRows(Table& t, const std::string& name, const JsonNode& v) {
  std::vector<std::pair<std::string, JsonNode>> states = FittedStates(v);
  if (v.Has("window_fit")) {
    for (const auto& [key, s] : FittedStates(v["window_fit"])) {
      states.emplace_back(key + " (the windows' check)", s);
    }
  }
  for (const auto& [key, s] : states) {
    std::vector<Cell> row = {Text(name),          Text(key),
                             Num(s["t_s"]),       Text(s["model"].String(), s["model"].Source()),
                             Est(s["speed_mps"]), EstInterval(s["speed_mps"])};
    if (s["heading_deg"].IsNull()) {
      row.push_back(Text("(stationary)", s["heading_deg"].Source()));
      row.push_back(Text(""));
    } else {
      row.push_back(Est(s["heading_deg"]));
      row.push_back(EstInterval(s["heading_deg"]));
    }
    row.push_back(Est(s["x_m"]));
    row.push_back(Est(s["y_m"]));
    row.push_back(s.Has("points") ? Num(s["points"]) : Text("all"));
    t.rows.push_back(row);
  }
}

// One row per quantity, one column per vehicle where it is per vehicle.
void ImpactRows(Table& t, const JsonNode& im, const std::vector<std::string>& names) {
  for (const std::string& n : names) {
    if (!im["delta_v_mps"].Has(n)) continue;
    const JsonNode e = im["delta_v_mps"][n];
    t.rows.push_back({Text("\xCE\x94v of " + n + " [m/s]"), Est(e), EstInterval(e)});
  }
  for (const std::string& n : names) {
    if (!im["pdof_deg"].Has(n)) continue;
    const JsonNode e = im["pdof_deg"][n];
    t.rows.push_back(
        {Text("direction of the force on " + n + " [deg from its front, + from its left]"),
         e.IsObject() ? Est(e) : Num(e, 3), EstInterval(e)});
  }
  struct Scalar {
    const char* key;
    const char* what;
  };
  for (const Scalar& q :
       {Scalar{"impulse_Ns", "impulse [N s]"}, Scalar{"restitution", "restitution"},
        Scalar{"energy_lost_J", "energy lost [J]"},
        Scalar{"momentum_change_relative", "momentum change (relative)"},
        Scalar{"kinetic_energy_before_J", "kinetic energy before [J]"},
        Scalar{"kinetic_energy_after_J", "kinetic energy after [J]"},
        Scalar{"kinetic_energy_lost_relative", "kinetic energy lost (relative)"}}) {
    if (!im.Contains(q.key)) continue;
    t.rows.push_back({Text(q.what), Est(im[q.key]), EstInterval(im[q.key])});
  }
}

}  // namespace

void WarningsSection(const Folder& f, HtmlPage& page) {
  std::vector<std::string> items;
  auto add = [&](const std::optional<JsonNode>& doc, const std::string& key) {
    if (!doc || !doc->Has(key)) return;
    const JsonNode w = (*doc)[key];
    for (std::size_t i = 0; i < w.Size(); ++i) {
      items.push_back(w.At(i).String() + "  (" + w.At(i).Source() + ")");
    }
  };
  add(f.reconstruction, "warnings");
  add(f.simulation_fit, "warnings");
  add(f.tracks_json, "notes");
  if (f.identify) {
    const JsonNode v = (*f.identify)["vehicles"];
    for (std::size_t i = 0; i < v.Size(); ++i) {
      const JsonNode w = v.At(i)["warnings"];
      const std::string name = v.At(i)["name"].String();
      for (std::size_t k = 0; k < w.Size(); ++k) {
        items.push_back(name + ": " + w.At(k).String() + "  (" + w.At(k).Source() + ")");
      }
    }
  }
  if (f.reconstruction && f.reconstruction->Has("no_impact_reason")) {
    const JsonNode r = (*f.reconstruction)["no_impact_reason"];
    items.push_back("No impact: " + r.String() + "  (" + r.Source() + ")");
  }
  page.Heading("Warnings");
  if (items.empty()) {
    page.Paragraph("None: the files of this folder carry no warnings.");
    return;
  }
  page.List(items, "warnings");
}

void ResultsSection(const Folder& f, HtmlPage& page) {
  if (!f.reconstruction) return;
  const JsonNode rec = *f.reconstruction;
  page.Heading("Results");
  Table states;
  states.header = {"vehicle",
                   "state",
                   "t [s]",
                   "model",
                   "speed [m/s] \xC2\xB1 1\xCF\x83",
                   "95 % interval",
                   "heading [deg] \xC2\xB1 1\xCF\x83",
                   "95 % interval",
                   "x [m]",
                   "y [m]",
                   "points"};
  std::vector<std::string> names;
  for (const std::string& n : rec["vehicles"].Keys()) {
    names.push_back(n);
    StateRows(states, n, rec["vehicles"][n]);
  }
  states.source = std::string("reconstruction.json") + kArrow +
                  "vehicles.NAME.STATE (hover over a cell for its field)";
  page.AddTable(states);
  for (const std::string& n : names) {
    const JsonNode v = rec["vehicles"][n];
    if (!v.Has("acceleration_mps2")) continue;
    const JsonNode a = v["acceleration_mps2"];
    page.Paragraph(
        n + ": acceleration along the track " +
        WithSigma(a["along_track_mps2"]["value"].Number(), a["along_track_mps2"]["sigma"]) +
        " m/s\xC2\xB2 (constant-acceleration fit)");
    page.Source(a.Source());
  }
  if (!rec.Has("impact")) return;
  const JsonNode im = rec["impact"];
  page.Subheading("The impact at t = " + FormatNumber(im["t_s"].Number()) + " s (" +
                  im["method"].String() + ")");
  if (im.Has("not_fitted")) {  // no pulse, and no kinematic windows
    page.Paragraph("The fit windows are not fitted: " + im["not_fitted"].String() + ".");
    page.Source(im["not_fitted"].Source());
    return;
  }
  page.Paragraph("What the numbers include: " + im["includes"].String());
  Table t;
  t.header = {"quantity", "value \xC2\xB1 1\xCF\x83", "95 % interval"};
  ImpactRows(t, im, names);
  t.source = im.Source() + " (hover over a cell for its field)";
  page.AddTable(t);
  if (im.Has("window_average") && im["window_average"].Has("not_fitted")) {
    const JsonNode w = im["window_average"]["not_fitted"];
    page.Paragraph("The fit windows (kinematic windows) are not fitted: " + w.String() + ".");
    page.Source(w.Source());
  } else if (im.Has("window_average")) {
    const JsonNode w = im["window_average"];
    page.Subheading("The same impact over the fit windows (" + w["method"].String() + ")");
    Table tw;
    tw.header = t.header;
    ImpactRows(tw, w, names);
    tw.source = w.Source();
    page.AddTable(tw);
  }
  const JsonNode wi = WindowImpact(im);
  if (wi.Has("contact_point")) {
    const JsonNode cp = wi["contact_point"];
    page.Paragraph("At the contact point (" + cp["model"].String() + "): restitution " +
                   WithSigma(cp["restitution"]["value"].NumberOrNull().value_or(NAN),
                             cp["restitution"]["sigma"]) +
                   ", energy lost " +
                   WithSigma(cp["energy_lost_J"]["value"].NumberOrNull().value_or(NAN),
                             cp["energy_lost_J"]["sigma"]) +
                   " J.");
    page.Source(cp.Source());
  } else if (wi.Has("contact_point_note")) {
    page.Paragraph("Contact point: " + wi["contact_point_note"].String());
  }
  if (im.Has("verdict")) {
    page.Paragraph("Verdict: " + im["verdict"].String());
    page.Source(im["verdict"].Source());
  }
}

void SimulationFitSection(const Folder& f, HtmlPage& page) {
  if (!f.simulation_fit) return;
  const JsonNode s = *f.simulation_fit;
  page.Heading("Simulation in the loop");
  Table t;
  t.header = {"vehicle", "quantity", "value \xC2\xB1 1\xCF\x83", "95 % interval"};
  auto est = [&](const std::string& who, const std::string& what, const JsonNode& e,
                 int decimals = -1) {
    t.rows.push_back({Text(who), Text(what), Est(e, decimals), EstInterval(e)});
  };
  if (s.Has("vehicles")) {
    for (const std::string& n : s["vehicles"].Keys()) {
      const JsonNode v = s["vehicles"][n];
      est(n, "start x [m]", v["x_m"]);
      est(n, "start y [m]", v["y_m"]);
      est(n, "start heading [deg]", v["heading_deg"]);
      est(n, "start speed [m/s]", v["speed_mps"]);
      if (v.Has("supply_v")) est(n, "motor supply [V]", v["supply_v"]);
    }
  }
  if (s.Has("restitution")) est("", "restitution (the scenario's parameter)", s["restitution"]);
  if (s.Has("impact_restitution")) {
    est("", "restitution at the impact", s["impact_restitution"]);
  }
  if (s.Has("floor_friction")) est("", "floor friction", s["floor_friction"]);
  t.rows.push_back(
      {Text(""), Text("rms residual, fitted [m]"), Num(s["rms_residual_m"]), Text("")});
  t.rows.push_back(
      {Text(""), Text("rms residual, whole tracks [m]"), Num(s["rms_residual_whole_m"]), Text("")});
  t.rows.push_back({Text(""), Text("simulations run"), Num(s["simulations"], 8), Text("")});
  t.source = "simulation_fit.json (t0_s = " + FormatNumber(s["t0_s"].Number()) +
             " s; hover over a cell for its field)";
  page.AddTable(t);
}

void EventsSection(const Folder& f, HtmlPage& page) {
  const std::optional<JsonNode>& ev = f.events ? f.events : f.truth_events;
  if (!ev) return;
  page.Heading(f.events ? "Contact events" : "The simulator's truth (render/events.json)");
  Table t;
  t.header = {"kind",          "t [s]",           "vehicles",
              "impulse [N s]", "\xCE\x94v [m/s]", "direction of the force [deg from the front]",
              "restitution",   "energy lost [J]"};
  for (const char* kind : {"collisions", "wall_contacts"}) {
    if (!ev->Has(kind)) continue;
    const JsonNode list = (*ev)[kind];
    for (std::size_t i = 0; i < list.Size(); ++i) {
      const JsonNode c = list.At(i);
      std::string who, dv, pdof;
      for (std::size_t k = 0; k < c["vehicles"].Size(); ++k) {
        const std::string n = c["vehicles"].At(k).String();
        who += (who.empty() ? "" : ", ") + n;
        dv += (dv.empty() ? "" : ", ") + n + " " + FormatNumber(c["delta_v_mps"][n].Number());
        pdof += (pdof.empty() ? "" : ", ") + n + " " + FormatNumber(c["pdof_deg"][n].Number(), 3);
      }
      t.rows.push_back({Text(kind == std::string("collisions") ? "collision" : "wall contact"),
                        Num(c["t_s"]), Text(who, c["vehicles"].Source()), Num(c["impulse_Ns"]),
                        Text(dv, c["delta_v_mps"].Source()), Text(pdof, c["pdof_deg"].Source()),
                        Num(c["restitution"], 3), Num(c["energy_lost_J"])});
    }
  }
  if (t.rows.empty()) {
    page.Paragraph("No contact in the simulation.");
    return;
  }
  t.source = std::string(f.events ? "events.json" : "render/events.json") +
             " (the collision pulse: docs/formats.md)";
  page.AddTable(t);
}

void IdentifySection(const Folder& f, HtmlPage& page) {
  if (!f.identify) return;
  const JsonNode vehicles = (*f.identify)["vehicles"];
  page.Heading("Which program is the robot running?");
  for (std::size_t i = 0; i < vehicles.Size(); ++i) {
    const JsonNode v = vehicles.At(i);
    page.Subheading(v["name"].String() + ": best " + v["best"].String());
    IdentifyAnswer(v, page);
    IdentifyFigure(f, v, page);
    page.Paragraph(FormatNumber(v["points"].Number(), 6) + " points from t = " +
                   FormatNumber(v["t0_s"].Number()) + " to " + FormatNumber(v["t1_s"].Number()) +
                   " s, noise " + FormatNumber(1000 * v["noise_sigma_m"].Number(), 3) + " mm.");
    page.Source(v.Source() + ": points, t0_s, t1_s, noise_sigma_m (in m)");
    Table t;
    t.header = {"hypothesis",
                "kind",
                "weight",
                "BIC",
                "\xCF\x87\xC2\xB2",
                "parameters",
                "rms residual [mm]",
                "fitted values \xC2\xB1 1\xCF\x83"};
    const JsonNode ranking = v["ranking"];
    for (std::size_t k = 0; k < ranking.Size(); ++k) {
      const JsonNode h = ranking.At(k);
      std::string values;
      const JsonNode params = h["parameters"];
      std::vector<std::string> at_bound;
      if (h.Has("parameters_at_bound")) {
        for (std::size_t b = 0; b < h["parameters_at_bound"].Size(); ++b)
          at_bound.push_back(h["parameters_at_bound"].At(b).String());
      }
      for (const std::string& p : params.Keys()) {
        const double value = params[p]["value"].Number();
        values +=
            (values.empty() ? "" : "; ") + p + " " +
            (params[p]["sigma"].IsNull() ? FormatNumber(value, 4) + " (not determined by the track)"
                                         : WithSigma(value, params[p]["sigma"]));
        if (std::find(at_bound.begin(), at_bound.end(), p) != at_bound.end()) {
          values += " (at the end of its range: the track asks for more than this program allows)";
        }
      }
      if (!h["fitted"].Bool()) values = "not fitted: " + h["not_fitted_reason"].String();
      t.rows.push_back({Text(h["controller"].String(), h["controller"].Source()),
                        Text(h["kind"].String()),
                        WeightCell(h["weight"]),
                        Grouped(h["bic"]),
                        Grouped(h["chi2"]),
                        Num(h["parameter_count"], 3),
                        {FormatNumber(1000 * h["rms_residual_m"].Number(), 3),
                         h["rms_residual_m"].Source() + " \xC3\x97 1000", true},
                        Text(values, params.Source())});
    }
    t.source = ranking.Source() + " (best first; weights sum to 1)";
    page.AddTable(t);
    const JsonNode ties = v["ties"];
    if (ties.Size() > 0) {
      std::string names;
      for (std::size_t k = 0; k < ties.Size(); ++k) {
        names += (names.empty() ? "" : ", ") + ties.At(k).String();
      }
      page.Paragraph("Tied (explain the track equally): " + names + ".");
    }
    for (const char* key : {"against_custom", "hypothesis_against_custom"}) {
      if (!v.Has(key)) continue;
      page.Paragraph("Test of " + v[key]["simple"].String() +
                     " against custom: " + v[key]["verdict"].String() + ".");
      page.Source(v[key].Source());
    }
  }
}

void TrackingSection(const Folder& f, HtmlPage& page) {
  if (!f.tracks_json) return;
  const JsonNode j = *f.tracks_json;
  page.Heading("Where the tracks come from");
  Table t;
  t.header = {"field", "value"};
  for (const char* key : {"clip", "frames", "width_px", "height_px", "time_source", "mode",
                          "mode_reason", "calibration", "floor_axes_angle_deg"}) {
    if (!j.Has(key)) continue;
    const JsonNode n = j[key];
    t.rows.push_back({Text(key), n.IsString() ? Text(n.String(), n.Source()) : Num(n, 6)});
  }
  t.source = "tracks.json";
  page.AddTable(t);
}

}  // namespace crashlab::report
