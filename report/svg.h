// Inline SVG plots for the report page (report/report.h): axes with ticks at
// nice numbers, polylines, filled bands, ellipses, arrows, markers, error
// bars and a legend, written as text. No script, no external reference: the
// SVG is meant to sit inside an HTML page whose Content-Security-Policy
// forbids every request. The same calls give the same bytes.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace crashlab::report {

// `text` with &, <, >, " and ' replaced by character references, fit for XML
// and HTML text and attribute values alike. Control characters other than tab
// and line feed become U+FFFD (XML forbids them).
std::string EscapeXml(std::string_view text);

// `value` with `significant` digits, without a locale ("%.*g"): "0.1234",
// "1.5e-05"; "n/a" for NaN or infinity.
std::string FormatNumber(double value, int significant = 4);
// `value` with `decimals` digits after the point ("%.*f"): "-0.8002"; "n/a"
// for NaN or infinity.
std::string FormatFixed(double value, int decimals);

// Ticks covering [lo, hi] at a step of 1, 2 or 5 times a power of ten, about
// `target` of them, each a multiple of the step, all within [lo, hi] (up to a
// rounding of 1e-9 steps). lo == hi gives ticks around the value; lo > hi are
// swapped; non-finite bounds give no ticks.
std::vector<double> NiceTicks(double lo, double hi, int target = 6);
// The step NiceTicks uses for [lo, hi].
double NiceStep(double lo, double hi, int target = 6);

// How a series is drawn. `label`: its legend entry (empty: none); `tooltip`:
// an SVG <title> shown on hovering (the series' source, say).
struct Style {
  std::string color = "#333333";
  double width_px = 1.5;
  std::string dash;         // SVG stroke-dasharray, "4 3"; empty: solid
  double fill_opacity = 0;  // > 0: filled in `color` at this opacity
  std::string label;
  std::string tooltip;
};

using Point = std::pair<double, double>;  // data units (x, y)

class SvgPlot {
 public:
  struct Options {
    double width_px = 720;
    double height_px = 420;
    std::string title;
    std::string x_label;
    std::string y_label;
    // One data unit is as long on both axes (a floor plan: x east, y north).
    bool equal_scale = false;
    // Always include these in the axes' ranges (0 on a speed axis, say).
    std::vector<double> include_y;
    // A file of its own (an .svg opened by itself) rather than a figure on a
    // page: with the SVG namespace, a white ground and the page's text styles.
    bool standalone = false;
  };

  explicit SvgPlot(Options options);

  void Polyline(const std::vector<Point>& points, const Style& style);
  // A closed, filled region (a confidence band).
  void Polygon(const std::vector<Point>& points, const Style& style);
  // Centre and semi-axes in data units, `angle_rad` counter-clockwise from +x
  // (honoured as drawn only with equal_scale).
  void Ellipse(Point centre, double rx, double ry, double angle_rad, const Style& style);
  void Arrow(Point from, Point to, const Style& style);
  void Marker(Point at, double radius_px, const Style& style);
  // A vertical bar from (x, lo) to (x, hi) with caps.
  void ErrorBar(double x, double lo, double hi, const Style& style);
  // Text above and right of `at`; `down_px` lower (labels of nearby points
  // stacked so that they do not overlap).
  void Label(Point at, const std::string& text, const std::string& color = "#333333",
             double down_px = 0);

  // The <svg> element, sized width_px x height_px. A plot with nothing in it
  // has axes over [0, 1].
  std::string Render() const;

 private:
  enum class Kind { kPolyline, kPolygon, kEllipse, kArrow, kMarker, kErrorBar, kLabel };
  struct Item {
    Kind kind;
    std::vector<Point> points;
    double a = 0, b = 0, c = 0;  // ellipse rx, ry, angle; marker radius; label down_px
    Style style;
    std::string text;
  };
  struct Frame;  // the data-to-pixel mapping of one rendering (svg.cc)

  void Add(Item item);
  Frame MakeFrame() const;
  std::string Axes(const Frame& f) const;
  std::string Items(const Frame& f) const;
  std::string Legend(const Frame& f) const;
  std::vector<const Style*> LegendEntries() const;  // one per label, first use first
  double LegendWidth() const;                       // [px]; 0 without a legend

  Options options_;
  std::vector<Item> items_;
  double x_lo_, x_hi_, y_lo_, y_hi_;
  bool empty_ = true;
};

}  // namespace crashlab::report
