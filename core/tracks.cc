#include "core/tracks.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "core/units.h"

namespace crashlab::core {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Format(const char* fmt, double a, double b) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(
        Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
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

TracksFile ParseTracksCsv(const std::string& text, const std::string& source) {
  // Vehicle names go into JSON, which must be UTF-8.
  if (const int bad = FirstLineNotText(text); bad > 0) {
    throw InputError(source, bad, "",
                     "not CSV text: a control character or a byte that is not UTF-8");
  }
  TracksFile file;
  file.source = source;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  std::map<std::string, int> column;
  std::map<std::string, std::size_t> index_of_vehicle;
  while (std::getline(in, line)) {
    ++line_no;
    if (Trim(line).empty()) continue;
    const auto fields = SplitCsv(line);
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
