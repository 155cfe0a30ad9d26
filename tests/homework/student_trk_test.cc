// A student's own Tracker project of the bundled puck clip: Tracker's hand
// marks moved by 1-3 px each (seeded), written as the student's .trk, graded
// against datasets/homework/pucks.yaml's key (crashlab's reconstruction of
// the hand marks, within 3 sigma): full credit. The same marks with the
// calibration's centimetres taken for metres: no credit, and the units slip
// named. `ctest -R HomeworkTrk -V` prints the table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>

#include "core/random.h"
#include "pipeline/homework.h"
#include "tests/homework/homework_test_util.h"
#include "tests/video/video_test_util.h"

namespace crashlab::homework {
namespace {

using testing::ReadText;
using testing::WriteText;

// The project's marks, each moved 1-3 px in a seeded direction, and its
// length unit named `unit`.
std::string StudentTrk(const std::string& trk, std::uint64_t seed, const std::string& unit) {
  core::Rng rng(seed, core::RandomStream::kMonteCarlo);
  const std::regex mark(
      "(<property name=\"x\" type=\"double\">)([-0-9.Ee]+)(</property>\\s*<property name=\"y\" "
      "type=\"double\">)([-0-9.Ee]+)(</property>)");
  std::string out;
  auto last = trk.cbegin();
  for (std::sregex_iterator it(trk.begin(), trk.end(), mark), end; it != end; ++it) {
    const std::smatch& m = *it;
    const double r = 1.0 + 2.0 * rng.Uniform(), a = 2.0 * M_PI * rng.Uniform();
    char x[32], y[32];
    std::snprintf(x, sizeof x, "%.2f", std::stod(m[2]) + r * std::cos(a));
    std::snprintf(y, sizeof y, "%.2f", std::stod(m[4]) + r * std::sin(a));
    out.append(last, m[0].first);
    out += m[1].str() + x + m[3].str() + y + m[5].str();
    last = m[0].second;
  }
  out.append(last, trk.cend());
  const std::string version = "<property name=\"version\" type=\"string\">4.00</property>";
  const std::size_t at = out.find(version);
  if (at == std::string::npos) return "";
  out.insert(at + version.size(),
             "\n    <property name=\"length_unit\" type=\"string\">" + unit + "</property>");
  return out;
}

TEST(HomeworkTrk, StudentMarksOfThePuckClipAreGraded) {
  testing::ScratchDir dir("hw_trk");
  WriteText(dir / "roster.csv", "student\nana\nben\n");
  pipeline::HomeworkMake({"datasets/homework/pucks.yaml", dir / "roster.csv", dir / "made"}, {});
  const std::string trk = ReadText(video::testing::kPucksTrk);
  const std::string good = StudentTrk(trk, 17, "cm"), metres = StudentTrk(trk, 17, "m");
  ASSERT_NE(good, trk);
  ASSERT_FALSE(good.empty());
  WriteText(dir / "in/ana.trk", good);
  WriteText(dir / "in/ben.trk", metres);
  const pipeline::HomeworkCheckOutput out = pipeline::HomeworkCheck(
      {dir / "made/key.json", {dir / "in/ana.trk", dir / "in/ben.trk"}, dir / "graded"});
  EXPECT_EQ(out.bad_files, 0) << (out.errors.empty() ? "" : out.errors[0]);
  const auto grades = testing::ReadGrades(dir.path() / "graded/grades.csv");
  std::printf("%-4s %-12s %-22s %-22s %-12s %-6s %s\n", "id", "question", "answer", "key",
              "tolerance", "credit", "feedback");
  for (const char* q : {"v_blue", "v_red_after", "p_before"}) {
    for (const char* s : {"ana", "ben"}) {
      const auto& r = grades.at(std::string(s) + "/" + q);
      std::printf("%-4s %-12s %-22s %-22s %-12s %-6s %s\n", s, q,
                  r.at("answer").substr(0, 22).c_str(), r.at("key").substr(0, 22).c_str(),
                  r.at("tolerance").c_str(), r.at("credit").c_str(), r.at("feedback").c_str());
    }
    EXPECT_EQ(grades.at(std::string("ana/") + q).at("credit"), "1") << q;
    const auto& ben = grades.at(std::string("ben/") + q);
    EXPECT_EQ(ben.at("credit"), "0") << q;
    EXPECT_EQ(ben.at("slip"), "units") << q;
    EXPECT_NE(ben.at("feedback").find("units"), std::string::npos) << ben.at("feedback");
  }
}

}  // namespace
}  // namespace crashlab::homework
