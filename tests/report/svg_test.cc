// The report page's writer without a browser: the SVG helper (nice ticks,
// escaping, equal scale), base64, the JSON fields that name their source, the
// folder kinds, and bad input named by file and field. The page in a real
// browser is tests/e2e/report_test.cc.
#include "report/svg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

#include "core/csv.h"
#include "core/error.h"
#include "report/html.h"
#include "report/report.h"
#include "report/source.h"
#include "report_test_util.h"

namespace crashlab::report {
namespace {

using testing::Count;

TEST(SvgPlot, NiceTicksAreRoundMultiplesCoveringTheRange) {
  EXPECT_EQ(NiceTicks(0, 1, 5), (std::vector<double>{0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  EXPECT_EQ(NiceTicks(-0.83, 0.61, 6),
            (std::vector<double>{-0.8, -0.6, -0.4, -0.2, 0, 0.2, 0.4, 0.6}));
  EXPECT_EQ(NiceTicks(3, -1, 4), (std::vector<double>{-1, 0, 1, 2, 3}));  // swapped bounds
  EXPECT_TRUE(NiceTicks(NAN, 1).empty());
  EXPECT_TRUE(NiceTicks(0, INFINITY).empty());
  // Every step is 1, 2 or 5 times a power of ten, the ticks its multiples within the range.
  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{
           {0, 4.0}, {1.883, 1.9}, {-1234, 98765}, {1e-7, 3e-7}, {-0.05, 0.05}, {7, 7}}) {
    const double step = NiceStep(lo, hi);
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
                std::abs(mantissa - 5) < 1e-9)
        << lo << " " << hi << ": step " << step;
    const std::vector<double> ticks = NiceTicks(lo, hi);
    ASSERT_GE(ticks.size(), 2u) << lo << " " << hi;
    EXPECT_LE(ticks.size(), 13u);
    for (double t : ticks) {
      EXPECT_NEAR(t / step, std::round(t / step), 1e-6) << t;
      if (lo < hi) {
        EXPECT_GE(t, lo - 1e-9 * step);
        EXPECT_LE(t, hi + 1e-9 * step);
      }
    }
  }
  // A single value gets ticks around it.
  const std::vector<double> around = NiceTicks(7, 7);
  EXPECT_LT(around.front(), 7);
  EXPECT_GT(around.back(), 7);
}

TEST(SvgPlot, EscapesNamesInTextAndAttributes) {
  EXPECT_EQ(EscapeXml("a<b>&\"c'd"), "a&lt;b&gt;&amp;&quot;c&#39;d");
  EXPECT_EQ(EscapeXml(std::string("x\x01y", 3)), "x\xEF\xBF\xBDy");
  SvgPlot plot({400, 300, "robot <red> & \"blue\"", "x [m]", "y [m]", false, {}});
  Style s;
  s.label = "<script>alert(1)</script>";
  s.tooltip = "a\" onmouseover=\"x";
  plot.Polyline({{0, 0}, {1, 1}}, s);
  plot.Label({0.5, 0.5}, "&lt; stays literal");
  const std::string svg = plot.Render();
  EXPECT_EQ(svg.find("<script>"), std::string::npos);
  EXPECT_NE(svg.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(svg.find("robot &lt;red&gt; &amp; &quot;blue&quot;"), std::string::npos);
  EXPECT_NE(svg.find("a&quot; onmouseover=&quot;x"), std::string::npos);
  EXPECT_NE(svg.find("&amp;lt; stays literal"), std::string::npos);
  EXPECT_EQ(svg.find("http"), std::string::npos);  // no xmlns, no URL of any kind
}

TEST(SvgPlot, EqualScaleDrawsACircleRound) {
  // Data far wider than tall: with equal scale one metre is as many pixels on both axes.
  SvgPlot plot({800, 400, "", "", "", true, {}});
  plot.Polyline({{-3, 0}, {3, 0.1}}, {});
  plot.Ellipse({0, 0}, 0.5, 0.5, 0.0, {});
  const std::string svg = plot.Render();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, std::regex("rx=\"([0-9.]+)\" ry=\"([0-9.]+)\"")));
  EXPECT_GT(std::stod(m[1]), 10);
  EXPECT_EQ(m[1], m[2]);
  // Without it the same ellipse is stretched.
  SvgPlot free({800, 400, "", "", "", false, {}});
  free.Polyline({{-3, 0}, {3, 0.1}}, {});
  free.Ellipse({0, 0}, 0.5, 0.5, 0.0, {});
  const std::string svg2 = free.Render();
  ASSERT_TRUE(std::regex_search(svg2, m, std::regex("rx=\"([0-9.]+)\" ry=\"([0-9.]+)\"")));
  EXPECT_NE(m[1], m[2]);
}

TEST(SvgPlot, DrawsEachKindOfItemAndALegendOncePerLabel) {
  SvgPlot plot({600, 400, "t", "x", "y", false, {0.0}});
  Style a;
  a.label = "red";
  plot.Polyline({{0, 1}, {1, 2}, {2, 1.5}}, a);
  plot.Polyline({{0, 2}, {1, 3}}, a);  // the same label: one legend entry
  plot.Polygon({{0, 0}, {1, 0}, {1, 1}}, {"#00ff00", 1, "", 0.2, "band", ""});
  plot.Arrow({0, 0}, {1, 1}, {});
  plot.Marker({1, 1}, 3, {});
  plot.ErrorBar(1, 0.5, 1.5, {});
  plot.Ellipse({1, 1}, 0.1, 0.2, 0.3, {});
  const std::string svg = plot.Render();
  EXPECT_EQ(Count(svg, "<svg"), 1);
  EXPECT_EQ(Count(svg, "<polyline"), 2);
  EXPECT_EQ(Count(svg, "<ellipse"), 1);
  EXPECT_EQ(Count(svg, "<circle"), 1);
  EXPECT_EQ(Count(svg, "class=\"arrow\""), 1);
  EXPECT_EQ(Count(svg, ">red</text>"), 1);
  EXPECT_EQ(Count(svg, ">band</text>"), 1);
  EXPECT_EQ(svg, plot.Render());  // the same calls, the same bytes
}

TEST(ReportHtml, Base64AndNumbers) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x80", 3)), "/wCA");
  EXPECT_EQ(FormatNumber(0.43231234), "0.4323");
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_EQ(FormatNumber(NAN), "n/a");
  EXPECT_EQ(FormatFixed(-0.00001, 4), "0.0000");
  EXPECT_EQ(FormatFixed(-0.8002, 4), "-0.8002");
}

TEST(ReportHtml, JsonFieldsNameTheirFileAndPath) {
  const JsonNode j = JsonNode::Parse(R"({"impact": {"delta_v_mps": {"red": 0.2}, "s": null}})",
                                     "reconstruction.json");
  EXPECT_EQ(j["impact"]["delta_v_mps"]["red"].Number(), 0.2);
  EXPECT_EQ(j["impact"]["delta_v_mps"]["red"].Source(),
            "reconstruction.json \xE2\x86\x92 impact.delta_v_mps.red");
  EXPECT_FALSE(j["impact"]["s"].NumberOrNull());
  try {
    j["impact"]["delta_v_mps"]["blue"].Number();
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "reconstruction.json");
    EXPECT_EQ(e.field(), "impact.delta_v_mps.blue");
  }
  try {
    j["impact"]["delta_v_mps"].Number();
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "impact.delta_v_mps");
    EXPECT_NE(std::string(e.what()).find("expected a number"), std::string::npos) << e.what();
  }
  try {
    JsonNode::Parse("{\n\"a\": 1,\n\"b\": tru\n}", "identify.json");
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "identify.json");
    EXPECT_EQ(e.line(), 3);
  }
  EXPECT_THROW(JsonNode::Parse("[1, 2]", "x.json"), core::InputError);
}

TEST(ReportHtml, FolderKindsFromTheFilesHeld) {
  EXPECT_EQ(DetectFolderKind({"identify.json", "tracks.csv"}, "d").name, "identify");
  EXPECT_EQ(DetectFolderKind({"reconstruction.json", "tracks.csv", "tracks.json"}, "d").name,
            "reconstruct");
  EXPECT_EQ(DetectFolderKind({"reconstruction.json"}, "d").name, "fit");
  EXPECT_EQ(DetectFolderKind({"tracks.csv", "tracks.json"}, "d").name, "track");
  EXPECT_EQ(DetectFolderKind({"trajectory.csv", "events.json"}, "d").name, "simulate");
  try {
    DetectFolderKind({"tracks.csv"}, "some/dir");
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "some/dir");
    EXPECT_NE(std::string(e.what()).find("not an output folder"), std::string::npos);
  }
}

TEST(ReportHtml, APageFromATrackedFolderHasItsPlotsAndNoRequest) {
  FolderContents c;
  c.folder_name = "a <folder> & more";
  c.files["tracks.csv"] =
      "t_s,frame,vehicle,x_m,y_m,u_px,v_px\n0,0,red,0,0,10,10\n0,0,blue,1,0,90,10\n"
      "0.1,1,red,0.1,0,12,10\n0.1,1,blue,1,0.1,90,12\n0.2,2,red,0.2,0.01,14,10\n"
      "0.2,2,blue,,,,\n0.3,3,blue,1,0.3,90,14\n";
  c.files["tracks.json"] = R"({"clip": "footage.mp4", "frames": 3, "mode": "color",
                               "notes": ["a note with <angle> brackets"]})";
  const std::string html = ReportHtml(c);
  EXPECT_NE(html.find(std::string("content=\"") + kContentSecurityPolicy + "\""),
            std::string::npos);
  EXPECT_EQ(Count(html, "<svg"), 2);  // paths and speeds
  EXPECT_EQ(Count(html, "<polyline"), 4);
  EXPECT_NE(html.find("a &lt;folder&gt; &amp; more"), std::string::npos);
  EXPECT_NE(html.find("a note with &lt;angle&gt; brackets"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html, ReportHtml(c));
  const std::optional<FootagePlan> plan = PlanKeyFrames(c);
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->clip, "footage.mp4");
  ASSERT_EQ(plan->frames.size(), 2u);  // first and last: no impact
  EXPECT_EQ(plan->frames[1].frame_index, 3);
  ASSERT_EQ(plan->frames[1].marks.size(), 1u);  // red has no row in frame 3
  EXPECT_EQ(plan->frames[1].marks[0].label, "blue");
  EXPECT_EQ(plan->frames[1].marks[0].trail_px.size(), 3u);  // not found in frame 2
}

TEST(ReportHtml, AnIdentifyPageRanksTheHypothesesWithTheirWeights) {
  FolderContents c;
  c.folder_name = "lamp";
  c.files["identify.json"] = R"({"vehicles": [{
    "name": "red", "points": 300, "t0_s": 0, "t1_s": 9.97, "noise_sigma_m": 0.0003,
    "best": "love", "ties": ["love", "explorer"], "warnings": ["a <warning>"],
    "against_custom": {"simple": "love", "statistic": 0.14, "dof": 5, "p_value": 0.99,
                       "verdict": "love explains the track as well as the general map (p = 0.99): the simple story is enough"},
    "ranking": [
      {"controller": "love", "kind": "love", "fitted": true, "weight": 0.75, "bic": 11.38,
       "chi2": 0.158, "parameter_count": 4, "rms_residual_m": 4.98e-05,
       "parameters": {"supply_scale": {"value": 1.0004, "sigma": 0.0006}}},
      {"controller": "fear", "kind": "fear", "fitted": false, "not_fitted_reason": "no light",
       "weight": 0.25, "bic": 13.6, "chi2": 5.2, "parameter_count": 4, "rms_residual_m": 0.2,
       "parameters": {}}]}]})";
  const std::string html = ReportHtml(c);
  EXPECT_NE(html.find("red: best love"), std::string::npos);
  EXPECT_NE(html.find("title=\"identify.json \xE2\x86\x92 vehicles[0].ranking[0].weight\">0.75"),
            std::string::npos);
  EXPECT_NE(html.find("<rect width=\"60.0\""), std::string::npos);  // 0.75 of an 80 px bar
  EXPECT_NE(html.find("<rect width=\"20.0\""), std::string::npos);
  EXPECT_NE(html.find("supply_scale 1.00040 \xC2\xB1 0.00060"), std::string::npos);
  EXPECT_NE(html.find("not fitted: no light"), std::string::npos);
  EXPECT_NE(html.find("Tied (explain the track equally): love, explorer."), std::string::npos);
  EXPECT_NE(html.find("red: a &lt;warning&gt;"), std::string::npos);
  EXPECT_NE(html.find("general map (p = 0.99): the simple story is enough."), std::string::npos);
  EXPECT_EQ(Count(html, "(p = "), 1);  // said once
  EXPECT_EQ(Count(html, "<svg"), 2);   // the weight bars; no tracks, no plots
}

// A graded class: the per-question table from summary.json, and the answers
// against the key as (answer - key) / tolerance, stacked by credit, from
// grades.csv (its quoted feedback read whole).
TEST(ReportHtml, AHomeworkPageHistogramsTheClassAgainstTheKey) {
  FolderContents c;
  c.folder_name = "graded";
  c.files["summary.json"] = R"({"homework": "hw3", "students": 3, "submissions": 1,
    "bad_files": 1, "total_points": 1, "mean_score": 0.5,
    "questions": [{"id": "v", "text": "speed", "answered": 3, "mean_credit": 0.5,
                   "full_credit": 1, "common_wrong_answers": [{"answer": "42 m/s", "count": 1}],
                   "slips": [{"slip": "units", "count": 1}]}],
    "errors": [{"file": "bad.zip", "error": "zip slip"}]})";
  c.files["grades.csv"] =
      "student,question,answer,key,tolerance,credit,feedback,slip,source,answer_si,key_si,"
      "tolerance_si\n"
      "a,v,0.42,0.42,0.01,1,correct,,x.csv,0.42,0.42,0.01\n"
      "b,v,0.435,0.42,0.01,0.5,\"close, not within\",,x.csv,0.435,0.42,0.01\n"
      "c,v,42,0.42,0.01,0,\"wrong: \"\"cm\"\"?\",units,x.csv,42,0.42,0.01\n";
  EXPECT_EQ(DetectFolderKind({"summary.json", "grades.csv"}, "d").name, "homework check");
  const std::string html = ReportHtml(c);
  EXPECT_NE(html.find("The class: hw3"), std::string::npos);
  EXPECT_NE(html.find("42 m/s \xC3\x97"
                      "1"),
            std::string::npos);
  EXPECT_NE(html.find("units \xC3\x97"
                      "1"),
            std::string::npos);
  EXPECT_NE(html.find("bad.zip: zip slip"), std::string::npos);
  EXPECT_EQ(Count(html, "<svg"), 2);      // the mean-credit bar and the histogram
  EXPECT_GE(Count(html, "<polygon"), 3);  // a bar per credit class
  EXPECT_NE(html.find("full credit"), std::string::npos);
  EXPECT_NE(html.find("no credit"), std::string::npos);
}

TEST(ReportHtml, BadFilesAreNamedByFileLineAndField) {
  FolderContents c;
  c.folder_name = "f";
  c.files["reconstruction.json"] = R"({"impact": null, "warnings": []})";
  try {
    ReportHtml(c);
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "reconstruction.json");
    EXPECT_EQ(e.field(), "vehicles");
  }
  c.files.clear();
  c.files["tracks.json"] = "{}";
  c.files["tracks.csv"] = "t_s,vehicle,x_m,y_m\n0,red,0,0\n0.1,red,zero,0\n";
  try {
    ReportHtml(c);
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "tracks.csv");
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "x_m");
  }
  c.files["tracks.csv"] = "t_s,vehicle,y_m\n0,red,0\n";
  try {
    ReportHtml(c);
    FAIL() << "no throw";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "tracks.csv");
    EXPECT_EQ(e.field(), "x_m");
  }
}

// grades.csv as homework check writes it (core/csv.h): an answer with a line
// break and guarded formulas reads back whole, as given. (A line-by-line
// reader once failed on it: "grades.csv:6: expected 12 fields, got 3".)
TEST(CsvTable, ReadsWhatTheOneWriterWrites) {
  const std::vector<std::string> header = {"student", "question", "answer", "key"};
  const std::vector<std::string> row = {"-1-1", "v", "12 deg\nor 13", "-43.9 deg"};
  const std::string text = core::CsvLine(header) + core::CsvLine(row) + core::CsvLine(row);
  const CsvTable t = CsvTable::Parse(text, "grades.csv");
  ASSERT_EQ(t.Rows(), 2u);
  EXPECT_EQ(t.Text(0, t.RequireColumn("student")), "-1-1");
  EXPECT_EQ(t.Text(1, t.RequireColumn("answer")), "12 deg\nor 13");
  EXPECT_EQ(t.Text(1, t.RequireColumn("key")), "-43.9 deg");
  try {
    CsvTable::Parse(text + "a,b\n", "grades.csv");
    ADD_FAILURE() << "a short row was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grades.csv:6"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace crashlab::report
