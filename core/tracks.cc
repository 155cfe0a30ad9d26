#include "core/tracks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>

#include "core/csv.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/scenario.h"
#include "core/units.h"

namespace crashlab::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Format(const char* fmt, double a, double b) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

double ParseNumber(const std::string& text, const std::string& source, int line,
                   const std::string& column) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    throw InputError(source, line, column, "expected a number, got '" + text + "'");
  }
  if (!std::isfinite(v) || std::abs(v) > kMaxTrackValue) {
    throw InputError(source, line, column,
                     "expected a finite number of magnitude at most 1e6, got '" + text + "'");
  }
  return v;
}

}  // namespace

std::array<double, 2> PositionAt(const VehicleTrack& track, double t_s) {
  const auto& p = track.points;
  const auto it = std::lower_bound(p.begin(), p.end(), t_s,
                                   [](const TrackPoint& a, double time) { return a.t_s < time; });
  if (it == p.begin()) return {p.front().x_m, p.front().y_m};
  if (it == p.end()) return {p.back().x_m, p.back().y_m};
  const TrackPoint& b = *it;
  const TrackPoint& a = *(it - 1);
  const double w = (t_s - a.t_s) / (b.t_s - a.t_s);
  return {a.x_m + w * (b.x_m - a.x_m), a.y_m + w * (b.y_m - a.y_m)};
}

double ContactReachM(const VehicleSpec& a, const VehicleSpec& b, double margin_m) {
  return 0.5 * (std::hypot(a.length_m, a.width_m) + std::hypot(b.length_m, b.width_m)) + margin_m;
}

TrackApproach ApproachOf(const VehicleTrack& a, const VehicleTrack& b, double reach_m) {
  TrackApproach r;
  if (a.points.empty() || b.points.empty()) return r;
  const double t_lo = std::max(a.points.front().t_s, b.points.front().t_s);
  r.span_end_s = std::min(a.points.back().t_s, b.points.back().t_s);
  for (const TrackPoint& p : a.points) {
    if (p.t_s < t_lo || p.t_s > r.span_end_s) continue;
    const std::array<double, 2> q = PositionAt(b, p.t_s);
    const double d = std::hypot(q[0] - p.x_m, q[1] - p.y_m);
    if (d < r.closest_m) {
      r.closest_m = d;
      r.closest_t_s = p.t_s;
    }
    if (d <= reach_m && !r.first_within_s) r.first_within_s = p.t_s;
  }
  return r;
}

TracksFile ParseTracksCsv(const std::string& text, const std::string& source) {
  // Vehicle names go into JSON, which must be UTF-8: ParseCsv refuses
  // anything else.
  TracksFile file;
  file.source = source;
  std::vector<std::string> header;
  std::map<std::string, int> column;
  std::map<std::string, std::size_t> index_of_vehicle;
  for (CsvRow& row : ParseCsv(text, source, {.trim = true, .unguard_formulas = true})) {
    const int line_no = row.line;
    const std::vector<std::string>& fields = row.fields;
    if (header.empty()) {
      header = fields;
      for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = static_cast<int>(i);
      for (const char* required : {"t_s", "vehicle", "x_m", "y_m"}) {
        if (column.count(required) == 0) {
          throw InputError(source, line_no, required,
                           "missing column (the header needs t_s, vehicle, x_m, y_m)");
        }
      }
      continue;
    }
    if (fields.size() != header.size()) {
      throw InputError(source, line_no, "",
                       "expected " + std::to_string(header.size()) +
                           " fields as in the header, got " + std::to_string(fields.size()));
    }
    auto field = [&](const char* name) -> const std::string& {
      return fields[static_cast<std::size_t>(column.at(name))];
    };
    const std::string& name = field("vehicle");
    if (name.empty()) throw InputError(source, line_no, "vehicle", "expected a vehicle name");
    if (field("x_m").empty() || field("y_m").empty()) {
      ++file.skipped_rows;  // the vehicle was not found in this frame
      continue;
    }
    // A tracker's "merged" rows split touching blobs: their positions are
    // biased by millimetres exactly where the impact is measured. "border"
    // rows are of objects cut by the picture's edge: biased inward.
    if (column.count("quality") && (field("quality") == "merged" || field("quality") == "border")) {
      ++file.skipped_rows;
      continue;
    }
    TrackPoint p;
    p.line = line_no;
    p.t_s = ParseNumber(field("t_s"), source, line_no, "t_s");
    p.x_m = ParseNumber(field("x_m"), source, line_no, "x_m");
    p.y_m = ParseNumber(field("y_m"), source, line_no, "y_m");
    if (column.count("sigma_m") && !field("sigma_m").empty()) {
      p.sigma_m = ParseNumber(field("sigma_m"), source, line_no, "sigma_m");
      if (p.sigma_m != 0.0 &&
          !(p.sigma_m >= kMinPositionSigmaM && p.sigma_m <= kMaxPositionSigmaM)) {
        throw InputError(
            source, line_no, "sigma_m",
            "expected 0 (not given) or a sigma from 1e-07 to 1 m, got " + field("sigma_m"));
      }
    }
    double heading = kNaN;
    if (column.count("heading_deg") && !field("heading_deg").empty()) {
      heading = ParseNumber(field("heading_deg"), source, line_no, "heading_deg") / kDegPerRad;
    }
    bool axis = true;
    if (column.count("heading_source") && !field("heading_source").empty()) {
      const std::string& source_name = field("heading_source");
      if (source_name != "axis" && source_name != "travel") {
        throw InputError(source, line_no, "heading_source",
                         "expected 'axis' or 'travel', got '" + source_name + "'");
      }
      axis = source_name == "axis";
    }
    auto [it, inserted] = index_of_vehicle.emplace(name, file.vehicles.size());
    if (inserted) file.vehicles.push_back(VehicleTrack{name, {}, {}, {}});
    VehicleTrack& track = file.vehicles[it->second];
    if (!track.points.empty() && !(p.t_s > track.points.back().t_s)) {
      throw InputError(source, line_no, "t_s",
                       Format("time must increase for each vehicle: %.6f s follows %.6f s (line ",
                              p.t_s, track.points.back().t_s) +
                           std::to_string(track.points.back().line) + ") for '" + name + "'");
    }
    track.points.push_back(p);
    track.heading_rad.push_back(heading);
    track.heading_is_axis.push_back(axis);
  }
  if (header.empty()) throw InputError(source, 0, "", "empty file: expected a CSV header");
  return file;
}

TracksFile LoadTracksCsv(const std::string& path) {
  return ParseTracksCsv(ReadInputFile(path, "tracks file"), path);
}

}  // namespace crashlab::core
