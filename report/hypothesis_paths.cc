// The floor plan of the hypotheses' predicted paths (report/hypothesis_paths.h).
#include "report/hypothesis_paths.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crashlab::report {
namespace {

// Each hypothesis' look, by its place in the list: seven colours and seven
// dash patterns, so that two paths drawn over each other still differ.
const char* const kColors[] = {"#d62728", "#1f77b4", "#2ca02c", "#ff7f0e",
                               "#9467bd", "#8c564b", "#e377c2"};
const char* const kDashes[] = {"", "9 4", "2 3", "12 3 3 3", "6 6", "1 5", "14 4 2 4 2 4"};
constexpr std::size_t kLooks = 7;
constexpr double kLineStepPx = 14;  // one label's height
constexpr double kCharPx = 7;       // a label's character's width, about

}  // namespace

double PathLength(const std::vector<Point>& points) {
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double d =
        std::hypot(points[i].first - points[i - 1].first, points[i].second - points[i - 1].second);
    if (std::isfinite(d)) length += d;
  }
  return length;
}

std::string FormatLength(double metres) {
  if (!std::isfinite(metres)) return "n/a";
  const double m = std::abs(metres);
  if (m < 0.1) return FormatNumber(1000 * metres, 2) + " mm";
  if (m >= 10) return FormatFixed(metres, 0) + " m";
  return FormatNumber(metres, 2) + " m";
}

std::string HypothesisPathsSvg(const HypothesisFigure& figure) {
  SvgPlot::Options o;
  o.width_px = 900;
  o.height_px = 600;
  o.title = figure.title;
  o.x_label = "x [m]";
  o.y_label = "y [m]";
  o.equal_scale = true;
  o.standalone = figure.standalone;
  SvgPlot plot(o);

  // A label that would overlap one placed before is moved down a line, until
  // it does not. Where it falls is estimated from the data's extent and the
  // plot's size (SvgPlot's own frame, less a legend's width): close enough
  // to keep labels of ends that nearly coincide apart.
  const double inf = std::numeric_limits<double>::infinity();
  double x_lo = inf, x_hi = -inf, y_lo = inf, y_hi = -inf;
  auto extend = [&](const Point& p) {
    x_lo = std::min(x_lo, p.first);
    x_hi = std::max(x_hi, p.first);
    y_lo = std::min(y_lo, p.second);
    y_hi = std::max(y_hi, p.second);
  };
  for (const Point& p : figure.lamps) extend(p);
  for (const Point& p : figure.observed) extend(p);
  for (const HypothesisPath& h : figure.paths) {
    for (const Point& p : h.points) extend(p);
  }
  if (figure.start) extend(*figure.start);
  const double px_per_m = std::min((o.width_px - 300) / std::max(1.1 * (x_hi - x_lo), 1e-3),
                                   (o.height_px - 76) / std::max(1.1 * (y_hi - y_lo), 1e-3));
  struct Box {
    double x0, x1, y0, y1;  // [px], y down
  };
  std::vector<Box> placed;
  auto label = [&](const Point& at, const std::string& text, const std::string& color) {
    const double x = at.first * px_per_m, y = -at.second * px_per_m;
    double down = 0;
    for (int line = 0; line < 12; ++line, down += kLineStepPx) {
      const Box b{x + 4, x + 4 + kCharPx * static_cast<double>(text.size()), y + down - 16,
                  y + down - 4};
      const bool overlaps = std::any_of(placed.begin(), placed.end(), [&](const Box& p) {
        return b.x0 < p.x1 && p.x0 < b.x1 && b.y0 < p.y1 && p.y0 < b.y1;
      });
      if (!overlaps || line == 11) {
        placed.push_back(b);
        break;
      }
    }
    plot.Label(at, text, color, down);
  };

  if (figure.observed.size() >= 2) {
    plot.Polyline(figure.observed,
                  {"#999999", 5, "", 0, "observed track", figure.observed_tooltip});
  }
  // Drawn in this order: the paths, the lamps under the paths' ends (a
  // robot that drives into the lamp ends on it), the start over them all (a
  // robot that barely moves ends beside it).
  for (std::size_t i = 0; i < figure.paths.size(); ++i) {
    const HypothesisPath& h = figure.paths[i];
    if (h.points.empty()) continue;
    const std::string entry = h.label + " (moves " + FormatLength(PathLength(h.points)) + ")";
    // A path of one point is a line of no length: it still has its legend entry.
    std::vector<Point> line = h.points;
    if (line.size() == 1) line.push_back(line.front());
    plot.Polyline(line, {kColors[i % kLooks], 2, kDashes[i % kLooks], 0, entry, h.tooltip});
  }
  for (const Point& lamp : figure.lamps) {
    plot.Marker(lamp, 8, {"#e6b800", 1.5, "", 0, "", "a lamp"});
  }
  for (std::size_t i = 0; i < figure.paths.size(); ++i) {
    const HypothesisPath& h = figure.paths[i];
    if (h.points.empty()) continue;
    plot.Marker(h.points.back(), 5, {kColors[i % kLooks], 1, "", 0, "", h.label + ": its end"});
  }
  if (figure.start) {
    plot.Marker(*figure.start, 3.5, {"#000000", 1, "", 0, "", "the start"});
    label(*figure.start, "start", "#000000");
  }
  for (const Point& lamp : figure.lamps) label(lamp, "lamp", "#8a6d00");
  for (std::size_t i = 0; i < figure.paths.size(); ++i) {
    const HypothesisPath& h = figure.paths[i];
    if (!h.points.empty()) label(h.points.back(), h.label, kColors[i % kLooks]);
  }
  return plot.Render();
}

}  // namespace crashlab::report
