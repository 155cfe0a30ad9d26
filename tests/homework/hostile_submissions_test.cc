// Fuzzed and hostile submissions to homework check: a zip whose entries
// climb out of the folder (zip slip), a billion-laughs .trk, a 1 GB (sparse)
// file, binary garbage, UTF-16 text, JSON nested without end, unknown
// students and questions. None may crash or stop the class: each is named in
// errors.csv, and the good students beside them get their full credit.
#include <gtest/gtest.h>
#include <zip.h>

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/random.h"
#include "homework/submissions.h"
#include "pipeline/homework.h"
#include "pipeline/homework_internal.h"
#include "tests/homework/homework_test_util.h"

namespace crashlab::homework {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::WriteText;

void WriteZip(const std::string& path,
              const std::vector<std::pair<std::string, std::string>>& entries) {
  int error = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
  ASSERT_NE(z, nullptr);
  for (const auto& [name, bytes] : entries) {
    zip_source_t* s = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
    ASSERT_NE(s, nullptr);
    ASSERT_GE(zip_file_add(z, name.c_str(), s, ZIP_FL_ENC_UTF_8 | ZIP_FL_OVERWRITE), 0) << name;
  }
  ASSERT_EQ(zip_close(z), 0);
}

std::string Garbage(std::size_t n, std::uint64_t seed) {
  core::Rng rng(seed, core::RandomStream::kMonteCarlo);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng.NextU64() & 0xff);
  return s;
}

std::string Utf16(const std::string& ascii) {
  std::string s = "\xff\xfe";
  for (char c : ascii) s += std::string{c, '\0'};
  return s;
}

std::string BillionLaughs() {
  std::string s = "<?xml version=\"1.0\"?>\n<!DOCTYPE lolz [\n  <!ENTITY lol \"lol\">\n";
  for (int i = 1; i <= 9; ++i) {
    s += "  <!ENTITY lol" + std::to_string(i) + " \"";
    for (int j = 0; j < 10; ++j)
      s += "&lol" + (i == 1 ? std::string() : std::to_string(i - 1)) + ";";
    s += "\">\n";
  }
  return s +
         "]>\n<object "
         "class=\"org.opensourcephysics.cabrillo.tracker.TrackerPanel\">&lol9;</object>\n";
}

TEST(HomeworkHostile, BadSubmissionsAreListedAndTheClassIsGraded) {
  testing::ScratchDir dir("hw_hostile");
  std::string roster = "student\n";
  for (int i = 0; i < 8; ++i) roster += "s" + std::to_string(i) + "\n";
  WriteText(dir / "roster.csv", roster);
  pipeline::HomeworkMake({"datasets/homework/momentum.yaml", dir / "roster.csv", dir / "made"}, {});
  const homework::Json key = homework::Json::parse(ReadText(dir / "made/key.json"));
  auto answers_of = [&](int i) {  // student i's right answers, as CSV
    std::string csv = "student,question,answer\n";
    for (const auto& [q, a] : key["students"][i]["answers"].items())
      csv += "s" + std::to_string(i) + "," + q + "," + a.get<std::string>() + "\n";
    return csv;
  };
  std::vector<std::string> files;
  auto add = [&](const std::string& name, const std::string& bytes) {
    WriteText(dir / ("in/" + name), bytes);
    files.push_back(dir / ("in/" + name));
  };
  add("s0.csv", answers_of(0));
  add("s1.csv", answers_of(1));
  WriteZip(dir / "in/class.zip", {{"good/s2.csv", answers_of(2)},
                                  {"../../escape.csv", answers_of(3)},
                                  {"/etc/absolute.csv", answers_of(4)},
                                  {"sub/../../up.csv", answers_of(5)},
                                  {"inner.zip", "PK\x03\x04"},
                                  {"s6.csv", answers_of(6)}});
  files.push_back(dir / "in/class.zip");
  add("laughs.trk", BillionLaughs());
  add("garbage.csv", Garbage(5000, 1));
  add("garbage.yaml", Garbage(5000, 2));
  add("garbage.zip", Garbage(5000, 3));
  add("utf16.csv", Utf16(answers_of(7)));
  add("deep.json", std::string(100000, '[') + std::string(100000, ']'));
  add("notes.docx", "a word processor's file");
  add("stranger.csv", "student,question,answer\nzz9,velocity,3 m/s\ns0,nosuch,1\n");
  {
    std::ofstream(dir / "in/huge.csv").put('s');
    fs::resize_file(dir / "in/huge.csv", std::uintmax_t{1} << 30);  // 1 GiB, sparse
    files.push_back(dir / "in/huge.csv");
  }
  files.push_back(dir / "in/missing.csv");
  const pipeline::HomeworkCheckOutput out =
      pipeline::HomeworkCheck({dir / "made/key.json", files, dir / "graded"});
  const std::string errors = ReadText(dir / "graded/errors.csv");
  std::printf("%s", errors.c_str());
  for (const char* named :
       {"\"../../escape.csv\"", "\"/etc/absolute.csv\"", "\"sub/../../up.csv\"", "inner.zip",
        "laughs.trk", "garbage.csv", "garbage.yaml", "garbage.zip", "utf16.csv", "deep.json",
        "notes.docx", "huge.csv", "missing.csv", "zz9", "nosuch"}) {
    EXPECT_NE(errors.find(named), std::string::npos) << named << " not in errors.csv";
  }
  EXPECT_NE(errors.find("laughs.trk,14,,malformed XML: unknown entity &lol9;"), std::string::npos)
      << "the entity is refused, not expanded";
  for (const fs::path& p : {dir.path().parent_path() / "escape.csv", dir.path() / "escape.csv",
                            dir.path() / "up.csv", fs::path("/etc/absolute.csv")}) {
    EXPECT_FALSE(fs::exists(p)) << p;
  }
  EXPECT_EQ(out.bad_files, 13);  // stranger.csv is read: its two rows are errors
  // The good students, from files and from the zip, are graded in full.
  const auto grades = testing::ReadGrades(dir.path() / "graded/grades.csv");
  for (const char* s : {"s0", "s1", "s2", "s6"}) {
    for (const char* q : {"velocity", "heading", "p_total", "ke1", "lost"})
      EXPECT_EQ(grades.at(std::string(s) + "/" + q).at("credit"), "1") << s << " " << q;
  }
  for (const char* s : {"s3", "s4", "s5", "s7"})
    EXPECT_EQ(grades.at(std::string(s) + "/velocity").at("feedback"), "no answer") << s;
}

TEST(HomeworkHostile, ZipEntryNamesThatLeaveTheFolderAreRefused) {
  using homework::SafeEntryName;
  EXPECT_TRUE(SafeEntryName("answers/s1.csv"));
  for (const char* bad : {"../x.csv", "a/../../x.csv", "/abs.csv", "a\\..\\x.csv", "c:x.csv", ""})
    EXPECT_FALSE(SafeEntryName(bad)) << bad;
  EXPECT_FALSE(SafeEntryName(std::string("a\0b", 3)));
}

TEST(HomeworkHostile, ABadKeyIsAnInputError) {
  testing::ScratchDir dir("hw_badkey");
  WriteText(dir / "key.json", "{\"homework\": 1}");
  EXPECT_THROW(pipeline::HomeworkCheck({dir / "key.json", {}, dir / "out"}), core::InputError);
  WriteText(dir / "key.json", Garbage(100, 4));
  EXPECT_THROW(pipeline::HomeworkCheck({dir / "key.json", {}, dir / "out"}), core::InputError);
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

}  // namespace
}  // namespace crashlab::homework
