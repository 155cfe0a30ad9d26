// Printable marker sheets, as SVG at true physical size (millimetres) on A4
// or Letter paper, so a class can print the tags for its robots and its
// floor, and a ChArUco board for calibration, at 100 % and measure them with
// a ruler afterwards. Every sheet carries a scale bar of kScaleBarMm and asks
// the browser for its page size (CSS @page), so printing it from a browser
// gives that paper with no margins added and nothing shrunk.
#pragma once

#include <string>
#include <vector>

namespace crashlab::video {

// A sheet of paper, portrait.
struct Paper {
  std::string name;  // as on the sheet: "A4", "Letter"
  double width_mm = 0.0, height_mm = 0.0;
};

// "a4" (210 x 297 mm) or "letter" (215.9 x 279.4 mm). Throws core::InputError
// naming --paper for any other name.
Paper PaperNamed(const std::string& name);

// Nothing but white paper (a tag's quiet zone) lies nearer a page's edge than
// this: inside the margins every printer reaches.
constexpr double kSheetMarginMm = 10.0;
// The length of every sheet's scale bar, from the outer edge of its left
// end mark to the outer edge of its right one.
constexpr double kScaleBarMm = 100.0;

// One ArUco tag (4x4_50) to print: side `side_m`, black border included, with
// its one-cell white quiet zone, an arrow above it pointing the tag's "up" (a
// vehicle's forward axis; a floor tag's heading) and `lines` below it (the
// first one larger), then its id and side.
struct TagToPrint {
  int id = 0;
  double side_m = 0.0;
  std::vector<std::string> lines;
  // Where the side was given, named when the tag cannot print at that side:
  // a file and its line, or a flag (`source` empty, `source_field` "--x").
  std::string source;
  int source_line = 0;
  std::string source_field;
};

// The tags laid out in order, as many a page as fit inside the margins above
// a footer (the scale bar and how to print): one SVG per page. Throws
// core::InputError, naming the tag's source, for a tag that cannot print at
// its side on `paper` (it is never shrunk), an id outside 0..49 or a side
// that is not positive.
std::vector<std::string> TagSheetsSvg(const std::vector<TagToPrint>& tags, const Paper& paper);

// A ChArUco board (4x4_50 markers in the white squares, ids from 0, marker
// side `marker_m`) of `squares_x` by `squares_y` squares of side `square_m`,
// with its description and the footer below, on `paper` portrait, or turned
// landscape when it fits only that way. Throws core::InputError (field
// "--charuco") for a marker not smaller than the square, fewer than 3x3
// squares, too many markers, or a board that fits the paper neither way.
std::string CharucoSheetSvg(int squares_x, int squares_y, double square_m, double marker_m,
                            const Paper& paper);

// The 6x6 cells of a tag (border included), row-major from the top-left, true
// = black: what the sheets draw.
std::vector<bool> TagCells(int id);

}  // namespace crashlab::video
