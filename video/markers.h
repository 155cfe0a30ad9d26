// Printable marker sheets, as SVG at true physical size (millimetres), so a
// class can print the tags for its robots and its floor, and a ChArUco board
// for calibration, and measure them with a ruler afterwards.
#pragma once

#include <string>
#include <vector>

namespace crashlab::video {

// One ArUco tag (4x4_50) of side `side_m` (black border included) with its
// one-cell white quiet zone, an arrow above it pointing the tag's "up" (a
// vehicle's forward axis; a floor tag's heading) and `label` below. A4 page,
// larger if the tag needs it. Throws core::InputError for an id outside
// 0..49 or a side that is not positive.
std::string TagSheetSvg(int id, double side_m, const std::string& label);

// A ChArUco board (4x4_50 markers in the white squares, ids from 0, marker
// side `marker_m`) of `squares_x` by `squares_y` squares of side `square_m`,
// with its description below. Throws core::InputError for a marker not
// smaller than the square, fewer than 3x3 squares or too many markers.
std::string CharucoSheetSvg(int squares_x, int squares_y, double square_m, double marker_m);

// The 6x6 cells of a tag (border included), row-major from the top-left, true
// = black: what the sheets draw.
std::vector<bool> TagCells(int id);

}  // namespace crashlab::video
