#include "pipeline/markers.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "core/error.h"
#include "core/output_dir.h"
#include "core/scenario.h"
#include "video/calibration.h"
#include "video/markers.h"

namespace crashlab::pipeline {

MarkersOutput Markers(const MarkersOptions& a) {
  if (a.vehicles.empty() && a.floor_tags.empty() && a.charuco.empty()) {
    throw core::InputError("", 0, "--vehicles/--floor-tags/--charuco",
                           "nothing to print: give --vehicles, --floor-tags and/or --charuco");
  }
  if (!std::isfinite(a.tag_side_m) || a.tag_side_m <= 0.0 || a.tag_side_m > 2.0) {
    throw core::InputError("", 0, "--tag-side-m", "expected a side of (0, 2] m");
  }
  const video::Paper paper = video::PaperNamed(a.paper);
  // Everything is read and drawn before anything is written.
  std::vector<std::pair<std::string, std::string>> sheets;  // file name, SVG
  const auto add_pages = [&](const std::string& stem, const std::vector<std::string>& pages) {
    for (std::size_t i = 0; i < pages.size(); ++i) {
      sheets.emplace_back(stem + "_" + std::to_string(i + 1) + ".svg", pages[i]);
    }
  };
  if (!a.vehicles.empty()) {
    std::vector<video::TagToPrint> tags;
    for (const auto& v : core::LoadVehiclesFile(a.vehicles).vehicles) {
      if (v.marker.aruco_id < 0) continue;
      tags.push_back({v.marker.aruco_id,
                      a.tag_side_m,
                      {"vehicle " + v.name, "on top, centred, arrow to the front"},
                      "",
                      0,
                      "--tag-side-m"});
    }
    if (tags.empty()) {
      throw core::InputError(a.vehicles, 0, "marker.aruco_id", "no vehicle has an ArUco marker");
    }
    add_pages("vehicle_tags", video::TagSheetsSvg(tags, paper));
  }
  if (!a.floor_tags.empty()) {
    std::vector<video::TagToPrint> tags;
    for (const video::FloorTag& t : video::LoadFloorTags(a.floor_tags)) {
      char centre[160], heading[64];
      std::snprintf(centre, sizeof(centre), "floor tag %d: centre at x = %.3f m, y = %.3f m", t.id,
                    t.x_m, t.y_m);
      std::snprintf(heading, sizeof(heading), "arrow toward %.0f deg", t.heading_deg);
      tags.push_back({t.id, t.side_m, {centre, heading}, a.floor_tags, t.line, "side_m"});
    }
    add_pages("floor_tags", video::TagSheetsSvg(tags, paper));
  }
  if (!a.charuco.empty()) {
    int cols = 0, rows = 0;
    double square = 0, marker = 0;
    char x = 0, c1 = 0, c2 = 0;
    std::istringstream in(a.charuco);
    if (!(in >> cols >> x >> rows >> c1 >> square >> c2 >> marker) || x != 'x' || c1 != ':' ||
        c2 != ':') {
      throw core::InputError("", 0, "--charuco",
                             "expected COLSxROWS:SQUARE_M:MARKER_M, e.g. 7x5:0.03:0.022");
    }
    if (cols < 2 || rows < 2 || cols > 50 || rows > 50 || !std::isfinite(square) ||
        !std::isfinite(marker) || square <= 0.0 || square > 1.0 || marker <= 0.0 ||
        marker >= square) {
      throw core::InputError("", 0, "--charuco",
                             "expected 2-50 squares a side, a square of (0, 1] m and a marker "
                             "smaller than the square");
    }
    sheets.emplace_back("charuco.svg", video::CharucoSheetSvg(cols, rows, square, marker, paper));
  }
  core::OutputDir out(a.out);
  MarkersOutput output;
  for (const auto& [name, svg] : sheets) {
    out.Write(name, svg);
    output.files.push_back((out.out() / name).string());
  }
  out.Commit();
  return output;
}

}  // namespace crashlab::pipeline
