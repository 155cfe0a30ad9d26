// A teacher's first hour, as docs/classroom.md's section "Your first hour"
// writes it: its ```sh blocks are read from the doc and run as they stand
// (the leading `crashlab` of a line replaced by the built binary), each from
// a scratch folder holding a link to the project's datasets/, so that doc and
// test cannot drift. Then each page is opened and the answer a teacher looks
// for is read back against the file it comes from:
//  - the real clip: the Summary's answer holds reconstruction.json's verdict
//    (impact.verdict_momentum, verdict_energy) with the numbers of
//    impact.verdict, which agree with the relative changes they round;
//  - the crash staged by speed: the Summary's start line shows
//    trajectory.csv's first speeds, blue's the one the doc's copy of the
//    scenario stages, and its table events.json's speeds before and after the
//    impact, blue's before within a millimetre a second of the staged one;
//  - the homework: every student of the roster on the page with the name,
//    the score of summary.json, and each answer short of full credit with
//    the slip grades.csv names for it, which is the one the doc says the
//    student made;
//  - the lamp robot: the answer names identify.json's best program and the
//    next best, with their residuals.
// The doc's own quotations of the pages are checked to be on them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "core/csv.h"
#include "tests/e2e/e2e_util.h"

namespace crashlab::e2e {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string kHeading = "## Your first hour";

// The section's text, from its heading to the next heading of its level.
std::string Section() {
  const std::string doc = ReadFile("docs/classroom.md");
  const std::size_t start = doc.find("\n" + kHeading + "\n");
  if (start == std::string::npos) return "";
  const std::size_t end = doc.find("\n## ", start + 1);
  return doc.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

struct Block {
  std::string commands;  // the ```sh block's text
  std::string after;     // the doc's prose after it, up to the next block
};

std::vector<Block> Blocks() {
  const std::string s = Section();
  std::vector<Block> blocks;
  const std::string open = "```sh\n", close = "```\n";
  for (std::size_t p = s.find(open); p != std::string::npos;) {
    const std::size_t body = p + open.size(), end = s.find(close, body);
    if (end == std::string::npos) break;
    p = s.find(open, end + close.size());
    blocks.push_back({s.substr(body, end - body),
                      s.substr(end + close.size(), p == std::string::npos ? p : p - end)});
  }
  return blocks;
}

// The one block running `command` (e.g. "crashlab reconstruct").
Block BlockWith(const std::string& command) {
  const std::vector<Block> blocks = Blocks();
  const Block* found = nullptr;
  for (const Block& b : blocks) {
    if (b.commands.find(command) == std::string::npos) continue;
    EXPECT_EQ(found, nullptr) << "two blocks of '" << kHeading << "' run " << command;
    found = &b;
  }
  EXPECT_NE(found, nullptr) << "no block of '" << kHeading << "' runs " << command;
  return found ? *found : Block{};
}

std::string WithSpacesCollapsed(const std::string& text) {
  return std::regex_replace(text, std::regex(R"(\s+)"), " ");
}

// Text quoted in the prose as ("...", the line breaks of the doc taken out.
std::string Quoted(const std::string& prose) {
  const std::size_t start = prose.find("(\""), end = prose.find('"', start + 2);
  if (start == std::string::npos || end == std::string::npos) return "";
  return WithSpacesCollapsed(prose.substr(start + 2, end - start - 2));
}

// Runs the block in a fresh scratch folder beside a link to datasets/; the
// folder.
fs::path RunBlock(const Block& block, const std::string& stem) {
  const fs::path dir = TempDir(stem);
  fs::create_directory_symlink(fs::absolute("datasets"), dir / "datasets");
  const char* bin = std::getenv("CRASHLAB_BIN");
  EXPECT_NE(bin, nullptr) << "CRASHLAB_BIN is not set (run the tests through ctest)";
  const std::string script =
      std::regex_replace(block.commands, std::regex("^crashlab ", std::regex::multiline),
                         std::string(bin ? bin : "crashlab") + " ");
  WriteFile(dir / "block.sh", script);
  std::printf("first hour, in %s:\n%s", dir.c_str(), block.commands.c_str());
  const std::string command = "cd '" + dir.string() + "' && sh -e block.sh 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buf[4096];
  for (std::size_t n; pipe && (n = fread(buf, 1, sizeof buf, pipe)) > 0;) output.append(buf, n);
  const int status = pipe ? pclose(pipe) : -1;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << script << "\n" << output;
  return dir;
}

// The page's text between `start` and the end of its paragraph, entities
// undone.
std::string Paragraph(const std::string& html, const std::string& start) {
  const std::size_t p = html.find(start);
  if (p == std::string::npos) return "";
  std::string text = html.substr(p, html.find("</p>", p) - p);
  for (const auto& [entity, c] : std::vector<std::pair<std::string, std::string>>{
           {"&#39;", "'"}, {"&quot;", "\""}, {"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    text = std::regex_replace(text, std::regex(entity), c);
  }
  return text;
}

// `value` to `figures` significant figures, as the pages print them.
std::string Significant(double value, int figures) {
  const int decimals =
      std::max(0, figures - 1 - static_cast<int>(std::floor(std::log10(std::abs(value)))));
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

// A number as printed and the value it rounds: within half its last place.
void ExpectRounds(const std::string& printed, double value, const std::string& what) {
  const std::size_t dot = printed.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(printed.size() - dot - 1);
  EXPECT_LE(std::abs(std::stod(printed) - value), 0.5 * std::pow(10.0, -decimals) + 1e-12)
      << what << ": " << printed << " does not round " << value;
}

TEST(FirstHour, TheSectionHasFourJobsEachWithItsAnswer) {
  const std::vector<Block> blocks = Blocks();
  ASSERT_EQ(blocks.size(), 4u) << "docs/classroom.md, '" << kHeading << "'";
  for (const Block& b : blocks) EXPECT_NE(b.after.find("report.html"), std::string::npos);
}

TEST(FirstHour, ARealClipReconstructed) {
  const Block block = BlockWith("crashlab reconstruct");
  const fs::path out = RunBlock(block, "clip") / "out" / "pucks";
  const Json impact = Json::parse(ReadFile(out / "reconstruction.json"))["impact"];
  const std::string verdict = impact["verdict"], momentum = impact["verdict_momentum"],
                    energy = impact["verdict_energy"];
  EXPECT_EQ(verdict.rfind("momentum " + momentum + ": changed ", 0), 0u) << verdict;
  const std::string answer = Paragraph(ReadFile(out / "report.html"), "The answer: ");
  std::printf("the page: %s\nreconstruction.json: %s\n", answer.c_str(), verdict.c_str());
  EXPECT_NE(answer.find("momentum is " + momentum), std::string::npos) << answer;
  EXPECT_NE(answer.find("the collision is " + energy + ": "), std::string::npos) << answer;
  // The numbers of the verdict, on the page as they are in the JSON.
  std::smatch m, e;
  ASSERT_TRUE(std::regex_search(verdict, m, std::regex(R"(changed ([0-9.]+) \+- ([0-9.]+) %)")));
  ASSERT_TRUE(std::regex_search(
      verdict, e, std::regex(R"(([0-9.]+) \+- ([0-9.]+) % of the kinetic energy lost)")));
  EXPECT_NE(answer.find("changed " + m.str(1) + " \xC2\xB1 " + m.str(2) + " %"), std::string::npos)
      << answer;
  EXPECT_NE(answer.find(e.str(1) + " \xC2\xB1 " + e.str(2) + " % of the kinetic energy was lost"),
            std::string::npos)
      << answer;
  const Json& change = impact["window_average"]["momentum_change_relative"];
  ExpectRounds(m.str(1), 100.0 * change["value"].get<double>(), "momentum change [%]");
  ExpectRounds(m.str(2), 100.0 * change["sigma"].get<double>(), "its sigma [%]");
  const Json& lost = impact["kinetic_energy_lost_relative"];
  ExpectRounds(e.str(1), 100.0 * lost["value"].get<double>(), "kinetic energy lost [%]");
  ExpectRounds(e.str(2), 100.0 * lost["sigma"].get<double>(), "its sigma [%]");
  const std::string quoted = Quoted(block.after);
  ASSERT_FALSE(quoted.empty()) << block.after;
  EXPECT_NE(answer.find(quoted), std::string::npos) << "the doc quotes: " << quoted;
}

TEST(FirstHour, ACrashStagedBySpeed) {
  const Block block = BlockWith("crashlab simulate");
  const fs::path dir = RunBlock(block, "staged"), out = dir / "out" / "staged";
  // The speed the doc's copy of the scenario stages: its only number.
  std::smatch staged;
  const std::string yaml = ReadFile(dir / "out" / "staged.yaml");
  ASSERT_TRUE(std::regex_search(yaml, staged, std::regex(R"(speed_mps: ([0-9.]+))")));
  const Json collision = Json::parse(ReadFile(out / "events.json"))["collisions"].at(0);
  const std::string html = ReadFile(out / "report.html");
  // The start, as trajectory.csv's first rows have it: blue's is the speed
  // staged (exact: the simulation starts at it).
  core::CsvReadOptions plain;
  const std::vector<core::CsvRow> rows =
      core::ParseCsv(ReadFile(out / "trajectory.csv"), "trajectory.csv", plain);
  ASSERT_GT(rows.size(), 2u);
  const int vehicle = core::CsvColumn(rows[0], "vehicle");
  const int vx = core::CsvColumn(rows[0], "vx_mps"), vy = core::CsvColumn(rows[0], "vy_mps");
  std::string start = "At the start (t = 0.000 s): ";
  for (std::size_t r = 1; r <= 2; ++r) {
    const std::string& name = rows[r].fields[vehicle];
    const double speed = std::hypot(std::stod(rows[r].fields[vx]), std::stod(rows[r].fields[vy]));
    start += (r == 1 ? "" : ", ") + name + " " + Significant(speed, 3) + " m/s";
    if (name == "blue") {
      EXPECT_NEAR(speed, std::stod(staged.str(1)), 1e-6);
    }
  }
  const std::string start_line = Paragraph(html, "At the start ");
  std::printf("the page: %s\n", start_line.c_str());
  EXPECT_EQ(start_line.rfind(start + "; ", 0), 0u) << start_line;
  // blue's `pwm: auto`, as the PWM the simulator solved for it.
  std::smatch pwm;
  const std::string resolved = ReadFile(out / "scenario.resolved.yaml");
  ASSERT_TRUE(std::regex_search(resolved, pwm, std::regex(R"(pwm: ([0-9]+))"))) << resolved;
  EXPECT_NE(start_line.find("blue at PWM " + pwm.str(1) + " of 255"), std::string::npos)
      << start_line;
  EXPECT_EQ(start_line.rfind(Quoted(block.after), 0), 0u)
      << "the doc quotes: " << Quoted(block.after);
  for (const char* side : {"before", "after"}) {
    for (const auto& [name, v] : collision[side].items()) {
      const double speed = std::hypot(v["vx_mps"].get<double>(), v["vy_mps"].get<double>());
      std::smatch cell;
      const std::regex row("<td>" + name + "</td><td>" + side +
                           "</td><td[^>]*>[^<]*</td><td[^>]*>([^<]+)</td>");
      ASSERT_TRUE(std::regex_search(html, cell, row)) << name << " " << side;
      std::printf("the page: %s %s the impact %s m/s (events.json %.6f)\n", name.c_str(), side,
                  cell.str(1).c_str(), speed);
      EXPECT_EQ(cell.str(1), Significant(speed, 3)) << name << " " << side;
      if (std::string(side) == "after") continue;
      // The doc's sentence gives the speeds before the impact as the page does.
      EXPECT_NE(WithSpacesCollapsed(block.after).find(name + " " + cell.str(1) + " m/s"),
                std::string::npos)
          << block.after;
      // Blue, at pwm: auto, strikes at the speed staged: the nearest PWM step's
      // (1.7 mm/s apart), and steady by the impact.
      if (name == "blue") {
        EXPECT_NEAR(speed, std::stod(staged.str(1)), 0.001);
      }
    }
  }
}

TEST(FirstHour, AHomeworkForFiveStudentsWithTypicalMistakes) {
  const Block block = BlockWith("crashlab homework check");
  const fs::path out = RunBlock(block, "homework") / "out" / "graded";
  // The slips of datasets/homework/answers-five.csv, as the doc tells them
  // (before the block: the doc names each student).
  const std::map<std::string, std::string> expected = {
      {"Ada Lovelace", ""},
      {"Alan Turing", "velocity (credit 0): units"},
      {"Grace Hopper", "lost (credit 0): sign"},
      {"Emmy Noether", "heading (credit 0): from-north"},
      {"Lise Meitner", "ke1 (credit 0): no answer"}};
  const std::string section = WithSpacesCollapsed(Section());
  for (const auto& [name, slip] : expected) {
    EXPECT_NE(section.find(name), std::string::npos) << name;
  }
  core::CsvReadOptions unguarded;
  unguarded.unguard_formulas = true;
  const std::vector<core::CsvRow> grades =
      core::ParseCsv(ReadFile(out / "grades.csv"), "grades.csv", unguarded);
  ASSERT_FALSE(grades.empty());
  const int student = core::CsvColumn(grades[0], "student");
  const int question = core::CsvColumn(grades[0], "question");
  const int credit = core::CsvColumn(grades[0], "credit"),
            slip = core::CsvColumn(grades[0], "slip");
  const int feedback = core::CsvColumn(grades[0], "feedback");
  const Json scores = Json::parse(ReadFile(out / "summary.json"))["scores"];
  ASSERT_EQ(scores.size(), 5u);
  const std::string html = ReadFile(out / "report.html");
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const std::string id = scores[i]["student"], name = scores[i]["name"];
    const double score = scores[i]["score"];
    // The page's row: the id, the name, the score, then what was short.
    const std::string at = "summary.json \xE2\x86\x92 scores[" + std::to_string(i) + "]";
    const std::string head = "<td title=\"" + at + ".student\">" + id + "</td><td title=\"" + at +
                             ".name\">" + name + "</td><td class=\"num\" title=\"" + at +
                             ".score\">";
    const std::size_t p = html.find(head);
    ASSERT_NE(p, std::string::npos) << id << " " << name;
    const std::string row = html.substr(p, html.find("</tr>", p) - p);
    char score_text[32];
    std::snprintf(score_text, sizeof score_text, "%g ", score);
    EXPECT_EQ(row.find(score_text), head.size()) << row;
    ASSERT_EQ(expected.count(name), 1u) << name;
    std::string short_of_full;
    double sum = 0.0;
    for (std::size_t r = 1; r < grades.size(); ++r) {
      if (grades[r].fields[student] != id) continue;
      const double c = std::stod(grades[r].fields[credit]);
      sum += c;
      if (c >= 1.0) continue;
      const std::string why = !grades[r].fields[slip].empty()             ? grades[r].fields[slip]
                              : grades[r].fields[feedback] == "no answer" ? "no answer"
                                                                          : "no slip named";
      char credit_text[32];
      std::snprintf(credit_text, sizeof credit_text, "%g", c);
      short_of_full += (short_of_full.empty() ? "" : "; ") + grades[r].fields[question] +
                       " (credit " + credit_text + "): " + why;
    }
    std::printf("the page: %s %s %g of %g, %s\n", id.c_str(), name.c_str(), score,
                scores[i]["points"].get<double>(), short_of_full.c_str());
    EXPECT_DOUBLE_EQ(sum, score) << id;  // every question is one point
    EXPECT_EQ(short_of_full, expected.at(name)) << id;
    EXPECT_NE(row.find(short_of_full.empty() ? ">-</td>" : short_of_full), std::string::npos)
        << row;
  }
}

TEST(FirstHour, TheLampRobotIdentified) {
  const Block block = BlockWith("crashlab identify");
  const fs::path out = RunBlock(block, "lamp") / "out" / "lamp-identify";
  const Json v = Json::parse(ReadFile(out / "identify.json"))["vehicles"].at(0);
  const std::string name = v["name"], best = v["best"];
  EXPECT_EQ(best, "love");  // lamp-robot-teacher.yaml's program
  const Json& ranking = v["ranking"];
  ASSERT_EQ(ranking[0]["controller"], best);
  // The next best that is a program (the general map, custom, is the test's
  // yardstick, not a program a class guesses).
  std::size_t next = 1;
  while (next < ranking.size() && ranking[next]["kind"] == "custom") ++next;
  ASSERT_LT(next, ranking.size());
  const std::string html = ReadFile(out / "report.html");
  EXPECT_NE(html.find("<h3>" + name + ": best " + best + "</h3>"), std::string::npos);
  std::string sentence = name;
  sentence[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(sentence[0])));
  const std::string answer = Paragraph(html, sentence + " runs ");
  std::printf("the page: %s\n", answer.c_str());
  const std::string next_name = ranking[next]["controller"];
  EXPECT_EQ(answer,
            sentence + " runs " + best + ": its track matches " + best + "'s prediction to " +
                Significant(1e3 * ranking[0]["rms_residual_m"].get<double>(), 2) +
                " mm (rms); the next best, " + next_name + ", misses it by " +
                Significant(1e3 * ranking[next]["rms_residual_m"].get<double>(), 2) + " mm.");
  const std::string quoted = Quoted(block.after);
  ASSERT_FALSE(quoted.empty()) << block.after;
  EXPECT_NE(answer.find(quoted), std::string::npos) << "the doc quotes: " << quoted;
}

}  // namespace
}  // namespace crashlab::e2e
