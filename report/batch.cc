// The report's batch section (report/sections.h): a batch folder's table
// (batch.csv) and what batch.json says of the run: every input's speeds, Δv,
// verdict and warnings, the failed ones with their message, and the Δv of
// every input in one plot.
#include <cmath>

#include "report/sections.h"

namespace crashlab::report {
namespace {

std::string Source(const CsvTable& t, std::size_t row, const std::string& column) {
  return t.file() + ", row " + std::to_string(row + 1) + ": " + column;
}

Cell TextCell(const CsvTable& t, std::size_t row, const std::string& column) {
  return {t.Text(row, t.RequireColumn(column)), Source(t, row, column), false};
}

// "value ± sigma" from a column and its sigma column; "" where empty.
Cell EstimateCell(const CsvTable& t, std::size_t row, const std::string& value,
                  const std::string& sigma) {
  const double v = t.Number(row, t.RequireColumn(value));
  if (!std::isfinite(v)) return {"", "", true};
  const double s = t.Number(row, t.RequireColumn(sigma));
  const std::string text = std::isfinite(s) ? FormatNumber(v, 4) + " \xC2\xB1 " + FormatNumber(s, 2)
                                            : FormatNumber(v, 4);
  return {text, Source(t, row, value) + " \xC2\xB1 " + sigma, true};
}

std::string WarningCount(const std::string& warnings) {
  if (warnings.empty()) return "";
  std::size_t n = 1;
  for (std::size_t p = warnings.find(" | "); p != std::string::npos;
       p = warnings.find(" | ", p + 3)) {
    ++n;
  }
  return std::to_string(n);
}

void RowsTable(const CsvTable& t, HtmlPage& page) {
  Table table;
  table.header = {"input",
                  "status",
                  "vehicles",
                  "speed before [m/s]",
                  "speed after [m/s]",
                  "Δv [m/s]",
                  "restitution",
                  "momentum",
                  "energy",
                  "warnings"};
  for (std::size_t r = 0; r < t.Rows(); ++r) {
    const std::string vehicles =
        t.Text(r, t.RequireColumn("vehicle_1")) + " / " + t.Text(r, t.RequireColumn("vehicle_2"));
    auto pair = [&](const std::string& stem, const std::string& unit) {
      Cell a = EstimateCell(t, r, stem + "_1_" + unit, stem + "_1_sigma_" + unit);
      const Cell b = EstimateCell(t, r, stem + "_2_" + unit, stem + "_2_sigma_" + unit);
      if (!b.text.empty()) a.text += (a.text.empty() ? "" : " / ") + b.text;
      return a;
    };
    Cell warnings = TextCell(t, r, "warnings");
    warnings.source = warnings.text;  // the warnings themselves on hovering
    warnings.text = WarningCount(warnings.text);
    table.rows.push_back(
        {TextCell(t, r, "input"), TextCell(t, r, "status"),
         Cell{vehicles, Source(t, r, "vehicle_1, vehicle_2"), false}, pair("speed_before", "mps"),
         pair("speed_after", "mps"), pair("delta_v", "mps"),
         EstimateCell(t, r, "restitution", "restitution_sigma"), TextCell(t, r, "verdict_momentum"),
         TextCell(t, r, "verdict_energy"), warnings});
  }
  table.source = t.file() + " (one row per input)";
  page.AddTable(table);
}

// Δv of each vehicle of each input, with ±1σ bars, by the input's place in the table.
void DeltaVPlot(const CsvTable& t, HtmlPage& page) {
  SvgPlot::Options o;
  o.title = "\xCE\x94v of each input (\xC2\xB1 1\xCF\x83)";
  o.x_label = "input (row of batch.csv)";
  o.y_label = "\xCE\x94v [m/s]";
  o.height_px = 320;
  o.include_y = {0.0};
  SvgPlot plot(o);
  // The axis over every row, so that a failed input keeps its place.
  Style base;
  base.color = "#999999";
  base.width_px = 1.0;
  plot.Polyline({{0.5, 0.0}, {static_cast<double>(t.Rows()) + 0.5, 0.0}}, base);
  bool any = false;
  const char* colors[] = {"#d62728", "#1f77b4"};
  for (int k = 1; k <= 2; ++k) {
    Style s;
    s.color = colors[k - 1];
    s.label = "vehicle " + std::to_string(k);
    const int value = t.RequireColumn("delta_v_" + std::to_string(k) + "_mps");
    const int sigma = t.RequireColumn("delta_v_" + std::to_string(k) + "_sigma_mps");
    for (std::size_t r = 0; r < t.Rows(); ++r) {
      const double v = t.Number(r, value), e = t.Number(r, sigma);
      if (!std::isfinite(v)) continue;
      const double x = static_cast<double>(r + 1) + (k == 1 ? -0.1 : 0.1);
      s.tooltip = t.Text(r, t.RequireColumn("input")) + ": " + FormatNumber(v, 4) + " m/s";
      plot.Marker({x, v}, 3.5, s);
      if (std::isfinite(e)) plot.ErrorBar(x, v - e, v + e, s);
      any = true;
    }
  }
  if (any) page.Svg(plot.Render());
}

}  // namespace

void BatchSection(const Folder& f, HtmlPage& page) {
  if (!f.batch || !f.batch_manifest) return;
  const CsvTable& t = *f.batch;
  const JsonNode& m = *f.batch_manifest;
  const JsonNode shard = m["shard"];
  page.Heading("Batch");
  std::string what = std::to_string(m["inputs"].Size()) + " input(s) of " + m["input"].String() +
                     " (" + m["kind"].String() + ")";
  if (shard["count"].Number() > 1) {
    what += "; this folder is shard " + FormatNumber(shard["index"].Number(), 6) + " of " +
            FormatNumber(shard["count"].Number(), 6) + " ('crashlab merge' joins the shards)";
  }
  page.Paragraph(what + ": " + FormatNumber(m["ok"].Number(), 9) + " finished, " +
                 FormatNumber(m["failed"].Number(), 9) +
                 " failed. Each finished input's files are in its own sub-folder, named as in "
                 "the first column.");
  std::vector<std::string> failed;
  const int status = t.RequireColumn("status"), message = t.RequireColumn("message");
  for (std::size_t r = 0; r < t.Rows(); ++r) {
    if (t.Text(r, status) == "ok") continue;
    failed.push_back(t.Text(r, t.RequireColumn("input")) + " (exit " +
                     t.Text(r, t.RequireColumn("exit_code")) + "): " + t.Text(r, message));
  }
  if (!failed.empty()) {
    page.Subheading("Failed inputs");
    page.List(failed, "warnings");
  }
  RowsTable(t, page);
  DeltaVPlot(t, page);
  page.Source(t.file() + " (delta_v_*_mps, delta_v_*_sigma_mps)");
}

}  // namespace crashlab::report
