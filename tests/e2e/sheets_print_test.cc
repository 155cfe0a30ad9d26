// crashlab markers' sheets printed as a teacher prints them: each SVG opened
// in headless Chromium and printed to PDF (Chromium picks the page from the
// sheet's own @page size), the PDF's page size read from its MediaBox, the
// page rendered at 300 dpi by poppler's pdftoppm (Debian's `chromium` and
// `poppler-utils`, installed by scripts/setup.sh), and on the rendered page:
// the scale bar measured (the dark blob at least 50 mm long and under 10 mm
// tall: its length in pixels over the resolution) against the length the
// sheet states, every tag found by OpenCV's ArUco detector and its side
// measured against the side asked for, and no ink inside the margins. A
// sheet scaled by the browser, a page of the wrong paper or a bar drawn the
// wrong length fails. The sheets, PDFs and renders stay in
// build/test-output/sheets/PAPER/ (the test prints what it measured).
// Without a browser: a paper that is not a4 or letter, and a tag too large
// for the paper, exit with code 2, name the flag or file, and write nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <string>
#include <vector>

#include "e2e_util.h"

namespace crashlab::e2e {
namespace {

namespace fs = std::filesystem;

constexpr double kDpi = 300.0, kPxPerMm = kDpi / 25.4, kPtPerMm = 72.0 / 25.4;
constexpr double kMarginMm = 10.0;  // video::kSheetMarginMm

fs::path Fresh(const std::string& name) {
  const char* bin = std::getenv("CRASHLAB_BIN");
  const fs::path dir =
      fs::path(bin ? bin : "build/crashlab").parent_path() / "test-output" / "sheets" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

int Shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct PrintedPage {
  int pages = 0;                       // in the PDF
  double width_mm = 0, height_mm = 0;  // its first MediaBox
  cv::Mat gray;                        // the first page at kDpi
};

// `svg` printed to `svg`.pdf by headless Chromium, its first page rendered to
// `svg`-1.pgm by pdftoppm.
PrintedPage Print(const fs::path& svg) {
  PrintedPage p;
  const fs::path pdf = svg.string() + ".pdf";
  const std::string print = FindOnPath("chromium") +
                            " --headless --no-sandbox --disable-gpu --no-first-run"
                            " --disable-extensions --no-pdf-header-footer --print-to-pdf=" +
                            pdf.string() + " file://" + fs::absolute(svg).string() + " 2>" +
                            svg.string() + ".log";
  EXPECT_EQ(Shell(print), 0) << print;
  const std::string bytes = ReadFile(pdf);
  const std::regex page("/Type\\s*/Page[^s]"),
      box("/MediaBox\\s*\\[\\s*0\\s+0\\s+([0-9.]+)\\s+([0-9.]+)\\s*\\]");
  p.pages = static_cast<int>(std::distance(std::sregex_iterator(bytes.begin(), bytes.end(), page),
                                           std::sregex_iterator()));
  std::smatch m;
  if (std::regex_search(bytes, m, box)) {
    p.width_mm = std::stod(m[1]) / kPtPerMm;
    p.height_mm = std::stod(m[2]) / kPtPerMm;
  }
  const std::string render = FindOnPath("pdftoppm") + " -r " + std::to_string(int(kDpi)) +
                             " -gray -f 1 -l 1 " + pdf.string() + " " + svg.string();
  EXPECT_EQ(Shell(render), 0) << render;
  p.gray = cv::imread(svg.string() + "-1.pgm", cv::IMREAD_GRAYSCALE);
  return p;
}

// The scale bar's length in mm: the one dark blob at least 50 mm long and
// under 10 mm tall (its end marks and the bar between them), or 0.
double ScaleBarMm(const cv::Mat& gray) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(gray < 128, labels, stats, centroids, 8);
  double length_mm = 0.0;
  int found = 0;
  for (int i = 1; i < n; ++i) {
    const double w = stats.at<int>(i, cv::CC_STAT_WIDTH) / kPxPerMm,
                 h = stats.at<int>(i, cv::CC_STAT_HEIGHT) / kPxPerMm;
    if (w >= 50.0 && h < 10.0) {
      length_mm = w;
      ++found;
    }
  }
  EXPECT_EQ(found, 1) << "scale bars found";
  return found == 1 ? length_mm : 0.0;
}

// The length the sheet states for its bar, from its text.
double StatedBarMm(const std::string& svg) {
  std::smatch m;
  const std::regex stated("this bar is ([0-9.]+) mm");
  return std::regex_search(svg, m, stated) ? std::stod(m[1]) : -1.0;
}

struct FoundTag {
  int id = -1;
  double side_mm = 0;
};

std::vector<FoundTag> FindTags(const cv::Mat& gray) {
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(gray, dictionary, corners, ids, params);
  std::vector<FoundTag> tags;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    double perimeter = 0;
    for (int k = 0; k < 4; ++k) perimeter += cv::norm(corners[i][k] - corners[i][(k + 1) % 4]);
    tags.push_back({ids[i], perimeter / 4 / kPxPerMm});
  }
  return tags;
}

// One printed sheet: one page of `paper_mm` (turned when `landscape`), the
// bar its stated length, no ink in the margins, the tags `ids` at `side_mm`.
void ExpectPrintsTrue(const fs::path& svg, const std::string& paper, double paper_w_mm,
                      double paper_h_mm, const std::vector<int>& ids, double side_mm) {
  SCOPED_TRACE(svg.string());
  ASSERT_TRUE(fs::exists(svg));
  const PrintedPage p = Print(svg);
  ASSERT_FALSE(p.gray.empty()) << "no render of " << svg;
  EXPECT_EQ(p.pages, 1);
  EXPECT_NEAR(p.width_mm, paper_w_mm, 0.5) << "MediaBox width";
  EXPECT_NEAR(p.height_mm, paper_h_mm, 0.5) << "MediaBox height";
  EXPECT_NEAR(p.gray.cols / kPxPerMm, paper_w_mm, 0.5);
  EXPECT_NEAR(p.gray.rows / kPxPerMm, paper_h_mm, 0.5);
  const double stated = StatedBarMm(ReadFile(svg)), measured = ScaleBarMm(p.gray);
  std::printf("%s on %s: page %.2f x %.2f mm (MediaBox), scale bar %.2f mm (states %.0f mm)\n",
              svg.filename().c_str(), paper.c_str(), p.width_mm, p.height_mm, measured, stated);
  EXPECT_GT(stated, 50.0);
  EXPECT_NEAR(measured, stated, 0.5);
  const cv::Rect ink = cv::boundingRect(p.gray < 128);
  const double left = ink.x / kPxPerMm, top = ink.y / kPxPerMm,
               right = p.width_mm - (ink.x + ink.width) / kPxPerMm,
               bottom = p.height_mm - (ink.y + ink.height) / kPxPerMm;
  std::printf("  ink margins: left %.2f, top %.2f, right %.2f, bottom %.2f mm\n", left, top, right,
              bottom);
  for (const double margin : {left, top, right, bottom}) EXPECT_GE(margin, kMarginMm - 0.2);
  std::vector<int> found_ids;
  for (const FoundTag& t : FindTags(p.gray)) {
    found_ids.push_back(t.id);
    std::printf("  tag %d: side %.2f mm (asked %.1f mm)\n", t.id, t.side_mm, side_mm);
    EXPECT_NEAR(t.side_mm, side_mm, 0.5) << "tag " << t.id;
  }
  std::sort(found_ids.begin(), found_ids.end());
  EXPECT_EQ(found_ids, ids);
}

class SheetsPrint : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    ASSERT_FALSE(FindOnPath("chromium").empty())
        << "chromium is not installed (apt-get install chromium; scripts/setup.sh installs it)";
    ASSERT_FALSE(FindOnPath("pdftoppm").empty())
        << "pdftoppm is not installed (apt-get install poppler-utils; scripts/setup.sh "
           "installs it)";
  }
};

TEST_P(SheetsPrint, AtTrueSize) {
  const std::string paper = GetParam();
  const bool a4 = paper == "a4";
  const double w = a4 ? 210.0 : 215.9, h = a4 ? 297.0 : 279.4;
  const fs::path dir = Fresh(paper) / "sheets";
  const RunResult r = RunCrashlab(
      "markers --vehicles datasets/scenarios/classroom.yaml --floor-tags "
      "datasets/classroom/floor_tags.csv --charuco 7x5:0.03:0.022 --paper " +
      paper + " --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The classroom's four 150 mm floor tags, one a page; its two robots' 72 mm
  // tags side by side on one page.
  for (int page = 1; page <= 4; ++page) {
    EXPECT_TRUE(fs::exists(dir / ("floor_tags_" + std::to_string(page) + ".svg"))) << page;
  }
  EXPECT_FALSE(fs::exists(dir / "floor_tags_5.svg"));
  EXPECT_FALSE(fs::exists(dir / "vehicle_tags_2.svg"));
  ExpectPrintsTrue(dir / "floor_tags_1.svg", paper, w, h, {20}, 150.0);
  ExpectPrintsTrue(dir / "vehicle_tags_1.svg", paper, w, h, {3, 7}, 72.0);
  // A 210 x 150 mm board: landscape on either paper. Its markers are 22 mm.
  std::vector<int> board_ids(17);
  for (int i = 0; i < 17; ++i) board_ids[i] = i;
  ExpectPrintsTrue(dir / "charuco.svg", paper, h, w, board_ids, 22.0);
}

INSTANTIATE_TEST_SUITE_P(Paper, SheetsPrint, ::testing::Values("a4", "letter"));

TEST(SheetsCli, BadPaperOrTooLargeATagWritesNothing) {
  const fs::path dir = TempDir("sheets");
  RunResult r =
      RunCrashlab("markers --vehicles datasets/scenarios/classroom.yaml --paper a5 --out " +
                  (dir / "a").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--paper"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "a"));
  r = RunCrashlab(
      "markers --vehicles datasets/scenarios/classroom.yaml --tag-side-m 0.16 --paper letter "
      "--out " +
      (dir / "b").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--tag-side-m"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the largest that fits is"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "b"));
  WriteFile(dir / "tags.csv", "id,x_m,y_m,side_m\n1,0,0,0.1\n2,1,0,0.2\n");
  r = RunCrashlab("markers --floor-tags " + (dir / "tags.csv").string() + " --out " +
                  (dir / "c").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("tags.csv:3: side_m"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "c"));
  // The help says the default.
  r = RunCrashlab("markers --help");
  EXPECT_NE(r.output.find("a4 (210 x 297 mm, the default)"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace crashlab::e2e
