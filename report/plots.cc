// The report's plots (report/sections.h): the paths on the floor, speed
// against time, the impact diagram.
#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "report/sections.h"

namespace crashlab::report {

std::vector<Point> FloorPoints(const VehiclePath& p) {
  std::vector<Point> pts;
  for (std::size_t i = 0; i < p.t_s.size(); ++i) {
    if (std::isfinite(p.x_m[i]) && std::isfinite(p.y_m[i])) pts.push_back({p.x_m[i], p.y_m[i]});
  }
  return pts;
}

namespace {

// The 95 % region of a 2-D Gaussian is the ellipse at sqrt(chi2_2(0.95)) sigma.
constexpr double kEllipse95 = 2.4477468306808161;
// Velocity arrows on the floor plan are the distance covered in this time.
constexpr double kArrowS = 0.25;

std::string Joined(const std::vector<std::string>& parts) {
  std::string all;
  for (const std::string& p : parts) all += (all.empty() ? "" : "; ") + p;
  return all;
}

// A state's position, its 95 % ellipse from the per-axis sigmas and their
// correlation, and its velocity arrow.
void DrawState(SvgPlot& plot, const Folder& f, const std::string& vehicle, const std::string& key,
               const JsonNode& s) {
  const double x = s["x_m"]["value"].Number(), y = s["y_m"]["value"].Number();
  const std::string color = f.Color(vehicle);
  Style mark{color,
             1.0,
             "",
             1,
             vehicle + " fitted states",
             s.Source() + ": " + key + " at t = " + FormatNumber(s["t_s"].Number()) + " s"};
  plot.Marker({x, y}, 3.5, mark);
  const std::optional<double> sx = s["x_m"]["sigma"].NumberOrNull();
  const std::optional<double> sy = s["y_m"]["sigma"].NumberOrNull();
  if (sx && sy) {
    // The 95 % ellipse of the position: the covariance's eigenvectors, its
    // semi-axes kEllipse95 sqrt(eigenvalue).
    const std::optional<double> rho =
        s.Contains("xy_correlation") ? s["xy_correlation"].NumberOrNull() : std::nullopt;
    const double sxy = rho.value_or(0.0) * *sx * *sy;
    const double a = *sx * *sx, c = *sy * *sy;
    const double mean = 0.5 * (a + c), diff = std::hypot(0.5 * (a - c), sxy);
    const double angle = 0.5 * std::atan2(2.0 * sxy, a - c);
    Style e{color,
            1.2,
            "",
            0.15,
            "95 % ellipses (position)",
            s.Source() + ": 95 % ellipse from x_m.sigma, y_m.sigma and " +
                (rho ? "xy_correlation" : "no correlation (not in the file)")};
    e.color = color;
    plot.Ellipse({x, y}, kEllipse95 * std::sqrt(mean + diff),
                 kEllipse95 * std::sqrt(std::max(0.0, mean - diff)), angle, e);
  }
  const double vx = s["vx_mps"]["value"].Number(), vy = s["vy_mps"]["value"].Number();
  Style arrow{color,
              1.5,
              "",
              0,
              "fitted velocity \xC3\x97 0.25 s",
              s.Source() + ": vx_mps, vy_mps = " + WithSigma(vx, s["vx_mps"]["sigma"]) + ", " +
                  WithSigma(vy, s["vy_mps"]["sigma"]) + " m/s"};
  plot.Arrow({x, y}, {x + vx * kArrowS, y + vy * kArrowS}, arrow);
}

void DrawSimulationFitStarts(SvgPlot& plot, const Folder& f) {
  if (!f.simulation_fit || !f.simulation_fit->Has("vehicles")) return;
  const JsonNode vehicles = (*f.simulation_fit)["vehicles"];
  bool first = true;
  for (const std::string& name : vehicles.Keys()) {
    const JsonNode v = vehicles[name];
    const double x = v["x_m"]["value"].Number(), y = v["y_m"]["value"].Number();
    Style s{f.Color(name), 1.0, "", 0, first ? "simulation fit: start" : "", v.Source()};
    plot.Marker({x, y}, 4.5, s);
    if (v["x_m"].Has("sigma") && v["y_m"].Has("sigma")) {
      Style e = s;
      e.label.clear();
      e.dash = "3 2";
      e.tooltip = v.Source() + ": x_m.sigma, y_m.sigma (95 % ellipse)";
      plot.Ellipse({x, y}, kEllipse95 * v["x_m"]["sigma"].Number(),
                   kEllipse95 * v["y_m"]["sigma"].Number(), 0.0, e);
    }
    const double h = core::RadFromDeg(v["heading_deg"]["value"].Number());
    const double speed = v["speed_mps"]["value"].Number();
    Style a = s;
    a.label.clear();
    a.dash = "3 2";
    a.tooltip = v.Source() + ": heading_deg, speed_mps";
    plot.Arrow({x, y}, {x + speed * kArrowS * std::cos(h), y + speed * kArrowS * std::sin(h)}, a);
    first = false;
  }
}

void DrawPaths(SvgPlot& plot, const Folder& f, const std::vector<VehiclePath>& paths,
               const std::string& what, const std::string& file, const std::string& dash,
               double width) {
  for (const VehiclePath& p : paths) {
    plot.Polyline(FloorPoints(p), {f.Color(p.name), width, dash, 0, p.name + " " + what,
                                   file + ": x_m, y_m of " + p.name});
  }
}

// The speed along a path: the vehicle's own velocity where the file has it
// (the simulator's), else the distance from the last position seen over the
// time between (across a gap where the vehicle was not found).
std::vector<Point> Speeds(const VehiclePath& p) {
  std::vector<Point> pts;
  std::size_t last = p.t_s.size();  // the last row with a position
  for (std::size_t i = 0; i < p.t_s.size(); ++i) {
    if (std::isfinite(p.vx_mps[i]) && std::isfinite(p.vy_mps[i])) {
      pts.push_back({p.t_s[i], std::hypot(p.vx_mps[i], p.vy_mps[i])});
      continue;
    }
    if (!std::isfinite(p.x_m[i]) || !std::isfinite(p.y_m[i])) continue;
    if (last < i && p.t_s[i] > p.t_s[last]) {
      const double d = std::hypot(p.x_m[i] - p.x_m[last], p.y_m[i] - p.y_m[last]);
      pts.push_back({0.5 * (p.t_s[i] + p.t_s[last]), d / (p.t_s[i] - p.t_s[last])});
    }
    last = i;
  }
  return pts;
}

double MaxSpeed(const std::vector<std::vector<Point>>& series) {
  double m = 0;
  for (const auto& s : series) {
    for (const Point& p : s) m = std::max(m, p.second);
  }
  return m;
}

void DrawImpactTimes(SvgPlot& plot, const Folder& f, double top) {
  if (f.reconstruction && f.reconstruction->Has("impact")) {
    const JsonNode t = (*f.reconstruction)["impact"]["t_s"];
    plot.Polyline({{t.Number(), 0}, {t.Number(), top}},
                  {"#555555", 1, "5 4", 0, "impact", t.Source()});
  }
  const std::optional<JsonNode>& events = f.events ? f.events : f.truth_events;
  if (!events || !events->Has("collisions")) return;
  const JsonNode c = (*events)["collisions"];
  for (std::size_t i = 0; i < c.Size(); ++i) {
    const JsonNode t = c.At(i)["t_s"];
    plot.Polyline({{t.Number(), 0}, {t.Number(), top}},
                  {"#999999", 1, "2 3", 0, f.events ? "collision" : "true collision", t.Source()});
  }
}

// A state's speed with its 95 % interval.
void DrawSpeedState(SvgPlot& plot, const Folder& f, const std::string& vehicle, const JsonNode& s) {
  const double t = s["t_s"].Number(), v = s["speed_mps"]["value"].Number();
  const std::string color = f.Color(vehicle);
  plot.Marker({t, v}, 3.5,
              {color, 1, "", 1, vehicle + " fit, 95 % interval",
               s.Source() + ".speed_mps = " + FormatNumber(v)});
  if (s["speed_mps"].Has("interval_95")) {
    const JsonNode iv = s["speed_mps"]["interval_95"];
    plot.ErrorBar(t, iv.At(0).Number(), iv.At(1).Number(), {color, 1.5, "", 0, "", iv.Source()});
  }
}

// Without an impact the whole track has one fit: its speed runs from the
// start's to the end's, the band between their 95 % intervals.
void DrawSpeedBand(SvgPlot& plot, const Folder& f, const std::string& vehicle, const JsonNode& v) {
  if (!v.Has("start") || !v.Has("end")) return;
  const JsonNode a = v["start"], b = v["end"];
  const std::string color = f.Color(vehicle);
  if (a["speed_mps"].Has("interval_95") && b["speed_mps"].Has("interval_95")) {
    const JsonNode ia = a["speed_mps"]["interval_95"], ib = b["speed_mps"]["interval_95"];
    plot.Polygon({{a["t_s"].Number(), ia.At(0).Number()},
                  {b["t_s"].Number(), ib.At(0).Number()},
                  {b["t_s"].Number(), ib.At(1).Number()},
                  {a["t_s"].Number(), ia.At(1).Number()}},
                 {color, 0.5, "", 0.18, "", ia.Source() + " to " + ib.Source()});
  }
  plot.Polyline({{a["t_s"].Number(), a["speed_mps"]["value"].Number()},
                 {b["t_s"].Number(), b["speed_mps"]["value"].Number()}},
                {color, 2, "", 0, vehicle + " fit (" + v["model"].String() + ")",
                 v.Source() + ": start.speed_mps.value to end.speed_mps.value"});
}

}  // namespace

void FloorSection(const Folder& f, HtmlPage& page) {
  if (f.tracked.empty() && f.simulated.empty() && !f.reconstruction) return;
  page.Heading("Paths on the floor");
  SvgPlot plot({1000, 560, "Paths on the floor (x east, y north)", "x [m]", "y [m]", true, {}});
  DrawPaths(plot, f, f.truth, "truth", "render/trajectory.csv", "2 3", 1.0);
  DrawPaths(plot, f, f.simulated, "simulated", "trajectory.csv", "", 1.5);
  DrawPaths(plot, f, f.tracked, "tracked", "tracks.csv", "", 1.5);
  std::vector<std::string> sources;
  if (!f.tracked.empty()) sources.push_back("tracks.csv (x_m, y_m)");
  if (!f.simulated.empty()) sources.push_back("trajectory.csv (x_m, y_m)");
  if (!f.truth.empty()) sources.push_back("render/trajectory.csv (the simulator's truth)");
  if (f.reconstruction) {
    const JsonNode vehicles = (*f.reconstruction)["vehicles"];
    for (const std::string& name : vehicles.Keys()) {
      for (const auto& [key, s] : FittedStates(vehicles[name])) DrawState(plot, f, name, key, s);
    }
    sources.push_back(
        "reconstruction.json \xE2\x86\x92 vehicles.*.{initial, pre_impact, post_impact | start, "
        "end}: x_m, y_m (value, sigma), xy_correlation, vx_mps, vy_mps");
    if (f.reconstruction->Has("impact") &&
        WindowImpact((*f.reconstruction)["impact"]).Has("point_m")) {
      const JsonNode p = WindowImpact((*f.reconstruction)["impact"])["point_m"];
      plot.Marker({p.At(0).Number(), p.At(1).Number()}, 5,
                  {"#000000", 1, "", 0, "impact point", p.Source()});
    }
  }
  DrawSimulationFitStarts(plot, f);
  if (f.simulation_fit) sources.push_back("simulation_fit.json \xE2\x86\x92 vehicles");
  page.Svg(plot.Render());
  std::string all;
  for (const std::string& s : sources) all += (all.empty() ? "" : "; ") + s;
  page.Source(all +
              ". Equal scale on both axes; ellipses are 95 % regions drawn to scale "
              "(sub-millimetre ones are too small to see here).");
}

void SpeedSection(const Folder& f, HtmlPage& page) {
  if (f.tracked.empty() && f.simulated.empty() && !f.reconstruction) return;
  page.Heading("Speed against time");
  SvgPlot plot({1000, 420, "Speed against time", "t [s]", "speed [m/s]", false, {0.0}});
  std::vector<std::vector<Point>> all;
  auto draw = [&](const std::vector<VehiclePath>& paths, const std::string& what,
                  const std::string& file, const std::string& dash, double width) {
    for (const VehiclePath& p : paths) {
      all.push_back(Speeds(p));
      plot.Polyline(all.back(),
                    {f.Color(p.name), width, dash, 0, p.name + " " + what, file + ": " + p.name});
    }
  };
  draw(f.truth, "truth", "render/trajectory.csv (vx_mps, vy_mps)", "2 3", 1.0);
  draw(f.simulated, "simulated", "trajectory.csv (vx_mps, vy_mps)", "", 1.5);
  draw(f.tracked, "tracked (finite differences)", "tracks.csv (x_m, y_m, t_s)", "", 1.0);
  if (f.reconstruction) {
    const JsonNode vehicles = (*f.reconstruction)["vehicles"];
    for (const std::string& name : vehicles.Keys()) {
      DrawSpeedBand(plot, f, name, vehicles[name]);
      for (const auto& [key, s] : FittedStates(vehicles[name])) {
        DrawSpeedState(plot, f, name, s);
        // The impact line reaches the top of every interval.
        all.push_back(
            {{0, s["speed_mps"].Has("interval_95") ? s["speed_mps"]["interval_95"].At(1).Number()
                                                   : s["speed_mps"]["value"].Number()}});
      }
    }
  }
  DrawImpactTimes(plot, f, std::max(MaxSpeed(all), 1e-3));
  page.Svg(plot.Render());
  std::vector<std::string> sources;
  if (!f.tracked.empty()) {
    sources.push_back(
        "tracked: the distance between consecutive positions of tracks.csv over "
        "their time step");
  }
  if (!f.simulated.empty()) sources.push_back("simulated: |(vx_mps, vy_mps)| of trajectory.csv");
  if (!f.truth.empty()) sources.push_back("truth: |(vx_mps, vy_mps)| of render/trajectory.csv");
  if (f.reconstruction) {
    sources.push_back(
        "fits: reconstruction.json \xE2\x86\x92 vehicles.*.*.speed_mps: value and "
        "interval_95");
    if (f.reconstruction->Has("impact")) {
      sources.push_back("impact: reconstruction.json \xE2\x86\x92 impact.t_s");
    }
  }
  if (f.events || f.truth_events) {
    sources.push_back(std::string("collisions: ") + (f.events ? "" : "render/") +
                      "events.json \xE2\x86\x92 collisions[*].t_s");
  }
  page.Source(Joined(sources) + ".");
}

namespace {

struct ImpactBody {
  std::string name;
  Point centre;
  double heading_rad;
  Point p_before, p_after;  // momentum [N s]
  std::optional<double> pdof_deg;
  std::string source_before, source_after, source_pdof;
};

// The bodies of the reconstruction's impact: centres and velocities of the
// pre- and post-impact fits at the impact time, masses from the file.
std::vector<ImpactBody> ReconstructedBodies(const JsonNode& rec) {
  std::vector<ImpactBody> bodies;
  const JsonNode vehicles = rec["vehicles"], impact = rec["impact"];
  for (const std::string& name : vehicles.Keys()) {
    if (vehicles[name].Has("not_fitted")) continue;  // no kinematic windows
    const JsonNode v = vehicles[name], pre = v["pre_impact"], post = v["post_impact"];
    const double m = v["mass_kg"].Number();
    ImpactBody b;
    b.name = name;
    b.centre = {pre["x_m"]["value"].Number(), pre["y_m"]["value"].Number()};
    const double vx = pre["vx_mps"]["value"].Number(), vy = pre["vy_mps"]["value"].Number();
    const JsonNode h = pre["heading_deg"];
    b.heading_rad = h.IsNull() ? std::atan2(vy, vx) : core::RadFromDeg(h["value"].Number());
    b.p_before = {m * vx, m * vy};
    b.p_after = {m * post["vx_mps"]["value"].Number(), m * post["vy_mps"]["value"].Number()};
    b.source_before = v.Source() + ": mass_kg \xC3\x97 pre_impact.(vx_mps, vy_mps)";
    b.source_after = v.Source() + ": mass_kg \xC3\x97 post_impact.(vx_mps, vy_mps)";
    if (impact["pdof_deg"].Has(name)) {
      // The simulation's pulse gives an estimate, the windows a number.
      const JsonNode pdof = impact["pdof_deg"][name];
      const JsonNode value = pdof.IsObject() ? pdof["value"] : pdof;
      b.pdof_deg = value.Number();
      b.source_pdof = value.Source() + " (heading: pre_impact.heading_deg)";
    }
    bodies.push_back(b);
  }
  return bodies;
}

// The first collision of events.json, centres and headings from the
// trajectory at its time, masses from scenario.resolved.yaml.
std::vector<ImpactBody> SimulatedBodies(const Folder& f, const JsonNode& c,
                                        const std::vector<VehiclePath>& paths) {
  std::vector<ImpactBody> bodies;
  const double t = c["t_s"].Number();
  for (const VehiclePath& p : paths) {
    if (!c["before"].Has(p.name) || p.t_s.empty()) continue;
    const auto m = std::find_if(f.masses_kg.begin(), f.masses_kg.end(),
                                [&](const auto& e) { return e.first == p.name; });
    if (m == f.masses_kg.end()) continue;
    std::size_t i = 0;
    while (i + 1 < p.t_s.size() && p.t_s[i + 1] <= t) ++i;
    ImpactBody b;
    b.name = p.name;
    b.centre = {p.x_m[i], p.y_m[i]};
    b.heading_rad = core::RadFromDeg(p.heading_deg[i]);
    const JsonNode before = c["before"][p.name], after = c["after"][p.name];
    b.p_before = {m->second * before["vx_mps"].Number(), m->second * before["vy_mps"].Number()};
    b.p_after = {m->second * after["vx_mps"].Number(), m->second * after["vy_mps"].Number()};
    b.source_before = before.Source() + " \xC3\x97 mass_kg (scenario.resolved.yaml)";
    b.source_after = after.Source() + " \xC3\x97 mass_kg (scenario.resolved.yaml)";
    if (c["pdof_deg"].Has(p.name)) {
      b.pdof_deg = c["pdof_deg"][p.name].Number();
      b.source_pdof = c["pdof_deg"][p.name].Source() + " (heading: trajectory.csv)";
    }
    bodies.push_back(b);
  }
  return bodies;
}

void DrawImpact(SvgPlot& plot, const Folder& f, const std::vector<ImpactBody>& bodies,
                const JsonNode& point, const JsonNode& normal, double& metres_per_ns) {
  double p_max = 1e-12;
  for (const ImpactBody& b : bodies) {
    p_max = std::max({p_max, std::hypot(b.p_before.first, b.p_before.second),
                      std::hypot(b.p_after.first, b.p_after.second)});
  }
  metres_per_ns = 0.15 / p_max;  // the longest arrow 15 cm
  const double k = metres_per_ns;
  for (const ImpactBody& b : bodies) {
    const std::string color = f.Color(b.name);
    const auto [cx, cy] = b.centre;
    plot.Marker(b.centre, 4, {color, 1, "", 1, "", b.name + " centre at the impact"});
    plot.Label(b.centre, b.name, color);
    plot.Arrow(b.centre, {cx + k * b.p_before.first, cy + k * b.p_before.second},
               {color, 2.5, "", 0, "momentum before", b.source_before});
    plot.Arrow(b.centre, {cx + k * b.p_after.first, cy + k * b.p_after.second},
               {color, 2, "6 3", 0, "momentum after", b.source_after});
    if (b.pdof_deg) {
      // The force comes from pdof in the vehicle's frame: the arrow points at the centre.
      const double a = b.heading_rad + core::RadFromDeg(*b.pdof_deg);
      plot.Arrow({cx + 0.09 * std::cos(a), cy + 0.09 * std::sin(a)},
                 {cx + 0.015 * std::cos(a), cy + 0.015 * std::sin(a)},
                 {"#444444", 1.5, "1 2", 0, "direction of the force",
                  b.source_pdof + " = " + FormatNumber(*b.pdof_deg) + " deg"});
    }
  }
  const Point c{point.At(0).Number(), point.At(1).Number()};
  plot.Marker(c, 5, {"#000000", 1, "", 1, "contact point", point.Source()});
  const Point n{normal.At(0).Number(), normal.At(1).Number()};
  plot.Arrow(c, {c.first + 0.06 * n.first, c.second + 0.06 * n.second},
             {"#000000", 1, "", 0, "contact normal (6 cm)", normal.Source()});
}

}  // namespace

void ImpactSection(const Folder& f, HtmlPage& page) {
  std::vector<ImpactBody> bodies;
  std::optional<JsonNode> point, normal;
  std::string source;
  if (f.reconstruction && f.reconstruction->Has("impact")) {
    // Without the kinematic windows there are no fitted centres to draw.
    if (WindowImpact((*f.reconstruction)["impact"]).Has("not_fitted")) return;
    bodies = ReconstructedBodies(*f.reconstruction);
    const JsonNode w = WindowImpact((*f.reconstruction)["impact"]);
    point = w["point_m"];
    normal = w["normal"];
    source =
        "reconstruction.json \xE2\x86\x92 vehicles.*.{pre_impact, post_impact} (x_m, y_m, "
        "vx_mps, vy_mps, heading_deg), mass_kg; impact.pdof_deg; " +
        w.Source() + ".point_m (the midpoint of the centres), normal";
  } else if (f.events && f.events->Has("collisions") && (*f.events)["collisions"].Size() > 0) {
    const JsonNode c = (*f.events)["collisions"].At(0);
    bodies = SimulatedBodies(f, c, f.simulated);
    point = c["point_m"];
    normal = c["normal"];
    source = c.Source() +
             ": before, after, pdof_deg, point_m, normal; masses from "
             "scenario.resolved.yaml; centres and headings from trajectory.csv at t_s";
  }
  if (bodies.empty() || !point) return;
  page.Heading("The impact");
  SvgPlot plot({760,
                560,
                "Impact: momentum before and after, direction of force",
                "x [m]",
                "y [m]",
                true,
                {}});
  double metres_per_ns = 0;
  DrawImpact(plot, f, bodies, *point, *normal, metres_per_ns);
  page.Svg(plot.Render());
  page.Source(source + ". Momentum arrows from each centre, 1 N s drawn as " +
              FormatNumber(metres_per_ns, 3) +
              " m; the force arrows point along the force, at the centre.");
}

}  // namespace crashlab::report
