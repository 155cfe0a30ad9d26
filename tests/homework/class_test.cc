// A class of 30 generated students of datasets/homework/momentum.yaml, each
// with one known, seeded case on one question: every slip type the grader
// names, correct answers just inside and just outside each tolerance and
// band, equivalent units, a wrong dimension, unreadable text and a blank.
// The slips' wrong values are computed here from the variant's given data
// (not from the key's slip list). `ctest -R HomeworkClass -V` prints the table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/units.h"
#include "pipeline/homework.h"
#include "tests/homework/homework_test_util.h"

namespace crashlab::homework {
namespace {

using homework::Json;
using testing::ReadText;
using testing::ScratchDir;
using testing::WriteText;

const char* kSpec = "datasets/homework/momentum.yaml";

std::string Roster(int n, bool reversed) {
  std::vector<std::string> ids;
  for (int i = 0; i < n; ++i) {
    char b[16];
    std::snprintf(b, sizeof b, "st%02d", i);
    ids.push_back(b);
  }
  if (reversed) std::reverse(ids.begin(), ids.end());
  std::string s = "student,name\n";
  for (const std::string& id : ids) s += id + ",Student " + id + "\n";
  return s;
}

std::string G(double v, int digits = 10) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

struct Physics {  // one variant, from its given values (datasets/homework/intersection.yaml)
  double m1, m2, v1, v2, h2_rad, speed, heading_deg, p, ke1, lost;
};

Physics Solve(const Json& variant) {
  Physics s;
  s.m1 = variant["car1.mass_kg"];
  s.m2 = variant["car2.mass_kg"];
  s.v1 = variant["car1.before.speed_mps"];
  s.v2 = variant["car2.before.speed_mps"];
  s.h2_rad = core::RadFromDeg(variant["car2.before.heading_deg"].get<double>());
  const double px = s.m2 * s.v2 * std::cos(s.h2_rad),
               py = s.m1 * s.v1 + s.m2 * s.v2 * std::sin(s.h2_rad);
  s.p = std::hypot(px, py);
  s.speed = s.p / (s.m1 + s.m2);
  s.heading_deg = core::DegFromRad(std::atan2(py, px));
  s.ke1 = 0.5 * s.m1 * s.v1 * s.v1;
  s.lost = s.ke1 + 0.5 * s.m2 * s.v2 * s.v2 - 0.5 * (s.m1 + s.m2) * s.speed * s.speed;
  return s;
}

struct Case {
  const char* question;
  const char* what;
  double credit;
  const char* slip;
  const char* feedback_has;
};

// Case i is student i's; every other question of theirs is answered right.
const Case kCases[30] = {
    {"velocity", "all correct", 1.0, "", "correct"},
    {"velocity", "speed in cm/s written as m/s", 0.0, "units", "units"},
    {"velocity", "heading from north (90 - h)", 0.0, "from-north", "from north"},
    {"velocity", "heading reversed (h + 180)", 0.0, "sign", "reversed"},
    {"heading", "from north (90 - h)", 0.0, "from-north", "from north"},
    {"heading", "clockwise (-h)", 0.0, "sign", "clockwise"},
    {"heading", "radians, no unit", 0.0, "deg-rad", "radians"},
    {"heading", "radians with 'rad'", 1.0, "", "correct"},
    {"p_total", "car1's momentum only", 0.0, "one-body", "car1"},
    {"p_total", "car2's momentum only", 0.0, "one-body", "car2"},
    {"p_total", "magnitudes added", 0.0, "magnitudes-added", "vectors"},
    {"ke1", "1/2 m v (not squared)", 0.0, "v-not-squared", "not squared"},
    {"ke1", "m v^2 (the 1/2 left out)", 0.0, "half", "1/2"},
    {"lost", "sign", 0.0, "sign", "sign"},
    {"lost", "1/2 m v throughout", 0.0, "v-not-squared", "not squared"},
    {"velocity", "speed 1.0199 x key (rtol 2 %)", 1.0, "", "correct"},
    {"velocity", "speed 1.0201 x key", 0.5, "", "partly"},
    {"velocity", "speed 1.06 x key (past the band)", 0.0, "", "off by"},
    {"heading", "key + 1.49 deg (atol 1.5)", 1.0, "", "correct"},
    {"heading", "key + 1.51 deg", 0.5, "", "partly"},
    {"heading", "key + 4.6 deg (band 4.5)", 0.0, "", "off by"},
    {"ke1", "key + 0.98 of half a unit in the 3rd figure", 1.0, "", "correct"},
    {"ke1", "key + 1.02 of it", 0.0, "", "off by"},
    {"lost", "0.9701 x key (rtol 3 %)", 1.0, "", "correct"},
    {"lost", "0.9699 x key", 0.5, "", "partly"},
    {"p_total", "in N s", 1.0, "", "correct"},
    {"velocity", "in cm/s, correctly", 1.0, "", "correct"},
    {"velocity", "a length unit (m)", 0.0, "units", "units"},
    {"lost", "a word", 0.0, "", "could not read"},
    {"lost", "left blank", 0.0, "", "no answer"},
};

std::string Right(const std::string& q, const Physics& s) {
  if (q == "velocity") return G(s.speed) + " m/s at " + G(s.heading_deg) + " deg";
  if (q == "heading") return G(s.heading_deg) + " deg";
  if (q == "p_total") return G(s.p) + " kg m/s";
  if (q == "ke1") return G(s.ke1) + " J";
  return G(s.lost) + " J";
}

std::string Slipped(int i, const Physics& s) {
  const double h = s.heading_deg, tol3 = 0.5 * std::pow(10.0, std::floor(std::log10(s.ke1)) - 2);
  const double lin = 0.5 * s.m1 * s.v1 + 0.5 * s.m2 * s.v2 - 0.5 * (s.m1 + s.m2) * s.speed;
  switch (i) {
    case 1:
      return G(100 * s.speed) + " m/s at " + G(h) + " deg";
    case 2:
      return G(s.speed) + " m/s at " + G(90 - h) + " deg";
    case 3:
      return G(s.speed) + " m/s at " + G(h + 180) + " deg";
    case 4:
      return G(90 - h);
    case 5:
      return G(-h) + " deg";
    case 6:
      return G(core::RadFromDeg(h));
    case 7:
      return G(core::RadFromDeg(h)) + " rad";
    case 8:
      return G(s.m1 * s.v1);
    case 9:
      return G(s.m2 * s.v2) + " kg m/s";
    case 10:
      return G(s.m1 * s.v1 + s.m2 * s.v2);
    case 11:
      return G(0.5 * s.m1 * s.v1) + " J";
    case 12:
      return G(s.m1 * s.v1 * s.v1);
    case 13:
      return G(-s.lost) + " J";
    case 14:
      return G(lin) + " J";
    case 15:
      return G(1.0199 * s.speed) + " m/s at " + G(h) + " deg";
    case 16:
      return G(1.0201 * s.speed) + " m/s at " + G(h) + " deg";
    case 17:
      return G(1.06 * s.speed) + " m/s at " + G(h) + " deg";
    case 18:
      return G(h + 1.49);
    case 19:
      return G(h + 1.51);
    case 20:
      return G(h + 4.6);
    case 21:
      return G(s.ke1 + 0.98 * tol3);
    case 22:
      return G(s.ke1 + 1.02 * tol3);
    case 23:
      return G(0.9701 * s.lost);
    case 24:
      return G(0.9699 * s.lost);
    case 25:
      return G(s.p) + " N s";
    case 26:
      return G(100 * s.speed) + " cm/s at " + G(h) + " deg";
    case 27:
      return G(s.speed) + " m at " + G(h) + " deg";
    case 28:
      return "quite a lot";
    case 29:
      return "";
    default:
      return Right("velocity", s);
  }
}

bool SameTree(const std::filesystem::path& a, const std::filesystem::path& b, std::string* diff) {
  std::vector<std::string> fa, fb;
  for (const auto& e : std::filesystem::recursive_directory_iterator(a))
    if (e.is_regular_file()) fa.push_back(std::filesystem::relative(e.path(), a).string());
  for (const auto& e : std::filesystem::recursive_directory_iterator(b))
    if (e.is_regular_file()) fb.push_back(std::filesystem::relative(e.path(), b).string());
  std::sort(fa.begin(), fa.end());
  std::sort(fb.begin(), fb.end());
  if (fa != fb) return *diff = "different files", false;
  for (const std::string& f : fa) {
    if (ReadText(a / f) != ReadText(b / f)) return *diff = f, false;
  }
  return true;
}

TEST(HomeworkClass, ThirtySeededStudentsAreGradedAsExpected) {
  ScratchDir dir("hw_class");
  WriteText(dir / "roster.csv", Roster(30, false));
  pipeline::HomeworkMake({kSpec, dir / "roster.csv", dir / "made"}, {});
  const Json key = Json::parse(ReadText(dir / "made/key.json"));
  ASSERT_EQ(key["students"].size(), 30u);
  std::vector<std::string> files;
  std::vector<Physics> physics;
  for (int i = 0; i < 30; ++i) {
    const Json& st = key["students"][i];
    const std::string id = st["student"];
    const Physics s = Solve(st["variant"]);
    physics.push_back(s);
    // The key is the physics worked here.
    ASSERT_NEAR(st["key"]["velocity"]["truth"]["value"].get<double>(), s.speed, 1e-9 * s.speed);
    std::string csv = "student,question,answer\n";
    for (const char* q : {"velocity", "heading", "p_total", "ke1", "lost"}) {
      const std::string a = q == std::string(kCases[i].question) ? Slipped(i, s) : Right(q, s);
      csv += id + "," + q + "," + core::CsvField(a) + "\n";
    }
    files.push_back(dir / ("answers/" + id + ".csv"));
    WriteText(files.back(), csv);
  }
  const pipeline::HomeworkCheckOutput out =
      pipeline::HomeworkCheck({dir / "made/key.json", files, dir / "graded"});
  EXPECT_EQ(out.bad_files, 0);
  const auto grades = testing::ReadGrades(dir.path() / "graded/grades.csv");
  ASSERT_EQ(grades.size(), 150u);
  std::printf("%-4s %-9s %-44s %-6s %-16s %s\n", "id", "question", "case", "credit", "slip",
              "feedback");
  for (int i = 0; i < 30; ++i) {
    const std::string id = key["students"][i]["student"];
    for (const char* q : {"velocity", "heading", "p_total", "ke1", "lost"}) {
      const auto& r = grades.at(id + "/" + q);
      const bool is_case = q == std::string(kCases[i].question);
      const double credit = std::stod(r.at("credit"));
      if (!is_case) {
        EXPECT_EQ(credit, 1.0) << id << " " << q << ": " << r.at("answer") << " / "
                               << r.at("feedback");
        continue;
      }
      std::printf("%-4s %-9s %-44s %-6s %-16s %s\n", id.c_str(), q, kCases[i].what,
                  r.at("credit").c_str(), r.at("slip").c_str(), r.at("feedback").c_str());
      EXPECT_EQ(credit, kCases[i].credit)
          << id << " " << kCases[i].what << ": " << r.at("feedback");
      EXPECT_EQ(r.at("slip"), kCases[i].slip)
          << id << " " << kCases[i].what << ": " << r.at("feedback");
      EXPECT_NE(r.at("feedback").find(kCases[i].feedback_has), std::string::npos)
          << id << " " << kCases[i].what << ": " << r.at("feedback");
    }
  }
  // The summary counts the slips per question.
  const Json summary = Json::parse(ReadText(dir / "graded/summary.json"));
  EXPECT_EQ(summary["students"], 30);
  int slips = 0;
  for (const Json& q : summary["questions"])
    for (const Json& s : q["slips"]) slips += s["count"].get<int>();
  int expected = 0;
  for (const Case& c : kCases) expected += std::string(c.slip).empty() ? 0 : 1;
  EXPECT_EQ(slips, expected);
  // The gradebook: Canvas's columns, a points row, one row per student.
  const std::string book = ReadText(dir / "graded/gradebook.csv");
  EXPECT_EQ(
      book.rfind(
          "Student,ID,SIS User ID,SIS Login ID,Section,intersection (5)\nPoints Possible,,,,,5\n",
          0),
      0u);
  EXPECT_NE(book.find("Student st00,,st00,,,5\n"), std::string::npos);
  // A feedback file per student to hand back: their score, and each question
  // with their answer, the key, the credit and the feedback (the slip named).
  for (int i = 0; i < 30; ++i) {
    const std::string id = key["students"][i]["student"];
    const std::string md = ReadText(dir / ("graded/feedback/" + id + ".md"));
    const Json& score = summary["scores"][i];
    ASSERT_EQ(score["student"], id);
    char line[80];
    std::snprintf(line, sizeof line, "Score: %.4g of 5 points.", score["score"].get<double>());
    EXPECT_NE(md.find(line), std::string::npos) << id << "\n" << md;
    for (const char* q : {"velocity", "heading", "p_total", "ke1", "lost"}) {
      const auto& r = grades.at(id + "/" + q);
      const std::string answer = r.at("answer").empty() ? "-" : r.at("answer");  // left blank
      EXPECT_NE(md.find("| " + std::string(q) + " | " + answer + " | " + r.at("key") + " | "),
                std::string::npos)
          << id << " " << q << "\n"
          << md;
      EXPECT_NE(md.find(r.at("feedback")), std::string::npos) << id << " " << q;
    }
  }
}

TEST(HomeworkClass, KeyIsFullCreditAndPacksAreDeterministic) {
  ScratchDir dir("hw_determinism");
  WriteText(dir / "roster.csv", Roster(30, false));
  WriteText(dir / "reversed.csv", Roster(30, true));
  pipeline::HomeworkMake({kSpec, dir / "roster.csv", dir / "a"}, {});
  pipeline::HomeworkMake({kSpec, dir / "roster.csv", dir / "b"}, {});
  pipeline::HomeworkMake({kSpec, dir / "reversed.csv", dir / "c"}, {});
  std::string diff;
  EXPECT_TRUE(SameTree(dir.path() / "a", dir.path() / "b", &diff)) << diff;
  // A student's variant does not depend on where the roster lists them.
  EXPECT_TRUE(SameTree(dir.path() / "a/packs", dir.path() / "c/packs", &diff)) << diff;
  // Different students get different variants.
  EXPECT_NE(ReadText(dir / "a/packs/st00/given.json"), ReadText(dir / "a/packs/st01/given.json"));
  for (const char* key_as_answers : {"a/key.json", "a/key.csv"}) {
    const pipeline::HomeworkCheckOutput o =
        pipeline::HomeworkCheck({dir / "a/key.json", {dir / key_as_answers}, dir / "checked"});
    EXPECT_EQ(o.mean_score, o.total_points) << key_as_answers;
    EXPECT_EQ(o.bad_files, 0);
  }
}

}  // namespace
}  // namespace crashlab::homework
