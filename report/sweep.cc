// The report's sweep section (report/sections.h): a sweep folder's draws
// (sweep.csv, sweep.json): the outcome's distribution in numbers, the Δv
// histograms, and the Δv against each varied input.
#include <algorithm>
#include <cmath>

#include "report/sections.h"

namespace crashlab::report {
namespace {

const char* const kColors[] = {"#d62728", "#1f77b4"};

// The finite values of a column, in row order.
std::vector<double> Values(const CsvTable& t, const std::string& column) {
  std::vector<double> v;
  const int c = t.RequireColumn(column);
  for (std::size_t r = 0; r < t.Rows(); ++r) {
    const double x = t.Number(r, c);
    if (std::isfinite(x)) v.push_back(x);
  }
  return v;
}

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void SummaryTable(const CsvTable& t, HtmlPage& page) {
  Table table;
  table.header = {"outcome", "draws", "mean", "σ", "2.5 %", "median", "97.5 %"};
  for (const char* column :
       {"speed_before_1_mps", "speed_before_2_mps", "delta_v_1_mps", "delta_v_2_mps", "restitution",
        "impulse_ns", "energy_lost_j", "impact_t_s"}) {
    const std::vector<double> v = Values(t, column);
    if (v.empty()) continue;
    double mean = 0.0, ss = 0.0;
    for (const double x : v) mean += x / static_cast<double>(v.size());
    for (const double x : v) ss += (x - mean) * (x - mean);
    const double sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
    const std::string source = t.file() + ": " + column;
    auto num = [&](double x) { return Cell{FormatNumber(x, 4), source, true}; };
    table.rows.push_back({Cell{column, source, false}, Cell{std::to_string(v.size()), source, true},
                          num(mean), num(sd), num(Quantile(v, 0.025)), num(Quantile(v, 0.5)),
                          num(Quantile(v, 0.975))});
  }
  table.source = t.file() + " (the draws that collided)";
  page.AddTable(table);
}

// Histograms of both vehicles' Δv, on one axis.
void DeltaVHistogram(const CsvTable& t, HtmlPage& page) {
  const std::vector<double> a = Values(t, "delta_v_1_mps"), b = Values(t, "delta_v_2_mps");
  if (a.empty() && b.empty()) return;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto* v : {&a, &b}) {
    for (const double x : *v) lo = std::min(lo, x), hi = std::max(hi, x);
  }
  const int bins = 20;
  const double width = hi > lo ? (hi - lo) / bins : 1e-3;
  SvgPlot::Options o;
  o.title = "\xCE\x94v of the draws";
  o.x_label = "\xCE\x94v [m/s]";
  o.y_label = "draws";
  o.height_px = 320;
  o.include_y = {0.0};
  SvgPlot plot(o);
  int k = 0;
  for (const auto* v : {&a, &b}) {
    std::vector<int> count(bins, 0);
    for (const double x : *v) {
      count[std::min(bins - 1, static_cast<int>((x - lo) / width))] += 1;
    }
    Style s;
    s.color = kColors[k];
    s.fill_opacity = 0.35;
    s.label = "vehicle " + std::to_string(++k);
    for (int i = 0; i < bins; ++i) {
      if (count[i] == 0) continue;
      const double x0 = lo + i * width, x1 = x0 + width, y = count[i];
      s.tooltip = std::to_string(count[i]) + " draws";
      plot.Polygon({{x0, 0.0}, {x0, y}, {x1, y}, {x1, 0.0}}, s);
    }
  }
  page.Svg(plot.Render());
}

// Vehicle 1's Δv against the varied input `column`.
void AgainstInput(const CsvTable& t, const std::string& column, HtmlPage& page) {
  const int x = t.RequireColumn(column), y1 = t.RequireColumn("delta_v_1_mps"),
            y2 = t.RequireColumn("delta_v_2_mps");
  SvgPlot::Options o;
  o.title = "\xCE\x94v against " + column;
  o.x_label = column;
  o.y_label = "\xCE\x94v [m/s]";
  o.height_px = 300;
  SvgPlot plot(o);
  bool any = false;
  for (std::size_t r = 0; r < t.Rows(); ++r) {
    double xv = 0.0;
    try {
      xv = t.Number(r, x);
    } catch (const std::exception&) {
      return;  // a choice of words, not a number: nothing to plot against
    }
    for (int k = 0; k < 2; ++k) {
      const double yv = t.Number(r, k == 0 ? y1 : y2);
      if (!std::isfinite(xv) || !std::isfinite(yv)) continue;
      Style s;
      s.color = kColors[k];
      s.label = "vehicle " + std::to_string(k + 1);
      s.tooltip = "draw " + t.Text(r, 0);
      plot.Marker({xv, yv}, 2.0, s);
      any = true;
    }
  }
  if (any) page.Svg(plot.Render());
}

}  // namespace

void SweepSection(const Folder& f, HtmlPage& page) {
  if (!f.sweep || !f.sweep_manifest) return;
  const CsvTable& t = *f.sweep;
  const JsonNode& m = *f.sweep_manifest;
  std::vector<std::string> varied;
  const JsonNode columns = m["columns"];
  for (std::size_t i = 1; i < columns.Size() && columns.At(i).String() != "status"; ++i) {
    varied.push_back(columns.At(i).String());
  }
  page.Heading("Sweep");
  std::string fields;
  for (const std::string& v : varied) fields += (fields.empty() ? "" : ", ") + v;
  int collided = 0;
  const int c = t.RequireColumn("collided");
  for (std::size_t r = 0; r < t.Rows(); ++r) collided += t.Text(r, c) == "yes";
  std::string shard;
  if (m["shard"]["count"].Number() > 1) {
    shard = " This folder is shard " + FormatNumber(m["shard"]["index"].Number(), 6) + " of " +
            FormatNumber(m["shard"]["count"].Number(), 6) + " ('crashlab merge' joins them).";
  }
  page.Paragraph(std::to_string(m["inputs"].Size()) + " draws of " + m["input"].String() +
                 ", varying " + fields + ": " + std::to_string(t.Rows()) + " here, " +
                 std::to_string(collided) + " collided, " + FormatNumber(m["failed"].Number(), 9) +
                 " failed." + shard);
  SummaryTable(t, page);
  DeltaVHistogram(t, page);
  for (const std::string& v : varied) AgainstInput(t, v, page);
  page.Source(t.file() + " (one row per draw)");
}

}  // namespace crashlab::report
