// crashlab report, end to end, the page opened in headless Chromium (Debian's
// `chromium`, installed by scripts/setup.sh): on a reconstruct folder (small
// rendered T-bone footage, tracked and fitted without simulation in the loop:
// a few seconds), on a simulate folder (trajectory.csv, events.json,
// scenario.resolved.yaml), on the demo's and a graded homework's, and on
// every other kind (track, fit, identify, experiment's figure, homework
// make's key), what a teacher reads on each checked against the file it is
// from. Each page is screenshotted and the screenshot checked
// (decoded, not blank, the vehicles' colours drawn), its DOM checked for the
// plots, Chromium's log for console errors (a Content-Security-Policy
// violation is one), and the page for any URL that could leave it. The
// folders, pages and screenshots are kept in build/test-output/report/TEST/
// for a person to look at (the test prints the screenshot's path).
// Bad input: a corrupt reconstruction.json exits with code 2, names the file
// and writes no report.html.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/estimate.h"
#include "e2e_util.h"

namespace crashlab::e2e {
namespace {

namespace fs = std::filesystem;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// Where the test's folders and screenshots stay: beside the crashlab binary.
fs::path OutputRoot() {
  const char* bin = std::getenv("CRASHLAB_BIN");
  return fs::path(bin ? bin : "build/crashlab").parent_path() / "test-output" / "report";
}

struct Browser {
  int exit_code = -1;
  std::string dom;  // --dump-dom
  std::string log;  // Chromium's own log (stderr)
};

// Opens `page` in headless Chromium once: the DOM dumped, a screenshot to
// `png` (when given), every console message logged, and every host name
// resolving to nothing (a request that got past the CSP would fail, and log).
Browser OpenInChromium(const fs::path& page, const fs::path& png) {
  const std::string chromium = FindOnPath("chromium");
  Browser b;
  const fs::path log = png.empty() ? page.string() + ".log" : png.string() + ".log";
  const std::string command =
      chromium +
      " --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions"
      " --enable-logging=stderr --v=0 --host-resolver-rules=\"MAP * ~NOTFOUND\"" +
      (png.empty() ? "" : " --window-size=1200,3000 --screenshot=" + png.string()) +
      " --dump-dom file://" + fs::absolute(page).string() + " 2>" + log.string();
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return b;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) b.dom.append(buf, n);
  const int status = pclose(pipe);
  b.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  b.log = ReadFile(log);
  return b;
}

// The log's lines that are page errors: console messages (the page has no
// script, so any is an error: a CSP violation, say), uncaught errors, refusals,
// failed loads.
std::vector<std::string> PageErrors(const std::string& log) {
  std::vector<std::string> errors;
  std::istringstream in(log);
  const std::regex bad(
      ":CONSOLE|Uncaught|Refused to|violates the following Content Security|"
      "net::ERR_");
  for (std::string line; std::getline(in, line);) {
    if (std::regex_search(line, bad)) errors.push_back(line);
  }
  return errors;
}

// No URL in a src or href (only data: images), the CSP in place.
void ExpectNothingLeaves(const std::string& html) {
  EXPECT_NE(html.find("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src "
                      "'none'; img-src data:; style-src 'unsafe-inline'\">"),
            std::string::npos);
  // By hand, not std::regex: libstdc++'s recurses per character, and a
  // key frame's data: URI is a hundred kilobytes.
  for (const std::string attribute : {"src=", "href=", "action="}) {
    for (std::size_t p = html.find(attribute); p != std::string::npos;
         p = html.find(attribute, p + 1)) {
      const std::string value = html.substr(p + attribute.size(), 40);
      EXPECT_EQ(value.rfind("\"data:image/jpeg;base64,", 0), 0u)
          << "a reference that is not a data: image: " << attribute << value;
    }
  }
  EXPECT_EQ(html.find("http:"), std::string::npos);
  EXPECT_EQ(html.find("https:"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
}

// Decodes the screenshot: not blank (1.5 % of it or more not white, grey
// levels spread: a blank page has neither), and the red and blue of the
// vehicles drawn in it (or, `vehicles` false, the green of full credit).
void ExpectScreenshotShowsThePage(const fs::path& png, bool vehicles = true) {
  ASSERT_TRUE(fs::exists(png)) << png;
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << "not a decodable PNG: " << png;
  EXPECT_EQ(image.cols, 1200);
  int not_white = 0, red = 0, blue = 0, green = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);  // BGR
      if (p[0] < 235 || p[1] < 235 || p[2] < 235) ++not_white;
      if (p[2] > 170 && p[1] < 90 && p[0] < 90) ++red;                 // #d62728
      if (p[0] > 140 && p[1] > 80 && p[1] < 150 && p[2] < 80) ++blue;  // #1f77b4
      if (p[1] > 130 && p[0] < 110 && p[2] < 110) ++green;             // #2ca02c
    }
  }
  cv::Scalar mean, stddev;
  cv::meanStdDev(image, mean, stddev);
  const double fraction = static_cast<double>(not_white) / (image.rows * image.cols);
  std::printf(
      "screenshot %s: %.1f %% not white, %d red, %d blue and %d green pixels, grey sd %.1f\n",
      fs::absolute(png).c_str(), 100 * fraction, red, blue, green, stddev[1]);
  EXPECT_GT(fraction, 0.015);
  EXPECT_GT(stddev[1], 10.0);
  if (vehicles) {
    EXPECT_GT(red, 500);
    EXPECT_GT(blue, 500);
  } else {
    EXPECT_GT(green, 500);
  }
}

// The test's own folder under OutputRoot(), empty (tests may run side by side).
fs::path Fresh(const std::string& name) {
  const fs::path dir = OutputRoot() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A small rendered T-bone in `dir` (about 2 s): a simulate folder with footage.
void Render(const fs::path& dir) {
  const RunResult r = RunCrashlab(
      "render datasets/scenarios/t-bone.yaml --width 640 --height 360 --fps 15 --subframes 1 "
      "-q --out " +
      dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

class ReportCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(FindOnPath("chromium").empty())
        << "chromium is not installed (apt-get install chromium; scripts/setup.sh installs it): "
           "the report page cannot be checked in a browser";
  }
};

TEST_F(ReportCli, ReconstructFolderInChromium) {
  // Rendered, tracked and fitted without simulation in the loop (about 3 s).
  const fs::path root = Fresh("reconstruct"), dir = root / "folder";
  ASSERT_NO_FATAL_FAILURE(Render(root / "render"));
  const RunResult rec = RunCrashlab(
      "reconstruct " + (root / "render/footage.mp4").string() + " --camera " +
      (root / "render/camera.yaml").string() +
      " --vehicles datasets/scenarios/t-bone.yaml --no-simulation-fit -q --out " + dir.string());
  ASSERT_EQ(rec.exit_code, 0) << rec.output;
  const RunResult r = RunCrashlab("report " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("reconstruct folder"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3 key frame(s)"), std::string::npos) << r.output;
  const std::string html = ReadFile(dir / "report.html");
  ExpectNothingLeaves(html);
  const fs::path png = root / "report.png";
  const Browser b = OpenInChromium(dir / "report.html", png);
  ASSERT_EQ(b.exit_code, 0) << b.log;
  // The summary's momentum diagram, paths, speeds, the impact: four plots; tracks
  // and fits drawn; 95 % ellipses of every fitted state (2 vehicles x initial, pre, post).
  EXPECT_EQ(Count(b.dom, "<svg"), 4) << b.dom.substr(0, 2000);
  EXPECT_NE(b.dom.find("<h2>Summary</h2>"), std::string::npos);
  EXPECT_GE(Count(b.dom, "<polyline"), 4);
  EXPECT_GE(Count(b.dom, "<ellipse"), 6);
  EXPECT_GE(Count(b.dom, "class=\"arrow\""), 10);
  EXPECT_EQ(Count(b.dom, "<img "), 3);  // first, impact, last frame
  EXPECT_GE(Count(b.dom, "<table"), 3);
  EXPECT_NE(b.dom.find("reconstruction.json \xE2\x86\x92 impact.delta_v_mps.red"),
            std::string::npos);
  const std::vector<std::string> errors = PageErrors(b.log);
  EXPECT_TRUE(errors.empty()) << errors.front();
  ExpectScreenshotShowsThePage(png);
  // The same folder, the same bytes.
  ASSERT_EQ(RunCrashlab("report -q " + dir.string()).exit_code, 0);
  EXPECT_EQ(ReadFile(dir / "report.html"), html);
}

// The demo's own folder, as `crashlab demo` leaves it (it writes the page
// itself): simulation in the loop beside the fit, the simulator's truth from
// render/, key frames of the footage.
TEST_F(ReportCli, DemoFolderInChromium) {
  const fs::path root = Fresh("demo"), dir = root / "demo";
  const RunResult d = RunCrashlab("demo --out " + dir.string());
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_NE(d.output.find("page: " + (dir / "report.html").string()), std::string::npos)
      << d.output;
  const std::string html = ReadFile(dir / "report.html");
  ExpectNothingLeaves(html);
  const fs::path png = root / "report.png";
  const Browser b = OpenInChromium(dir / "report.html", png);
  ASSERT_EQ(b.exit_code, 0) << b.log;
  EXPECT_EQ(Count(b.dom, "<svg"), 4);   // the summary's momenta, paths, speeds, the impact
  EXPECT_EQ(Count(b.dom, "<img "), 3);  // first, impact, last frame
  EXPECT_NE(b.dom.find("<h2>Summary</h2>"), std::string::npos);
  EXPECT_GE(Count(b.dom, "<ellipse"), 6);
  EXPECT_NE(b.dom.find("Simulation in the loop"), std::string::npos);
  EXPECT_NE(b.dom.find("simulation_fit.json"), std::string::npos);
  EXPECT_NE(b.dom.find("render/events.json"), std::string::npos);  // the truth beside
  const std::vector<std::string> errors = PageErrors(b.log);
  EXPECT_TRUE(errors.empty()) << errors.front();
  ExpectScreenshotShowsThePage(png);
}

TEST_F(ReportCli, SimulateFolderInChromium) {
  const fs::path root = Fresh("simulate"), dir = root / "folder";
  const RunResult sim =
      RunCrashlab("simulate datasets/scenarios/t-bone.yaml -q --out " + dir.string());
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const RunResult r = RunCrashlab("report " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("simulate folder"), std::string::npos) << r.output;
  const std::string html = ReadFile(dir / "report.html");
  ExpectNothingLeaves(html);
  const fs::path png = root / "report.png";
  const Browser b = OpenInChromium(dir / "report.html", png);
  ASSERT_EQ(b.exit_code, 0) << b.log;
  EXPECT_EQ(Count(b.dom, "<svg"), 4);  // the summary's momenta, paths, speeds, the impact
  EXPECT_GE(Count(b.dom, "<polyline"), 4);
  EXPECT_NE(b.dom.find("<h2>Summary</h2>"), std::string::npos);
  EXPECT_NE(b.dom.find("Contact events"), std::string::npos);
  EXPECT_NE(b.dom.find("events.json \xE2\x86\x92 collisions[0].impulse_Ns"), std::string::npos);
  const std::vector<std::string> errors = PageErrors(b.log);
  EXPECT_TRUE(errors.empty()) << errors.front();
  ExpectScreenshotShowsThePage(png);
}

// A graded class: the bundled momentum homework made for the bundled roster,
// checked with every student's key as their answers except a few slips, and
// the page of the graded folder in the browser: the per-question table and a
// histogram of each question's answers against the key.
TEST_F(ReportCli, HomeworkFolderInChromium) {
  const fs::path root = Fresh("homework"), made = root / "made", dir = root / "graded";
  const RunResult m = RunCrashlab(
      "homework make datasets/homework/momentum.yaml --roster datasets/homework/roster.csv "
      "--out " +
      made.string());
  ASSERT_EQ(m.exit_code, 0) << m.output;
  // key.csv as the class's answers, the first two rows' numbers times 100
  // (cm taken for m) and every `lost` answer of the last student dropped.
  std::istringstream key(ReadFile(made / "key.csv"));
  std::string line, answers;
  std::getline(key, line);
  answers = "student,question,answer\n";
  std::vector<std::string> rows;
  while (std::getline(key, line)) rows.push_back(line);
  ASSERT_GT(rows.size(), 4u);
  const std::string last = rows.back().substr(0, rows.back().find(','));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::vector<std::string> f;
    std::stringstream row(rows[i]);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    if (f[0] == last && f[1] == "lost") continue;
    std::string a = f[2];
    if (i < 2) {
      const std::size_t end = a.find(' ');
      a = std::to_string(100.0 * std::stod(a.substr(0, end))) + a.substr(end);
    }
    answers += f[0] + "," + f[1] + "," + a + "\n";
  }
  WriteFile(root / "class.csv", answers);
  const RunResult c = RunCrashlab("homework check " + (made / "key.json").string() + " " +
                                  (root / "class.csv").string() + " --out " + dir.string());
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const RunResult r = RunCrashlab("report " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("homework check folder"), std::string::npos) << r.output;
  const std::string html = ReadFile(dir / "report.html");
  ExpectNothingLeaves(html);
  const fs::path png = root / "report.png";
  const Browser b = OpenInChromium(dir / "report.html", png);
  ASSERT_EQ(b.exit_code, 0) << b.log;
  EXPECT_NE(b.dom.find("The class: "), std::string::npos);
  EXPECT_NE(b.dom.find("units \xC3\x97"), std::string::npos);  // the slips column
  EXPECT_GE(Count(b.dom, "<svg"), 6);                          // a histogram per question
  EXPECT_GE(Count(b.dom, "<polygon"), 5);
  EXPECT_NE(b.dom.find("summary.json \xE2\x86\x92 questions[0].mean_credit"), std::string::npos);
  const std::vector<std::string> errors = PageErrors(b.log);
  EXPECT_TRUE(errors.empty()) << errors.front();
  ExpectScreenshotShowsThePage(png, false);
  // The assignment's own folder has a page too: its key.
  ASSERT_EQ(RunCrashlab("report -q " + made.string()).exit_code, 0);
  EXPECT_NE(ReadFile(made / "report.html").find("The key"), std::string::npos);
}

// The other kinds of folder, each as the docs make it, in the browser: its
// page (or experiment's figure) opens without an error, and what a teacher
// reads on it is the file's: the track page names both carts and draws
// their paths; the fit page shows cart 2's start speed and cart 1's
// acceleration as reconstruction.json has them; the identify page answers
// with identify.json's best; the experiment figure shows every hypothesis of
// experiment.json and the lamp; the homework's own page, its key, every
// student's answers as key.csv has them.
TEST_F(ReportCli, TrackFitIdentifyExperimentAndKeyInChromium) {
  const fs::path root = Fresh("other_kinds");
  const std::string r = root.string();
  for (const std::string& c :
       {"track datasets/real/two_carts/videos/two-carts_two-carts.mp4 --trk "
        "datasets/real/two_carts/two-carts_two-carts.trk --vehicles "
        "datasets/vehicles/carts.yaml -q --out " +
            r + "/track",
        "fit " + r + "/track/tracks.csv --vehicles datasets/vehicles/carts.yaml -q --out " + r +
            "/fit",
        "simulate datasets/scenarios/lamp-robot-teacher.yaml -q --out " + r + "/lamp",
        "identify " + r + "/lamp/trajectory.csv --scenario datasets/scenarios/lamp-robot.yaml " +
            "-q --out " + r + "/identify",
        "experiment --scenario datasets/scenarios/lamp-robot.yaml -q --out " + r + "/experiment",
        std::string("homework make datasets/homework/momentum.yaml --roster ") +
            "datasets/homework/roster.csv --out " + r + "/key"}) {
    const RunResult run = RunCrashlab(c);
    ASSERT_EQ(run.exit_code, 0) << c << "\n" << run.output;
  }
  for (const char* kind : {"track", "fit", "identify", "key"}) {
    const RunResult run = RunCrashlab("report -q " + (root / kind).string());
    ASSERT_EQ(run.exit_code, 0) << kind << "\n" << run.output;
  }
  const auto open = [&](const fs::path& page) {
    if (page.extension() == ".html") {
      ExpectNothingLeaves(ReadFile(page));
    } else {  // a figure: no reference to anything outside it
      EXPECT_EQ(ReadFile(page).find("href"), std::string::npos);
    }
    const Browser b =
        OpenInChromium(page, root / (page.parent_path().filename().string() + ".png"));
    EXPECT_EQ(b.exit_code, 0) << b.log;
    const std::vector<std::string> errors = PageErrors(b.log);
    EXPECT_TRUE(errors.empty()) << page << ": " << errors.front();
    return b.dom;
  };
  const std::string track = open(root / "track/report.html");
  EXPECT_NE(track.find("cart 1"), std::string::npos);
  EXPECT_NE(track.find("cart 2"), std::string::npos);
  EXPECT_GE(Count(track, "<polyline"), 2);
  const std::string fit = open(root / "fit/report.html");
  const nlohmann::json rec = nlohmann::json::parse(ReadFile(root / "fit/reconstruction.json"));
  const auto shown = [](const nlohmann::json& e) {
    return core::FormatEstimate(
        core::MakeEstimate(e["value"].get<double>(), e["sigma"].get<double>(), 0.0));
  };
  const std::string speed = shown(rec["vehicles"]["cart 2"]["start"]["speed_mps"]);
  const std::string accel =
      shown(rec["vehicles"]["cart 1"]["acceleration_mps2"]["along_track_mps2"]);
  EXPECT_NE(fit.find(speed), std::string::npos) << speed;
  EXPECT_NE(fit.find(accel), std::string::npos) << accel;
  const std::string identify = open(root / "identify/report.html");
  const nlohmann::json id = nlohmann::json::parse(ReadFile(root / "identify/identify.json"));
  const std::string best = id["vehicles"][0]["best"];
  EXPECT_EQ(best, "love");  // the teacher's copy's program
  EXPECT_NE(identify.find(" runs " + best + ": its track matches"), std::string::npos);
  EXPECT_NE(identify.find(">lamp</text>"), std::string::npos);
  const std::string figure = open(root / "experiment/experiment.svg");
  const nlohmann::json ex = nlohmann::json::parse(ReadFile(root / "experiment/experiment.json"));
  ASSERT_FALSE(ex["hypotheses"].empty());
  for (const auto& h : ex["hypotheses"]) {
    const std::string label = h.is_string() ? h.get<std::string>() : h["label"].get<std::string>();
    EXPECT_NE(figure.find(">" + label + "</text>"), std::string::npos) << label;
  }
  EXPECT_NE(figure.find(">lamp</text>"), std::string::npos);
  EXPECT_NE(figure.find("x [m]"), std::string::npos);
  const std::string key_page = open(root / "key/report.html");
  std::istringstream key_csv(ReadFile(root / "key/key.csv"));
  std::string line;
  std::getline(key_csv, line);  // student,question,answer,value_si,sigma_si
  int rows = 0;
  while (std::getline(key_csv, line)) {
    const std::size_t a = line.find(','), b = line.find(',', a + 1), c = line.find(',', b + 1);
    const std::string answer = line.substr(b + 1, c - b - 1);
    EXPECT_NE(key_page.find(answer), std::string::npos) << line;
    ++rows;
  }
  EXPECT_GE(rows, 5);
}

// The checks above can fail: a page that breaks its own CSP is caught by them.
TEST_F(ReportCli, TheBrowserChecksCatchAPageThatReachesOut) {
  const fs::path page = Fresh("reaches-out") / "reaches_out.html";
  WriteFile(page,
            "<!DOCTYPE html><html><head><meta http-equiv=\"Content-Security-Policy\" "
            "content=\"default-src 'none'; img-src data:; style-src 'unsafe-inline'\"></head>"
            "<body><img src=\"http://example.invalid/x.png\"></body></html>\n");
  const Browser b = OpenInChromium(page, "");
  ASSERT_EQ(b.exit_code, 0) << b.log;
  EXPECT_FALSE(PageErrors(b.log).empty()) << "Chromium's log did not show the blocked image:\n"
                                          << b.log;
}

TEST_F(ReportCli, CorruptReconstructionExitsWithCode2AndWritesNothing) {
  const fs::path dir = Fresh("corrupt");
  WriteFile(dir / "tracks.csv", "t_s,vehicle,x_m,y_m\n0,red,0,0\n0.1,red,0.01,0\n");
  WriteFile(dir / "reconstruction.json", "{\"vehicles\": {\"red\": {\"model\": \n");
  RunResult r = RunCrashlab("report " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find((dir / "reconstruction.json").string() + ":2"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "report.html"));
  // Valid JSON without what the report reads: the field is named.
  WriteFile(dir / "reconstruction.json",
            "{\"vehicles\": {\"red\": {\"model\": \"x\", \"mass_kg\": 0.6}}, \"impact\": null, "
            "\"warnings\": []}\n");
  r = RunCrashlab("report " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("reconstruction.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("vehicles.red.start"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "report.html"));
  // A folder crashlab did not write.
  const fs::path empty = Fresh("empty");
  r = RunCrashlab("report " + empty.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not an output folder of crashlab"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(empty / "report.html"));
}

}  // namespace
}  // namespace crashlab::e2e
