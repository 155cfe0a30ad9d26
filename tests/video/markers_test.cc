// Printable sheets: the SVG's cells are OpenCV's own tag and ChArUco board,
// at the size asked for, laid out on A4 and Letter inside the margins with a
// scale bar of its stated length; a tag too large for the paper is an error.
#include "video/markers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"

namespace crashlab::video {
namespace {

// Rasterises the black rects of an SVG at `px_per_mm`, the region from
// (x0, y0) mm of size w x h mm.
cv::Mat Rasterise(const std::string& svg, double x0, double y0, double w, double h,
                  double px_per_mm) {
  cv::Mat img(cvRound(h * px_per_mm), cvRound(w * px_per_mm), CV_8U, cv::Scalar(255));
  const std::regex rect(
      "<rect x=\"([0-9.]+)\" y=\"([0-9.]+)\" width=\"([0-9.]+)\" height=\"([0-9.]+)\" "
      "fill=\"black\"/>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), rect); it != std::sregex_iterator();
       ++it) {
    const double x = std::stod((*it)[1]) - x0, y = std::stod((*it)[2]) - y0;
    const double rw = std::stod((*it)[3]), rh = std::stod((*it)[4]);
    cv::rectangle(img, cv::Point(cvRound(x * px_per_mm), cvRound(y * px_per_mm)),
                  cv::Point(cvRound((x + rw) * px_per_mm) - 1, cvRound((y + rh) * px_per_mm) - 1),
                  cv::Scalar(0), cv::FILLED);
  }
  return img;
}

double DifferentFraction(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  return static_cast<double>(cv::countNonZero(diff > 128)) / diff.total();
}

TEST(Markers, TagCellsAreOpenCvsTag) {
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  for (int id : {0, 3, 17, 49}) {
    cv::Mat tag;
    cv::aruco::drawMarker(dictionary, id, 60, tag, 1);  // 6 cells of 10 px
    const std::vector<bool> cells = TagCells(id);
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) {
        ASSERT_EQ(cells[r * 6 + c], tag.at<unsigned char>(10 * r + 5, 10 * c + 5) < 128)
            << "id " << id << " cell " << r << "," << c;
      }
    }
  }
}

// The tags of a rasterised sheet found by OpenCV's detector: id, side in mm.
std::vector<std::pair<int, double>> FoundTags(const cv::Mat& sheet, double px_per_mm) {
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(sheet, dictionary, corners, ids);
  std::vector<std::pair<int, double>> found;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    found.emplace_back(ids[i], cv::norm(corners[i][0] - corners[i][1]) / px_per_mm);
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::vector<TagToPrint> VehicleTags(int n, double side_m) {
  std::vector<TagToPrint> tags;
  for (int i = 0; i < n; ++i) {
    tags.push_back({i, side_m, {"vehicle " + std::to_string(i)}, "", 0, "--tag-side-m"});
  }
  return tags;
}

TEST(Markers, PaperIsA4OrLetter) {
  EXPECT_EQ(PaperNamed("a4").width_mm, 210.0);
  EXPECT_EQ(PaperNamed("a4").height_mm, 297.0);
  EXPECT_EQ(PaperNamed("letter").width_mm, 215.9);
  EXPECT_EQ(PaperNamed("letter").height_mm, 279.4);
  try {
    PaperNamed("a5");
    ADD_FAILURE() << "a5 accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "--paper");
  }
}

TEST(Markers, TagSheetHasTheTrueSize) {
  const std::vector<std::string> pages = TagSheetsSvg(VehicleTags(1, 0.072), PaperNamed("a4"));
  ASSERT_EQ(pages.size(), 1u);
  const std::string& svg = pages[0];
  EXPECT_NE(svg.find("width=\"210.000mm\" height=\"297.000mm\""), std::string::npos);
  EXPECT_NE(svg.find("@page { size: 210.000mm 297.000mm; margin: 0 }"), std::string::npos);
  // The tag's cells are 12 mm (72 mm / 6).
  EXPECT_NE(svg.find("width=\"12.000\" height=\"12.000\" fill=\"black\""), std::string::npos);
  EXPECT_NE(svg.find("vehicle 0"), std::string::npos);
  std::vector<TagToPrint> bad = VehicleTags(1, 0.07);
  bad[0].id = 50;
  EXPECT_THROW(TagSheetsSvg(bad, PaperNamed("a4")), core::InputError);
  bad[0].id = 1;
  bad[0].side_m = 0.0;
  EXPECT_THROW(TagSheetsSvg(bad, PaperNamed("a4")), core::InputError);
}

TEST(Markers, ScaleBarIsItsStatedLength) {
  for (const char* paper : {"a4", "letter"}) {
    const std::string svg = TagSheetsSvg(VehicleTags(1, 0.05), PaperNamed(paper))[0];
    const std::size_t begin = svg.find("<g id=\"scale-bar\">"), end = svg.find("</g>", begin);
    ASSERT_NE(begin, std::string::npos);
    const std::string bar = svg.substr(begin, end - begin);
    const cv::Mat img = Rasterise(bar, 0, 0, 220, 300, 10.0);
    const cv::Rect extent = cv::boundingRect(img < 128);
    EXPECT_NEAR(extent.width / 10.0, kScaleBarMm, 0.1) << paper;
    EXPECT_NE(bar.find("this bar is 100 mm"), std::string::npos);
  }
}

// Four 72 mm tags: two rows of two on A4, one row a page on Letter; every
// tag found at its size, inside the margins.
TEST(Markers, SeveralTagsAPage) {
  for (const char* paper_name : {"a4", "letter"}) {
    const Paper paper = PaperNamed(paper_name);
    const std::vector<std::string> pages = TagSheetsSvg(VehicleTags(4, 0.072), paper);
    ASSERT_EQ(pages.size(), paper_name == std::string("a4") ? 1u : 2u) << paper_name;
    std::vector<std::pair<int, double>> all;
    for (const std::string& svg : pages) {
      const double ppmm = 4.0;
      const cv::Mat img = Rasterise(svg, 0, 0, paper.width_mm, paper.height_mm, ppmm);
      const cv::Rect ink = cv::boundingRect(img < 128);
      EXPECT_GE(ink.x, kSheetMarginMm * ppmm);
      EXPECT_GE(ink.y, kSheetMarginMm * ppmm);
      EXPECT_LE(ink.x + ink.width, (paper.width_mm - kSheetMarginMm) * ppmm);
      EXPECT_LE(ink.y + ink.height, (paper.height_mm - kSheetMarginMm) * ppmm);
      for (const auto& tag : FoundTags(img, ppmm)) all.push_back(tag);
    }
    ASSERT_EQ(all.size(), 4u) << paper_name;
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(all[i].first, i);
      EXPECT_NEAR(all[i].second, 72.0, 0.5);
    }
  }
  EXPECT_EQ(TagSheetsSvg(VehicleTags(5, 0.072), PaperNamed("a4")).size(), 2u);
}

// A tag too large for the paper is an error naming where its side came
// from, never shrunk; 150 mm (the classroom's floor tags) fits both papers.
TEST(Markers, TooLargeATagIsAnError) {
  const TagToPrint floor{20,         0.150, {"floor tag 20", "arrow toward 90 deg"},
                         "tags.csv", 2,     "side_m"};
  for (const char* paper : {"a4", "letter"}) {
    EXPECT_EQ(TagSheetsSvg({floor}, PaperNamed(paper)).size(), 1u) << paper;
    TagToPrint large = floor;
    large.side_m = 0.158;
    try {
      TagSheetsSvg({floor, large}, PaperNamed(paper));
      ADD_FAILURE() << "a 158 mm tag printed on " << paper;
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.file(), "tags.csv");
      EXPECT_EQ(e.field(), "side_m");
      EXPECT_NE(e.message().find("the largest that fits is 157."), std::string::npos)
          << e.message();
    }
  }
}

TEST(Markers, CharucoSheetIsOpenCvsBoard) {
  const int sx = 5, sy = 4;
  const double square = 0.03, marker = 0.02;
  const std::string svg = CharucoSheetSvg(sx, sy, square, marker, PaperNamed("a4"));
  EXPECT_NE(svg.find("width=\"210.000mm\""), std::string::npos);
  // The board starts at the top margin, centred on an A4 width.
  const double x0 = 0.5 * (210.0 - sx * 30.0), y0 = kSheetMarginMm;
  const double ppmm = 4.0;
  const cv::Mat mine = Rasterise(svg, x0, y0, sx * 30.0, sy * 30.0, ppmm);
  const auto board = cv::aruco::CharucoBoard::create(
      sx, sy, static_cast<float>(square), static_cast<float>(marker),
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50));
  cv::Mat theirs;
  board->draw(mine.size(), theirs, 0, 1);
  const double diff = DifferentFraction(mine, theirs);
  std::printf("ChArUco sheet vs OpenCV's board image: %.2f %% of pixels differ\n", 100 * diff);
  EXPECT_LT(diff, 0.01);  // edge pixels only
  EXPECT_THROW(CharucoSheetSvg(5, 4, 0.03, 0.03, PaperNamed("a4")), core::InputError);
}

// A board wider than the portrait page turns landscape; one too large
// either way is an error naming --charuco.
TEST(Markers, CharucoSheetTurnsOrRefuses) {
  const std::string svg = CharucoSheetSvg(7, 5, 0.03, 0.022, PaperNamed("a4"));
  EXPECT_NE(svg.find("width=\"297.000mm\" height=\"210.000mm\""), std::string::npos);
  EXPECT_NE(svg.find("on A4 landscape paper"), std::string::npos);
  try {
    CharucoSheetSvg(7, 5, 0.05, 0.03, PaperNamed("letter"));
    ADD_FAILURE() << "a 350 x 250 mm board printed on Letter";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "--charuco");
  }
}

}  // namespace
}  // namespace crashlab::video
