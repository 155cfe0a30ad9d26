// crashlab markers: printable sheets of the vehicles' and the floor's tags,
// and a ChArUco board, as SVG at true size on A4 or Letter paper, several
// tags a page where they fit: vehicle_tags_N.svg, floor_tags_N.svg (N from 1),
// charuco.svg.
#pragma once

#include <string>
#include <vector>

namespace crashlab::pipeline {

struct MarkersOptions {
  std::string out;            // output folder
  std::string vehicles;       // a sheet per vehicle with an ArUco marker
  double tag_side_m = 0.072;  // the vehicles' tags, black border included [m]
  std::string floor_tags;     // floor tags CSV
  std::string charuco;        // "COLSxROWS:SQUARE_M:MARKER_M"
  std::string paper = "a4";   // "a4" or "letter"
};

struct MarkersOutput {
  std::vector<std::string> files;  // written
};

// Draws every sheet, then writes them together into options.out. Throws
// core::InputError naming the flag or file for bad input (a tag or board too
// large to print at its size on the paper is one), before writing.
MarkersOutput Markers(const MarkersOptions& options);

}  // namespace crashlab::pipeline
