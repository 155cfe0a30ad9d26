// Inline SVG plots (report/svg.h).
#include "report/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/units.h"

namespace crashlab::report {
namespace {

// A pixel coordinate in an attribute: two decimals, no locale.
std::string Px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", std::isfinite(v) ? v : 0.0);
  return buf;
}

constexpr double kLeftPx = 70, kRightPx = 16, kTopPx = 30, kBottomPx = 46;

std::string StrokeAttributes(const Style& s) {
  std::string a = " stroke=\"" + EscapeXml(s.color) + "\" stroke-width=\"" + Px(s.width_px) + "\"";
  if (!s.dash.empty()) a += " stroke-dasharray=\"" + EscapeXml(s.dash) + "\"";
  if (s.fill_opacity > 0) {
    a += " fill=\"" + EscapeXml(s.color) + "\" fill-opacity=\"" + Px(s.fill_opacity) + "\"";
  } else {
    a += " fill=\"none\"";
  }
  return a;
}

// The element's hover text, or nothing.
std::string TitleElement(const Style& s) {
  return s.tooltip.empty() ? std::string() : "<title>" + EscapeXml(s.tooltip) + "</title>";
}

}  // namespace

std::string EscapeXml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        if (c < 0x20 && ch != '\t' && ch != '\n') {
          out += "\xEF\xBF\xBD";
        } else {
          out += ch;
        }
    }
  }
  return out;
}

std::string FormatNumber(double value, int significant) {
  if (!std::isfinite(value)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", std::clamp(significant, 1, 17), value);
  std::string s = buf;
  return s == "-0" ? "0" : s;
}

std::string FormatFixed(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 12), value);
  std::string s = buf;
  // "-0.0000" is 0 to the digits shown.
  return s.find_first_not_of("-0.") == std::string::npos && s[0] == '-' ? s.substr(1) : s;
}

double NiceStep(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return 0;
  if (lo > hi) std::swap(lo, hi);
  double span = hi - lo;
  if (span <= 0) span = std::max(std::abs(lo), 1.0);
  const double raw = span / std::max(target, 1);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / power;
  const double nice = fraction < 1.5 ? 1 : fraction < 3.5 ? 2 : fraction < 7.5 ? 5 : 10;
  return nice * power;
}

namespace {

// The multiples of `step` in [lo, hi], each the double nearest its decimal
// value (3 x 0.2 is 0.6, not 0.6000000000000001): the step's mantissa times
// k, scaled by its power of ten.
std::vector<double> TicksAt(double lo, double hi, double step) {
  std::vector<double> ticks;
  if (!(step > 0) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const int exponent = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  const double power = std::pow(10.0, std::abs(exponent));
  const double mantissa = std::round(exponent < 0 ? step * power : step / power);
  const double eps = 1e-9 * step;
  for (double k = std::ceil((lo - eps) / step); k * step <= hi + eps; k += 1) {
    const double t = exponent < 0 ? k * mantissa / power : k * mantissa * power;
    ticks.push_back(t == 0 ? 0.0 : t);
    if (ticks.size() > 100) break;
  }
  return ticks;
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  const double step = NiceStep(lo, hi, target);
  if (lo == hi) {
    lo -= step;
    hi += step;
  }
  return TicksAt(lo, hi, step);
}

struct SvgPlot::Frame {
  double x_lo, x_hi, y_lo, y_hi;
  double left, top, width, height;
  double X(double x) const { return left + (x - x_lo) / (x_hi - x_lo) * width; }
  double Y(double y) const { return top + (y_hi - y) / (y_hi - y_lo) * height; }
  double ScaleX() const { return width / (x_hi - x_lo); }
  double ScaleY() const { return height / (y_hi - y_lo); }
};

SvgPlot::SvgPlot(Options options) : options_(std::move(options)) {
  x_lo_ = y_lo_ = std::numeric_limits<double>::infinity();
  x_hi_ = y_hi_ = -std::numeric_limits<double>::infinity();
  for (double y : options_.include_y) {
    y_lo_ = std::min(y_lo_, y);
    y_hi_ = std::max(y_hi_, y);
  }
}

void SvgPlot::Add(Item item) {
  auto extend = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x_lo_ = std::min(x_lo_, x);
    x_hi_ = std::max(x_hi_, x);
    y_lo_ = std::min(y_lo_, y);
    y_hi_ = std::max(y_hi_, y);
    empty_ = false;
  };
  for (const Point& p : item.points) {
    if (item.kind == Kind::kEllipse) {
      const double r = std::max(item.a, item.b);
      extend(p.first - r, p.second - r);
      extend(p.first + r, p.second + r);
    } else {
      extend(p.first, p.second);
    }
  }
  items_.push_back(std::move(item));
}

void SvgPlot::Polyline(const std::vector<Point>& points, const Style& style) {
  if (points.size() >= 2) Add({Kind::kPolyline, points, 0, 0, 0, style, ""});
}
void SvgPlot::Polygon(const std::vector<Point>& points, const Style& style) {
  if (points.size() >= 3) Add({Kind::kPolygon, points, 0, 0, 0, style, ""});
}
void SvgPlot::Ellipse(Point centre, double rx, double ry, double angle_rad, const Style& style) {
  if (std::isfinite(rx) && std::isfinite(ry) && rx > 0 && ry > 0) {
    Add({Kind::kEllipse, {centre}, rx, ry, angle_rad, style, ""});
  }
}
void SvgPlot::Arrow(Point from, Point to, const Style& style) {
  Add({Kind::kArrow, {from, to}, 0, 0, 0, style, ""});
}
void SvgPlot::Marker(Point at, double radius_px, const Style& style) {
  Add({Kind::kMarker, {at}, radius_px, 0, 0, style, ""});
}
void SvgPlot::ErrorBar(double x, double lo, double hi, const Style& style) {
  if (std::isfinite(lo) && std::isfinite(hi)) {
    Add({Kind::kErrorBar, {{x, lo}, {x, hi}}, 0, 0, 0, style, ""});
  }
}
void SvgPlot::Label(Point at, const std::string& text, const std::string& color, double down_px) {
  Style s;
  s.color = color;
  Add({Kind::kLabel, {at}, down_px, 0, 0, s, text});
}

SvgPlot::Frame SvgPlot::MakeFrame() const {
  Frame f;
  f.left = kLeftPx;
  f.top = kTopPx;
  const double legend = LegendWidth();
  f.width = std::max(options_.width_px - kLeftPx - kRightPx - (legend > 0 ? legend + 10 : 0), 10.0);
  f.height = std::max(options_.height_px - kTopPx - kBottomPx, 10.0);
  double x_lo = empty_ ? 0 : x_lo_, x_hi = empty_ ? 1 : x_hi_;
  double y_lo = std::isfinite(y_lo_) ? y_lo_ : 0, y_hi = std::isfinite(y_hi_) ? y_hi_ : 1;
  auto widen = [](double& lo, double& hi) {
    const double span = hi - lo;
    const double pad = span > 0 ? 0.05 * span : std::max(std::abs(lo) * 0.1, 0.5);
    lo -= pad;
    hi += pad;
  };
  widen(x_lo, x_hi);
  widen(y_lo, y_hi);
  if (options_.equal_scale) {
    // The same metres per pixel on both axes: the narrower range grows.
    const double scale = std::min(f.width / (x_hi - x_lo), f.height / (y_hi - y_lo));
    const double x_mid = 0.5 * (x_lo + x_hi), y_mid = 0.5 * (y_lo + y_hi);
    x_lo = x_mid - 0.5 * f.width / scale;
    x_hi = x_mid + 0.5 * f.width / scale;
    y_lo = y_mid - 0.5 * f.height / scale;
    y_hi = y_mid + 0.5 * f.height / scale;
  }
  f.x_lo = x_lo;
  f.x_hi = x_hi;
  f.y_lo = y_lo;
  f.y_hi = y_hi;
  return f;
}

std::string SvgPlot::Axes(const Frame& f) const {
  std::string s = "<rect x=\"" + Px(f.left) + "\" y=\"" + Px(f.top) + "\" width=\"" + Px(f.width) +
                  "\" height=\"" + Px(f.height) + "\" fill=\"#ffffff\" stroke=\"#888888\"/>\n";
  const double step_x = NiceStep(f.x_lo, f.x_hi, options_.equal_scale ? 8 : 7);
  const double step_y = options_.equal_scale ? step_x : NiceStep(f.y_lo, f.y_hi, 6);
  for (double t : TicksAt(f.x_lo, f.x_hi, step_x)) {
    const std::string x = Px(f.X(t));
    s += "<line x1=\"" + x + "\" y1=\"" + Px(f.top) + "\" x2=\"" + x + "\" y2=\"" +
         Px(f.top + f.height) + "\" stroke=\"#e4e4e4\"/>";
    s += "<text x=\"" + x + "\" y=\"" + Px(f.top + f.height + 15) +
         "\" text-anchor=\"middle\" class=\"tick\">" + FormatNumber(t, 6) + "</text>\n";
  }
  for (double t : TicksAt(f.y_lo, f.y_hi, step_y)) {
    const std::string y = Px(f.Y(t));
    s += "<line x1=\"" + Px(f.left) + "\" y1=\"" + y + "\" x2=\"" + Px(f.left + f.width) +
         "\" y2=\"" + y + "\" stroke=\"#e4e4e4\"/>";
    s += "<text x=\"" + Px(f.left - 5) + "\" y=\"" + Px(f.Y(t) + 4) +
         "\" text-anchor=\"end\" class=\"tick\">" + FormatNumber(t, 6) + "</text>\n";
  }
  s += "<text x=\"" + Px(f.left + f.width / 2) + "\" y=\"" + Px(options_.height_px - 8) +
       "\" text-anchor=\"middle\">" + EscapeXml(options_.x_label) + "</text>\n";
  s += "<text transform=\"translate(14 " + Px(f.top + f.height / 2) +
       ") rotate(-90)\" text-anchor=\"middle\">" + EscapeXml(options_.y_label) + "</text>\n";
  s += "<text x=\"" + Px(f.left) + "\" y=\"18\" class=\"title\">" + EscapeXml(options_.title) +
       "</text>\n";
  return s;
}

std::string SvgPlot::Items(const Frame& f) const {
  std::string s;
  for (const Item& it : items_) {
    const std::string stroke = StrokeAttributes(it.style), title = TitleElement(it.style);
    switch (it.kind) {
      case Kind::kPolyline:
      case Kind::kPolygon: {
        std::string pts;
        for (const Point& p : it.points) {
          if (!pts.empty()) pts += ' ';
          pts += Px(f.X(p.first)) + "," + Px(f.Y(p.second));
        }
        s += std::string(it.kind == Kind::kPolyline ? "<polyline" : "<polygon") + " points=\"" +
             pts + "\"" + stroke + " stroke-linejoin=\"round\">" + title +
             (it.kind == Kind::kPolyline ? "</polyline>\n" : "</polygon>\n");
        break;
      }
      case Kind::kEllipse: {
        const double cx = f.X(it.points[0].first), cy = f.Y(it.points[0].second);
        const double deg = -core::DegFromRad(it.c);
        s += "<ellipse cx=\"" + Px(cx) + "\" cy=\"" + Px(cy) + "\" rx=\"" + Px(it.a * f.ScaleX()) +
             "\" ry=\"" + Px(it.b * f.ScaleY()) + "\" transform=\"rotate(" + Px(deg) + " " +
             Px(cx) + " " + Px(cy) + ")\"" + stroke + ">" + title + "</ellipse>\n";
        break;
      }
      case Kind::kArrow: {
        const double x0 = f.X(it.points[0].first), y0 = f.Y(it.points[0].second);
        const double x1 = f.X(it.points[1].first), y1 = f.Y(it.points[1].second);
        const double len = std::hypot(x1 - x0, y1 - y0);
        s += "<g class=\"arrow\">" + title + "<line x1=\"" + Px(x0) + "\" y1=\"" + Px(y0) +
             "\" x2=\"" + Px(x1) + "\" y2=\"" + Px(y1) + "\"" + stroke + "/>";
        if (len > 1e-9) {
          // The head: 9 px long, 3.5 px to each side, drawn at the tip.
          const double ux = (x1 - x0) / len, uy = (y1 - y0) / len;
          const double hx = x1 - 9 * ux, hy = y1 - 9 * uy;
          s += "<polygon points=\"" + Px(x1) + "," + Px(y1) + " " + Px(hx - 3.5 * uy) + "," +
               Px(hy + 3.5 * ux) + " " + Px(hx + 3.5 * uy) + "," + Px(hy - 3.5 * ux) +
               "\" fill=\"" + EscapeXml(it.style.color) + "\"/>";
        }
        s += "</g>\n";
        break;
      }
      case Kind::kMarker: {
        Style filled = it.style;
        if (filled.fill_opacity <= 0) filled.fill_opacity = 1;
        s += "<circle cx=\"" + Px(f.X(it.points[0].first)) + "\" cy=\"" +
             Px(f.Y(it.points[0].second)) + "\" r=\"" + Px(it.a) + "\"" + StrokeAttributes(filled) +
             ">" + title + "</circle>\n";
        break;
      }
      case Kind::kErrorBar: {
        const double x = f.X(it.points[0].first);
        const double y0 = f.Y(it.points[0].second), y1 = f.Y(it.points[1].second);
        s += "<path d=\"M" + Px(x) + " " + Px(y0) + "V" + Px(y1) + "M" + Px(x - 4) + " " + Px(y0) +
             "h8M" + Px(x - 4) + " " + Px(y1) + "h8\"" + stroke + ">" + title + "</path>\n";
        break;
      }
      case Kind::kLabel:
        s += "<text x=\"" + Px(f.X(it.points[0].first) + 4) + "\" y=\"" +
             Px(f.Y(it.points[0].second) - 4 + it.a) + "\" fill=\"" + EscapeXml(it.style.color) +
             "\">" + EscapeXml(it.text) + "</text>\n";
        break;
    }
  }
  return s;
}

std::vector<const Style*> SvgPlot::LegendEntries() const {
  std::vector<const Style*> entries;
  for (const Item& it : items_) {
    if (it.style.label.empty()) continue;
    const bool seen = std::any_of(entries.begin(), entries.end(),
                                  [&](const Style* e) { return e->label == it.style.label; });
    if (!seen) entries.push_back(&it.style);
  }
  return entries;
}

double SvgPlot::LegendWidth() const {
  std::size_t longest = 0;
  const std::vector<const Style*> entries = LegendEntries();
  for (const Style* e : entries) longest = std::max(longest, e->label.size());
  return entries.empty() ? 0.0 : 40 + 6.2 * static_cast<double>(longest);
}

std::string SvgPlot::Legend(const Frame& f) const {
  const std::vector<const Style*> entries = LegendEntries();
  if (entries.empty()) return "";
  // Beside the plot, right of it: it never hides data.
  const double w = LegendWidth(), h = 8 + 16.0 * entries.size();
  const double x = f.left + f.width + 10, y = f.top;
  std::string s = "<g class=\"legend\"><rect x=\"" + Px(x) + "\" y=\"" + Px(y) + "\" width=\"" +
                  Px(w) + "\" height=\"" + Px(h) +
                  "\" fill=\"#ffffff\" fill-opacity=\"0.85\" stroke=\"#bbbbbb\"/>";
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double yy = y + 14 + 16.0 * i;
    Style line = *entries[i];
    line.fill_opacity = 0;
    if (line.width_px < 2 && entries[i]->fill_opacity > 0) line.width_px = 6;
    s += "<line x1=\"" + Px(x + 6) + "\" y1=\"" + Px(yy - 4) + "\" x2=\"" + Px(x + 30) +
         "\" y2=\"" + Px(yy - 4) + "\"" + StrokeAttributes(line) + "/><text x=\"" + Px(x + 36) +
         "\" y=\"" + Px(yy) + "\">" + EscapeXml(entries[i]->label) + "</text>";
  }
  return s + "</g>\n";
}

std::string SvgPlot::Render() const {
  const Frame f = MakeFrame();
  // No xmlns on a page: inline SVG in HTML needs none, and the page names no
  // URL at all. A file of its own needs it to be read as SVG.
  std::string s = std::string("<svg") +
                  (options_.standalone ? " xmlns=\"http://www.w3.org/2000/svg\"" : "") +
                  " width=\"" + Px(options_.width_px) + "\" height=\"" + Px(options_.height_px) +
                  "\" viewBox=\"0 0 " + Px(options_.width_px) + " " + Px(options_.height_px) +
                  "\" class=\"plot\" role=\"img\">\n";
  s += "<title>" + EscapeXml(options_.title) + "</title>\n";
  if (options_.standalone) {
    // The page's text styles (report/html.cc), for the file read by itself.
    s += "<style>text{font-family:sans-serif;font-size:12px;fill:#222}"
         "text.tick{font-size:11px;fill:#555}text.title{font-size:14px;font-weight:bold}</style>\n"
         "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  }
  s += Axes(f);
  s += "<g>" + Items(f) + "</g>\n";
  s += Legend(f);
  return s + "</svg>\n";
}

}  // namespace crashlab::report
