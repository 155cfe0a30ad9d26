// crashlab markers: printable sheets of the vehicles' and the floor's tags,
// and a ChArUco board, as SVG at true size.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "cli/commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/scenario.h"
#include "video/calibration.h"
#include "video/markers.h"

namespace crashlab::cli {
namespace {

struct MarkersArgs {
  std::string out;
  std::string vehicles;
  double tag_side_m = 0.072;
  std::string floor_tags;
  std::string charuco;  // "COLSxROWS:SQUARE_M:MARKER_M"
  bool quiet = false;
};

void RunMarkers(const MarkersArgs& a) {
  if (a.vehicles.empty() && a.floor_tags.empty() && a.charuco.empty()) {
    throw core::InputError("", 0, "markers",
                           "nothing to print: give --vehicles, --floor-tags and/or --charuco");
  }
  // Everything is read and drawn before anything is written.
  std::vector<std::pair<std::string, std::string>> sheets;  // file name, SVG
  if (!a.vehicles.empty()) {
    const std::vector<core::VehicleSpec> vehicles = core::LoadVehicles(a.vehicles);
    for (const auto& v : vehicles) {
      if (v.marker.aruco_id < 0) continue;
      sheets.emplace_back("vehicle_" + v.name + ".svg",
                          video::TagSheetSvg(v.marker.aruco_id, a.tag_side_m,
                                             "vehicle " + v.name +
                                                 ": on top, centred, arrow to "
                                                 "the front"));
    }
    if (sheets.empty()) {
      throw core::InputError(a.vehicles, 0, "marker.aruco_id", "no vehicle has an ArUco marker");
    }
  }
  if (!a.floor_tags.empty()) {
    for (const video::FloorTag& t : video::LoadFloorTags(a.floor_tags)) {
      char label[160];
      std::snprintf(label, sizeof(label),
                    "floor tag: centre at x = %.3f m, y = %.3f m, arrow toward %.0f deg", t.x_m,
                    t.y_m, t.heading_deg);
      sheets.emplace_back("floor_tag_" + std::to_string(t.id) + ".svg",
                          video::TagSheetSvg(t.id, t.side_m, label));
    }
  }
  if (!a.charuco.empty()) {
    int cols = 0, rows = 0;
    double square = 0, marker = 0;
    char x = 0, c1 = 0, c2 = 0;
    std::istringstream in(a.charuco);
    if (!(in >> cols >> x >> rows >> c1 >> square >> c2 >> marker) || x != 'x' || c1 != ':' ||
        c2 != ':') {
      throw core::InputError("--charuco", 0, "",
                             "expected COLSxROWS:SQUARE_M:MARKER_M, e.g. 7x5:0.03:0.022");
    }
    sheets.emplace_back("charuco.svg", video::CharucoSheetSvg(cols, rows, square, marker));
  }
  const std::filesystem::path out(a.out);
  for (const auto& [name, svg] : sheets) core::WriteFileAtomically(out / name, svg);
  if (a.quiet) return;
  for (const auto& s : sheets) std::printf("wrote %s\n", (out / s.first).string().c_str());
}

}  // namespace

void AddMarkersCommand(CLI::App& app) {
  auto a = std::make_shared<MarkersArgs>();
  CLI::App* cmd = app.add_subcommand(
      "markers",
      "Printable sheets (SVG, true size): the vehicles' ArUco tags, floor tags at known "
      "positions, a ChArUco calibration board");
  cmd->add_option("--out", a->out, "Output directory")->required();
  cmd->add_option("--vehicles", a->vehicles, "Scenario or vehicles file: a sheet per ArUco marker");
  cmd->add_option("--tag-side-m", a->tag_side_m,
                  "Side of the vehicles' tags, black border included [m] (the renderer's size)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--floor-tags", a->floor_tags, "Floor tags CSV: id,x_m,y_m,side_m[,heading_deg]");
  cmd->add_option("--charuco", a->charuco, "ChArUco board COLSxROWS:SQUARE_M:MARKER_M");
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->callback([a] { RunMarkers(*a); });
}

}  // namespace crashlab::cli
