#include "video/markers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/aruco.hpp>

#include "core/error.h"

namespace crashlab::video {
namespace {

constexpr int kCells = 6;  // 4x4 data bits and a one-cell black border
// A tag's cell on a sheet, top to bottom: the arrow, the quiet zone, the tag,
// the quiet zone, the text. Cells sit kGapMm apart.
constexpr double kArrowMm = 14.0, kGapMm = 4.0;
// The width of the arrow (10 mm) and its caption beside it, centred.
constexpr double kArrowInkMm = 56.0;
constexpr double kFirstLineMm = 5.5, kLineMm = 4.5, kDescenderMm = 1.0;
// The footer under the cells: the scale bar, then two lines of text.
constexpr double kFooterMm = 20.0;
// The text of a ChArUco board under it.
constexpr double kBoardTextMm = 8.0;
// A generous width of DejaVu Sans per character, in font sizes: text
// estimated wider than its room is squeezed to fit (SVG textLength).
constexpr double kCharWidthEm = 0.6;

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

std::string Rect(double x, double y, double w, double h) {
  return "<rect x=\"" + Mm(x) + "\" y=\"" + Mm(y) + "\" width=\"" + Mm(w) + "\" height=\"" + Mm(h) +
         "\" fill=\"black\"/>\n";
}

// Black cells of a tag as SVG rects, its top-left at (x, y) mm.
std::string TagRects(int id, double x, double y, double side_mm) {
  const std::vector<bool> cells = TagCells(id);
  const double cell = side_mm / kCells;
  std::string out;
  for (int r = 0; r < kCells; ++r) {
    for (int c = 0; c < kCells; ++c) {
      if (cells[r * kCells + c]) out += Rect(x + c * cell, y + r * cell, cell, cell);
    }
  }
  return out;
}

// The page's size for a browser's print (@page, no margins of its own) and
// for everything else (width, height in mm).
std::string Header(double w, double h) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
         "width=\"" +
         Mm(w) + "mm\" height=\"" + Mm(h) + "mm\" viewBox=\"0 0 " + Mm(w) + " " + Mm(h) +
         "\" shape-rendering=\"crispEdges\">\n<style>@page { size: " + Mm(w) + "mm " + Mm(h) +
         "mm; margin: 0 }</style>\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
}

// Text at (x, y) mm, `anchor` "middle" or "start", squeezed into
// `room` mm when it may be wider.
std::string Text(double x, double y, double size, const std::string& s, double room,
                 const char* anchor = "middle") {
  const bool squeeze = kCharWidthEm * size * static_cast<double>(s.size()) > room;
  return "<text x=\"" + Mm(x) + "\" y=\"" + Mm(y) + "\" font-family=\"sans-serif\" font-size=\"" +
         Mm(size) + "\" text-anchor=\"" + anchor + "\"" +
         (squeeze ? " textLength=\"" + Mm(room) + "\" lengthAdjust=\"spacingAndGlyphs\"" : "") +
         ">" + Escape(s) + "</text>\n";
}

// The footer at the bottom of the printable area: the scale bar (end marks
// 0.4 mm wide and 6 mm tall, kScaleBarMm from the outer edge of one to the
// outer edge of the other, joined by a 1.5 mm bar), its length, and `lines`.
std::string Footer(double w, double h, const std::string& paper,
                   const std::vector<std::string>& lines) {
  const double bottom = h - kSheetMarginMm, x = 0.5 * (w - kScaleBarMm), top = bottom - 17.0;
  const double room = w - 2 * kSheetMarginMm;
  std::string svg = "<g id=\"scale-bar\">\n";
  svg += Rect(x, top, 0.4, 6.0) + Rect(x + kScaleBarMm - 0.4, top, 0.4, 6.0);
  svg += Rect(x, top + 2.25, kScaleBarMm, 1.5);
  char length[48];
  std::snprintf(length, sizeof(length), "this bar is %.0f mm", kScaleBarMm);
  svg += Text(x + kScaleBarMm + 2.0, top + 4.5, 3.5, length,
              w - kSheetMarginMm - (x + kScaleBarMm + 2.0), "start");
  svg += "</g>\n";
  svg += Text(0.5 * w, bottom - 5.5, 3.2,
              "Print at 100 % (\"actual size\", not \"fit to page\") on " + paper +
                  " paper, then check the bar above with a ruler.",
              room);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    svg += Text(0.5 * w, bottom - 1.0 - 4.5 * static_cast<double>(lines.size() - 1 - i), 3.2,
                lines[i], room);
  }
  return svg;
}

// A tag's cell: the white it needs around the tag across (its quiet zone),
// the ink in it (the tag and half a zone either side for its text, or the
// arrow and its caption if wider), centred, and its height from the arrow's
// tip to the last line's descenders.
struct Cell {
  const TagToPrint* tag = nullptr;
  double side_mm = 0, zone_mm = 0;
  double ink_mm() const { return std::max(side_mm + zone_mm, kArrowInkMm); }
  double width_mm() const { return std::max(side_mm + 2 * zone_mm, ink_mm()); }
  double height_mm() const {
    return kArrowMm + side_mm + 2 * zone_mm + kFirstLineMm +
           kLineMm * static_cast<double>(tag->lines.size()) + kDescenderMm;
  }
};

// Cells side by side, kGapMm apart, centred: the white on the page, the
// ink inside its margins.
bool RowFits(const std::vector<Cell>& row, double w) {
  double white = -kGapMm;
  for (const Cell& c : row) white += c.width_mm() + kGapMm;
  const double ink = white - 0.5 * (row.front().width_mm() - row.front().ink_mm()) -
                     0.5 * (row.back().width_mm() - row.back().ink_mm());
  return white <= w && ink <= w - 2 * kSheetMarginMm;
}

Cell CellFor(const TagToPrint& tag, const Paper& paper) {
  if (!(tag.side_m > 0.0)) {
    throw core::InputError(tag.source, tag.source_line, tag.source_field,
                           "expected a tag side > 0");
  }
  TagCells(tag.id);  // throws for an id outside 0..49
  const double side = tag.side_m * 1000.0;
  Cell cell{&tag, side, side / kCells};
  const double room_h = paper.height_mm - 2 * kSheetMarginMm - kFooterMm;
  if (RowFits({cell}, paper.width_mm) && cell.height_mm() <= room_h) return cell;
  // The largest side that fits: across, the white (4/3 of the side) and the
  // ink (7/6); down, the white and the arrow and text around it.
  const double largest =
      std::min({0.75 * paper.width_mm, 6.0 / 7.0 * (paper.width_mm - 2 * kSheetMarginMm),
                0.75 * (room_h - (cell.height_mm() - 4.0 / 3.0 * side))});
  char message[400];
  std::snprintf(message, sizeof(message),
                "a tag of side %.1f mm does not print at that size on %s paper (%.1f x %.1f mm): "
                "with its white quiet zone, arrow and text it needs %.1f x %.1f mm inside %.0f mm "
                "margins and a %.0f mm footer; the largest that fits is %.1f mm: give smaller "
                "tags, or print this one by hand on larger paper",
                side, paper.name.c_str(), paper.width_mm, paper.height_mm, cell.width_mm(),
                cell.height_mm(), kSheetMarginMm, kFooterMm, std::floor(largest * 10) / 10);
  throw core::InputError(tag.source, tag.source_line, tag.source_field, message);
}

// One cell drawn with its top-left at (x, y) mm.
std::string CellSvg(const Cell& c, double x, double y) {
  const double cx = x + 0.5 * c.width_mm(), room = c.ink_mm();
  std::string svg = "<path d=\"M " + Mm(cx) + " " + Mm(y) +
                    " l 5 7 h -3 v 5 h -4 v -5 h -3 z\" fill=\"black\"/>\n";  // the tag's "up"
  svg += Text(cx + 6.0, y + 9.0, 3.0, "forward / up", 0.5 * room - 6.0, "start");
  const double tag_y = y + kArrowMm + c.zone_mm;
  svg += TagRects(c.tag->id, cx - 0.5 * c.side_mm, tag_y, c.side_mm);
  double line_y = tag_y + c.side_mm + c.zone_mm + kFirstLineMm;
  for (std::size_t i = 0; i < c.tag->lines.size(); ++i, line_y += kLineMm) {
    svg += Text(cx, line_y, i == 0 ? 4.0 : 3.2, c.tag->lines[i], room);
  }
  char id[96];
  std::snprintf(id, sizeof(id), "ArUco 4x4_50 id %d, side %.1f mm", c.tag->id, c.side_mm);
  return svg + Text(cx, line_y, 3.2, id, room);
}

}  // namespace

Paper PaperNamed(const std::string& name) {
  if (name == "a4") return {"A4", 210.0, 297.0};
  if (name == "letter") return {"Letter", 215.9, 279.4};
  throw core::InputError("", 0, "--paper", "expected a4 or letter, not '" + name + "'");
}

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

std::vector<std::string> TagSheetsSvg(const std::vector<TagToPrint>& tags, const Paper& paper) {
  const double w = paper.width_mm, h = paper.height_mm;
  const double bottom = h - kSheetMarginMm - kFooterMm;
  std::vector<Cell> cells;
  for (const TagToPrint& t : tags) cells.push_back(CellFor(t, paper));
  // Rows filled left to right, pages top to bottom, in the tags' order.
  std::vector<std::vector<Cell>> rows;
  for (const Cell& c : cells) {
    if (!rows.empty()) {
      rows.back().push_back(c);
      if (RowFits(rows.back(), w)) continue;
      rows.back().pop_back();
    }
    rows.push_back({c});
  }
  std::vector<std::string> pages;
  std::string svg;
  double y = kSheetMarginMm;
  for (const auto& row : rows) {
    double white = -kGapMm, row_h = 0.0;
    for (const Cell& c : row) {
      white += c.width_mm() + kGapMm;
      row_h = std::max(row_h, c.height_mm());
    }
    if (!svg.empty() && y + row_h > bottom) {
      pages.push_back(std::move(svg));
      svg.clear();
      y = kSheetMarginMm;
    }
    if (svg.empty()) svg = Header(w, h);
    double x = 0.5 * (w - white);
    for (const Cell& c : row) {
      svg += CellSvg(c, x, y);
      x += c.width_mm() + kGapMm;
    }
    y += row_h + kGapMm;
  }
  if (!svg.empty()) pages.push_back(std::move(svg));
  for (std::string& page : pages) {
    page += Footer(w, h, paper.name,
                   {"A tag's side includes its black border; cut it out with its white margin "
                    "(a sixth of the side) all round."});
    page += "</svg>\n";
  }
  return pages;
}

std::string CharucoSheetSvg(int squares_x, int squares_y, double square_m, double marker_m,
                            const Paper& paper) {
  if (squares_x < 3 || squares_y < 3) {
    throw core::InputError("", 0, "--charuco", "expected at least 3x3 squares");
  }
  if (!(square_m > 0.0) || !(marker_m > 0.0) || marker_m >= square_m) {
    throw core::InputError("", 0, "--charuco", "expected 0 < marker side < square side");
  }
  const int markers = (squares_x * squares_y) / 2;
  if (markers > 50) {
    throw core::InputError("", 0, "--charuco", "at most 50 markers (4x4_50): use fewer squares");
  }
  const double sq = square_m * 1000.0, mk = marker_m * 1000.0;
  const double bw = squares_x * sq, bh = squares_y * sq;
  const auto fits = [&](double w, double h) {
    return bw <= w - 2 * kSheetMarginMm && bh + kBoardTextMm <= h - 2 * kSheetMarginMm - kFooterMm;
  };
  double w = paper.width_mm, h = paper.height_mm;
  std::string name = paper.name;
  if (!fits(w, h)) {
    std::swap(w, h);
    name += " landscape";
  }
  if (!fits(w, h)) {
    char message[300];
    std::snprintf(message, sizeof(message),
                  "a board of %.1f x %.1f mm does not print at that size on %s paper (%.1f x %.1f "
                  "mm) either way round, inside %.0f mm margins with its text and footer: give "
                  "fewer or smaller squares",
                  bw, bh, paper.name.c_str(), paper.width_mm, paper.height_mm, kSheetMarginMm);
    throw core::InputError("", 0, "--charuco", message);
  }
  const double x0 = 0.5 * (w - bw), y0 = kSheetMarginMm;
  std::string svg = Header(w, h);
  int id = 0;
  // OpenCV's layout: the top-left square is black; markers fill the white
  // squares row by row.
  for (int r = 0; r < squares_y; ++r) {
    for (int c = 0; c < squares_x; ++c) {
      const double x = x0 + c * sq, y = y0 + r * sq;
      if ((r + c) % 2 == 0) {
        svg += Rect(x, y, sq, sq);
      } else {
        svg += TagRects(id++, x + 0.5 * (sq - mk), y + 0.5 * (sq - mk), mk);
      }
    }
  }
  svg += Text(0.5 * w, y0 + bh + 6.0, 4,
              "ChArUco " + std::to_string(squares_x) + "x" + std::to_string(squares_y) +
                  " squares of " + Mm(sq) + " mm, markers " + Mm(mk) + " mm (4x4_50, ids from 0)",
              w - 2 * kSheetMarginMm);
  svg += Footer(w, h, name, {"Tape it flat: a board that bends calibrates the bend."});
  return svg + "</svg>\n";
}

}  // namespace crashlab::video
