#include "video/markers.h"

#include <algorithm>
#include <cstdio>
#include <opencv2/aruco.hpp>

#include "core/error.h"

namespace crashlab::video {
namespace {

constexpr int kCells = 6;  // 4x4 data bits and a one-cell black border
constexpr double kA4WidthMm = 210.0, kA4HeightMm = 297.0;

std::string Mm(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", v);
  return text;
}

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

// Black cells of a tag as SVG rects, its top-left at (x, y) mm.
std::string TagRects(int id, double x, double y, double side_mm) {
  const std::vector<bool> cells = TagCells(id);
  const double cell = side_mm / kCells;
  std::string out;
  for (int r = 0; r < kCells; ++r) {
    for (int c = 0; c < kCells; ++c) {
      if (!cells[r * kCells + c]) continue;
      out += "<rect x=\"" + Mm(x + c * cell) + "\" y=\"" + Mm(y + r * cell) + "\" width=\"" +
             Mm(cell) + "\" height=\"" + Mm(cell) + "\" fill=\"black\"/>\n";
    }
  }
  return out;
}

std::string Header(double w, double h) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
         "width=\"" +
         Mm(w) + "mm\" height=\"" + Mm(h) + "mm\" viewBox=\"0 0 " + Mm(w) + " " + Mm(h) +
         "\" shape-rendering=\"crispEdges\">\n<rect width=\"100%\" height=\"100%\" "
         "fill=\"white\"/>\n";
}

std::string Text(double x, double y, double size, const std::string& s) {
  return "<text x=\"" + Mm(x) + "\" y=\"" + Mm(y) + "\" font-family=\"sans-serif\" font-size=\"" +
         Mm(size) + "\" text-anchor=\"middle\">" + Escape(s) + "</text>\n";
}

}  // namespace

std::vector<bool> TagCells(int id) {
  if (id < 0 || id > 49) throw core::InputError("", 0, "aruco_id", "expected 0..49 (4x4_50)");
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  const cv::Mat bits = cv::aruco::Dictionary::getBitsFromByteList(
      dictionary->bytesList.rowRange(id, id + 1), dictionary->markerSize);
  std::vector<bool> cells(kCells * kCells, true);  // border black
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) cells[(r + 1) * kCells + c + 1] = bits.at<unsigned char>(r, c) == 0;
  }
  return cells;
}

std::string TagSheetSvg(int id, double side_m, const std::string& label) {
  if (!(side_m > 0.0)) throw core::InputError("", 0, "side_m", "expected a tag side > 0");
  const double side = side_m * 1000.0, zone = side / kCells;
  const double w = std::max(kA4WidthMm, side + 2 * zone + 40),
               h = std::max(kA4HeightMm, side + 2 * zone + 120);
  const double x = 0.5 * (w - side), y = 70.0;
  std::string svg = Header(w, h);
  // Arrow: the tag's "up".
  svg +=
      "<path d=\"M " + Mm(0.5 * w) + " 20 l 8 14 h -5 v 18 h -6 v -18 h -5 z\" fill=\"black\"/>\n";
  svg += Text(0.5 * w, 62, 4, "forward / up");
  svg += "<rect x=\"" + Mm(x - zone) + "\" y=\"" + Mm(y - zone) + "\" width=\"" +
         Mm(side + 2 * zone) + "\" height=\"" + Mm(side + 2 * zone) +
         "\" fill=\"none\" stroke=\"#bbbbbb\" stroke-width=\"0.2\"/>\n";
  svg += TagRects(id, x, y, side);
  svg += Text(0.5 * w, y + side + zone + 12, 5, label);
  svg += Text(0.5 * w, y + side + zone + 20, 3.5,
              "ArUco 4x4_50 id " + std::to_string(id) + ", side " + Mm(side) +
                  " mm (black border included): print at 100 %, check with a ruler");
  return svg + "</svg>\n";
}

std::string CharucoSheetSvg(int squares_x, int squares_y, double square_m, double marker_m) {
  if (squares_x < 3 || squares_y < 3) {
    throw core::InputError("", 0, "charuco", "expected at least 3x3 squares");
  }
  if (!(square_m > 0.0) || !(marker_m > 0.0) || marker_m >= square_m) {
    throw core::InputError("", 0, "charuco", "expected 0 < marker side < square side");
  }
  const int markers = (squares_x * squares_y) / 2;
  if (markers > 50) {
    throw core::InputError("", 0, "charuco", "at most 50 markers (4x4_50): use fewer squares");
  }
  const double sq = square_m * 1000.0, mk = marker_m * 1000.0;
  const double bw = squares_x * sq, bh = squares_y * sq;
  const double w = std::max(kA4WidthMm, bw + 20), h = std::max(kA4HeightMm, bh + 40);
  const double x0 = 0.5 * (w - bw), y0 = 15.0;
  std::string svg = Header(w, h);
  int id = 0;
  // OpenCV's layout: the top-left square is black; markers fill the white
  // squares row by row.
  for (int r = 0; r < squares_y; ++r) {
    for (int c = 0; c < squares_x; ++c) {
      const double x = x0 + c * sq, y = y0 + r * sq;
      if ((r + c) % 2 == 0) {
        svg += "<rect x=\"" + Mm(x) + "\" y=\"" + Mm(y) + "\" width=\"" + Mm(sq) + "\" height=\"" +
               Mm(sq) + "\" fill=\"black\"/>\n";
      } else {
        svg += TagRects(id++, x + 0.5 * (sq - mk), y + 0.5 * (sq - mk), mk);
      }
    }
  }
  svg += Text(0.5 * w, y0 + bh + 10, 4,
              "ChArUco " + std::to_string(squares_x) + "x" + std::to_string(squares_y) +
                  " squares of " + Mm(sq) + " mm, markers " + Mm(mk) +
                  " mm (4x4_50, ids from 0): print at 100 %, check with a ruler");
  return svg + "</svg>\n";
}

}  // namespace crashlab::video
