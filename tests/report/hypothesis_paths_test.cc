// The floor plan of the hypotheses' predicted paths (report/hypothesis_paths.h)
// and the identify page that draws it: axes in metres, every hypothesis in
// the legend with an end marker and its label (one that barely moves too),
// the lamp, the track, and the answer in a sentence naming identify.json's best.
#include "report/hypothesis_paths.h"

#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "report/report.h"
#include "report_test_util.h"

namespace crashlab::report {
namespace {

using testing::Count;

int Matches(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern);
  return static_cast<int>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

TEST(HypothesisPaths, LengthsReadInMillimetresOrMetres) {
  EXPECT_EQ(FormatLength(4.0e-5), "0.04 mm");
  EXPECT_EQ(FormatLength(0.0032), "3.2 mm");
  EXPECT_EQ(FormatLength(0.0551), "55 mm");
  EXPECT_EQ(FormatLength(0.413), "0.41 m");
  EXPECT_EQ(FormatLength(4.3), "4.3 m");
  EXPECT_EQ(FormatLength(12.4), "12 m");
  EXPECT_DOUBLE_EQ(PathLength({{0, 0}, {3, 4}, {3, 5}}), 6.0);
}

HypothesisFigure FourStories() {
  HypothesisFigure f;
  f.title = "four stories";
  f.lamps = {{0.25, 0.35}};
  f.start = Point{-0.6, -0.3};
  f.paths = {{"love", {{-0.6, -0.3}, {0.0, 0.1}, {0.2, 0.3}}, "love's"},
             {"fear", {{-0.6, -0.3}, {-0.59, -0.3}, {-0.58, -0.3}}, "fear's"},  // 20 mm
             {"aggression", {{-0.6, -0.3}, {0.25, 0.35}}, ""},                  // into the lamp
             {"none:0", {{-0.6, -0.3}}, ""}};                                   // stands still
  return f;
}

TEST(HypothesisPaths, EveryHypothesisShowsWithItsEndAndLabelOnMetreAxes) {
  const std::string svg = HypothesisPathsSvg(FourStories());
  EXPECT_NE(svg.find(">x [m]</text>"), std::string::npos);
  EXPECT_NE(svg.find(">y [m]</text>"), std::string::npos);
  // Tick labels in metres on both axes: at least three each, at round numbers.
  EXPECT_GE(Matches(svg, "text-anchor=\"middle\" class=\"tick\">-?[0-9.]+</text>"), 3);
  EXPECT_GE(Matches(svg, "text-anchor=\"end\" class=\"tick\">-?[0-9.]+</text>"), 3);
  // Each hypothesis: a legend entry saying how far it moves, a marker at its
  // end and its name beside it; the one that stands still too.
  for (const char* entry : {">love (moves 1 m)<", ">fear (moves 20 mm)<",
                            ">aggression (moves 1.1 m)<", ">none:0 (moves 0 mm)<"}) {
    EXPECT_EQ(Count(svg, entry), 1) << entry;
  }
  for (const char* name : {"love", "fear", "aggression", "none:0"}) {
    EXPECT_EQ(Count(svg, std::string("<title>") + name + ": its end</title>"), 1) << name;
    EXPECT_EQ(Count(svg, std::string("\">") + name + "</text>"), 1) << name;
  }
  // Four paths (the one that stands still a line of no length), each its
  // own dash pattern (the first solid), in the plot and the legend.
  EXPECT_EQ(Count(svg, "<polyline"), 4);
  EXPECT_EQ(Count(svg, "stroke-dasharray=\"9 4\""), 2);  // fear: its path and its legend sample
  EXPECT_EQ(Count(svg, "stroke-dasharray=\"2 3\""), 2);
  EXPECT_EQ(Count(svg, "stroke-dasharray=\"12 3 3 3\""), 2);
  EXPECT_EQ(Count(svg, ">lamp</text>"), 1);
  EXPECT_EQ(Count(svg, ">start</text>"), 1);
  EXPECT_EQ(svg.find("xmlns"), std::string::npos);  // for a page
  EXPECT_EQ(svg, HypothesisPathsSvg(FourStories()));
  HypothesisFigure file = FourStories();
  file.standalone = true;
  EXPECT_EQ(HypothesisPathsSvg(file).rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
}

// Labels of ends that nearly coincide are stacked a line apart, not drawn
// over each other.
TEST(HypothesisPaths, LabelsOfCoincidingEndsDoNotOverlap) {
  HypothesisFigure f = FourStories();
  f.paths = {{"love", {{0, 0}, {1, 1}}, ""}, {"custom", {{0, 0}, {1, 1}}, ""}};
  const std::string svg = HypothesisPathsSvg(f);
  std::smatch love, custom;
  ASSERT_TRUE(std::regex_search(svg, love, std::regex("y=\"([0-9.]+)\" fill=\"[^\"]+\">love<")));
  ASSERT_TRUE(
      std::regex_search(svg, custom, std::regex("y=\"([0-9.]+)\" fill=\"[^\"]+\">custom<")));
  EXPECT_NEAR(std::stod(custom[1]) - std::stod(love[1]), 14.0, 1e-9);
}

const char* const kIdentifyJson = R"({"lights": [{"x_m": 0.25, "y_m": 0.35, "z_m": 0.05,
  "intensity": 1}],
  "vehicles": [{"name": "red", "points": 3, "t0_s": 0, "t1_s": 0.2, "noise_sigma_m": 0.0003,
    "best": "fear", "ties": [], "warnings": [],
    "ranking": [
      {"controller": "fear", "kind": "fear", "fitted": true, "weight": 0.999, "bic": 11.38,
       "chi2": 0.158, "parameter_count": 4, "rms_residual_m": 0.00312, "parameters": {},
       "path": {"t_s": [0, 0.1, 0.2], "x_m": [0, 0.01, 0.02], "y_m": [0, 0, 0.001]}},
      {"controller": "custom", "kind": "custom", "fitted": true, "weight": 0.001, "bic": 30,
       "chi2": 0.1, "parameter_count": 9, "rms_residual_m": 0.003, "parameters": {},
       "path": {"t_s": [0, 0.1, 0.2], "x_m": [0, 0.01, 0.02], "y_m": [0, 0, 0.001]}},
      {"controller": "love", "kind": "love", "fitted": true, "weight": 0, "bic": 1e5,
       "chi2": 1e5, "parameter_count": 4, "rms_residual_m": 0.413, "parameters": {},
       "path": {"t_s": [0, 0.1, 0.2], "x_m": [0, 0.2, 0.4], "y_m": [0, 0.2, 0.4]}},
      {"controller": "none", "kind": "none", "fitted": false, "not_fitted_reason": "no",
       "weight": 0, "bic": 0, "chi2": 0, "parameter_count": 4, "rms_residual_m": 0,
       "parameters": {}}]}]})";

TEST(ReportHtml, AnIdentifyPageDrawsTheLampTheTrackAndEachPredictionAndAnswers) {
  FolderContents c;
  c.folder_name = "lamp";
  c.files["identify.json"] = kIdentifyJson;
  c.files["tracks.csv"] =
      "t_s,vehicle,x_m,y_m\n0,red,0,0\n0.1,red,0.0101,0\n0.2,red,0.0199,0.001\n";
  const std::string html = ReportHtml(c);
  // The answer, naming identify.json's best and the nearest named rival
  // (custom, the general map, is no rival story).
  EXPECT_NE(html.find("<p class=\"lead\">Red runs fear: its track matches fear&#39;s prediction "
                      "to 3.1 mm (rms); the next best, love, misses it by 0.41 m.</p>"),
            std::string::npos)
      << html;
  // One figure with the lamp, the track and a path per fitted hypothesis.
  const std::size_t at = html.find("red: the track observed and each hypothesis");
  ASSERT_NE(at, std::string::npos);
  const std::string figure = html.substr(at, html.find("</svg>", at) - at);
  EXPECT_EQ(Count(figure, ">lamp</text>"), 1);
  EXPECT_EQ(Count(figure, "<title>tracks.csv: x_m, y_m of red</title>"), 1);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(Count(figure, "<title>identify.json \xE2\x86\x92 vehicles[0].ranking[" +
                                std::to_string(k) + "].path</title>"),
              1)
        << k;
  }
  EXPECT_EQ(Count(figure, "ranking[3].path"), 0);  // not fitted: no path
  EXPECT_EQ(Count(figure, ": its end</title>"), 3);
  // The table's BIC of 1e5 reads as a number, with no exponent.
  EXPECT_NE(html.find(">100,000<"), std::string::npos) << html;
  EXPECT_EQ(html.find("e+0"), std::string::npos);
}

}  // namespace
}  // namespace crashlab::report
