// Printable sheets: the SVG's cells are OpenCV's own tag and ChArUco board,
// at the size asked for.
#include "video/markers.h"

#include <gtest/gtest.h>

#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <string>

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

TEST(Markers, TagSheetHasTheTrueSize) {
  const std::string svg = TagSheetSvg(7, 0.072, "vehicle red");
  EXPECT_NE(svg.find("width=\"210.000mm\""), std::string::npos);
  // The tag's cells are 12 mm (72 mm / 6).
  EXPECT_NE(svg.find("width=\"12.000\" height=\"12.000\" fill=\"black\""), std::string::npos);
  EXPECT_NE(svg.find("vehicle red"), std::string::npos);
  EXPECT_THROW(TagSheetSvg(50, 0.07, ""), core::InputError);
  EXPECT_THROW(TagSheetSvg(1, 0.0, ""), core::InputError);
}

TEST(Markers, CharucoSheetIsOpenCvsBoard) {
  const int sx = 5, sy = 4;
  const double square = 0.03, marker = 0.02;
  const std::string svg = CharucoSheetSvg(sx, sy, square, marker);
  // The board starts at (x0, 15) mm on the sheet, centred on an A4 width.
  const double x0 = 0.5 * (210.0 - sx * 30.0);
  const double ppmm = 4.0;
  const cv::Mat mine = Rasterise(svg, x0, 15.0, sx * 30.0, sy * 30.0, ppmm);
  const auto board = cv::aruco::CharucoBoard::create(
      sx, sy, static_cast<float>(square), static_cast<float>(marker),
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50));
  cv::Mat theirs;
  board->draw(mine.size(), theirs, 0, 1);
  const double diff = DifferentFraction(mine, theirs);
  std::printf("ChArUco sheet vs OpenCV's board image: %.2f %% of pixels differ\n", 100 * diff);
  EXPECT_LT(diff, 0.01);  // edge pixels only
  EXPECT_THROW(CharucoSheetSvg(5, 4, 0.03, 0.03), core::InputError);
}

}  // namespace
}  // namespace crashlab::video
