// Staged outputs and safe input reading: what a failed run leaves (nothing),
// what a committed one leaves (all of it), and what is never replaced.
#include "core/output_dir.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "core/yaml_reader.h"

namespace crashlab::core {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("crashlab_output_dir_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int Entries(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(OutputDir, NothingAppearsUntilCommitAndAllAppearsThen) {
  const fs::path dir = FreshDir("commit");
  {
    OutputDir out(dir / "a" / "b");
    out.Write("one.txt", "1");
    out.Write("sub/two.txt", "2");
    EXPECT_FALSE(fs::exists(dir / "a")) << "nothing is made before the commit";
    out.Commit();
  }
  EXPECT_EQ(Read(dir / "a" / "b" / "one.txt"), "1");
  EXPECT_EQ(Read(dir / "a" / "b" / "sub" / "two.txt"), "2");
  EXPECT_EQ(Entries(dir), 1) << "no staging folder is left";
}

TEST(OutputDir, AFailedRunLeavesThePreviousOutputAndNoStaging) {
  const fs::path dir = FreshDir("failed");
  fs::create_directories(dir / "out");
  std::ofstream(dir / "out" / "result.json") << "previous";
  try {
    OutputDir out(dir / "out");
    out.Write("result.json", "half");
    throw InputError("x", 0, "", "a later stage fails");
  } catch (const InputError&) {
  }
  EXPECT_EQ(Read(dir / "out" / "result.json"), "previous");
  EXPECT_EQ(Entries(dir), 1);
  EXPECT_EQ(Entries(dir / "out"), 1);
}

TEST(OutputDir, CommitReplacesFilesAndRemovesNamedStaleOnes) {
  const fs::path dir = FreshDir("stale");
  fs::create_directories(dir / "out");
  std::ofstream(dir / "out" / "a.json") << "old";
  std::ofstream(dir / "out" / "stale.json") << "old";
  std::ofstream(dir / "out" / "user.txt") << "mine";
  OutputDir out(dir / "out");
  out.Write("a.json", "new");
  const std::vector<std::string> removed = out.Commit({"stale.json", "a.json"});
  EXPECT_EQ(removed, std::vector<std::string>{"stale.json"});
  EXPECT_EQ(Read(dir / "out" / "a.json"), "new");
  EXPECT_FALSE(fs::exists(dir / "out" / "stale.json"));
  EXPECT_EQ(Read(dir / "out" / "user.txt"), "mine") << "unnamed files are left alone";
}

TEST(OutputDir, NeverReplacesAFileOrADevice) {
  const fs::path dir = FreshDir("never");
  std::ofstream(dir / "file") << "keep";
  EXPECT_THROW(OutputDir(dir / "file"), InputError);
  EXPECT_THROW(OutputDir(""), InputError);
  EXPECT_THROW(OutputDir("/dev/null"), InputError);
  EXPECT_THROW(OutputDir(dir / "file" / "under"), InputError);
  EXPECT_EQ(Read(dir / "file"), "keep");
  EXPECT_THROW(WriteOutputFile("/dev/full", "x"), InputError);
  EXPECT_THROW(WriteOutputFile(dir, "x"), InputError);
  EXPECT_THROW(WriteOutputFile("", "x"), InputError);
  WriteOutputFile(dir / "new" / "camera.yaml", "cam");
  EXPECT_EQ(Read(dir / "new" / "camera.yaml"), "cam");
  EXPECT_EQ(Entries(dir), 2);
}

TEST(OutputDir, AFolderOfOutputsReplacesThePreviousRunsWhole) {
  const fs::path dir = FreshDir("subfolder");
  fs::create_directories(dir / "out" / "render");
  std::ofstream(dir / "out" / "render" / "old.mp4") << "old";
  OutputDir out(dir / "out");
  out.Write("render/new.mp4", "new");
  out.Commit();
  EXPECT_FALSE(fs::exists(dir / "out" / "render" / "old.mp4"));
  EXPECT_EQ(Read(dir / "out" / "render" / "new.mp4"), "new");
}

TEST(InputFile, RefusesDirectoriesMissingFilesAndEndlessDevices) {
  const fs::path dir = FreshDir("input");
  EXPECT_THROW(ReadInputFile(dir.string(), "scenario file"), InputError);
  EXPECT_THROW(ReadInputFile((dir / "none").string(), "scenario file"), InputError);
  EXPECT_THROW(ReadInputFile("", "scenario file"), InputError);
  try {
    ReadInputFile("/dev/zero", "scenario file", 1 << 20);
    ADD_FAILURE() << "/dev/zero read whole";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/dev/zero");
    EXPECT_NE(e.message().find("a device"), std::string::npos) << e.what();
  }
}

TEST(InputFile, RefusesAFifoWithoutOpeningIt) {
  const fs::path dir = FreshDir("fifo");
  const std::string fifo = (dir / "s.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // No writer: an open would block forever.
  try {
    ReadInputFile(fifo, "scenario file");
    ADD_FAILURE() << "a FIFO read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), fifo);
    EXPECT_NE(e.message().find("FIFO"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RequireRegularFile(fifo, "clip"), InputError);
  EXPECT_THROW(RequireRegularFile("/dev/null", "clip"), InputError);
}

TEST(SafeFileName, KeepsNamesInsideTheFolder) {
  EXPECT_EQ(SafeFileName("red"), "red");
  EXPECT_EQ(SafeFileName("/../../escaped"), "_.._.._escaped");
  EXPECT_EQ(SafeFileName("x/../../../escaped2"), "x_.._.._.._escaped2");
  EXPECT_EQ(SafeFileName(".."), "_.");
  EXPECT_EQ(SafeFileName(""), "_");
  EXPECT_EQ(SafeFileName(std::string("a\0b\x1b", 4)), "a_b_");
  EXPECT_EQ(SafeFileName(std::string(300, 'a')).size(), 64u);
  for (const char* name : {"/../../escaped", "..", "a/b", "\xc3\xa9"}) {
    const std::string safe = SafeFileName(name);
    EXPECT_EQ(safe.find('/'), std::string::npos);
    EXPECT_NE(safe[0], '.');
  }
}

TEST(InputFile, StripsAByteOrderMark) {
  const fs::path dir = FreshDir("bom");
  std::ofstream(dir / "t.csv", std::ios::binary) << "\xEF\xBB\xBFt_s,x\n";
  EXPECT_EQ(ReadInputFile((dir / "t.csv").string(), "tracks file"), "t_s,x\n");
}

TEST(Yaml, RejectsDuplicateKeysSecondDocumentsAndAliasBombs) {
  EXPECT_THROW(ParseYaml("a: 1\na: 2\n", "f.yaml"), InputError);
  EXPECT_THROW(ParseYaml("b: {x: 1, x: 2}\n", "f.yaml"), InputError);
  EXPECT_THROW(ParseYaml("a: 1\n---\na: 2\n", "f.yaml"), InputError);
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  std::string prev = "a";
  for (const char* level : {"b", "c", "d", "e", "f", "g", "h"}) {
    bomb += std::string(level) + ": &" + level + " [";
    for (int i = 0; i < 10; ++i) bomb += (i ? ", *" : "*") + prev;
    bomb += "]\n";
    prev = level;
  }
  try {
    ParseYaml(bomb, "bomb.yaml");
    ADD_FAILURE() << "an alias bomb was walked whole";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("million"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(ParseYaml("a: 1\nb: [1, 2]\n", "f.yaml"));
}

TEST(InputFile, TextIsUtf8WithoutControlCharacters) {
  EXPECT_EQ(FirstLineNotText("a: 1\nb: \xC3\xA9t\xC3\xA9\n\tc\r\n"), 0);
  EXPECT_EQ(FirstLineNotText("a\nb\n\x01"), 3);
  EXPECT_EQ(FirstLineNotText(std::string("a\0,", 3)), 1);
  EXPECT_EQ(FirstLineNotText("\xCD\x62"), 1);      // a lead byte without its continuation
  EXPECT_EQ(FirstLineNotText("\xC0\xAF"), 1);      // overlong
  EXPECT_EQ(FirstLineNotText("\xED\xA0\x80"), 1);  // a surrogate
  EXPECT_EQ(FirstLineNotText("\xF0\x9F\x9A\x97 car"), 0);
}

TEST(Yaml, RefusesWhatHangsTheParser) {
  // yaml-cpp 0.7 never returns on these (found by fuzz/scenario_fuzzer).
  for (const std::string& text : {std::string(" ,"), std::string("[a] ,"), std::string("\"a\"\n,"),
                                  std::string("\0,", 2), std::string("a: 1\n...\n,")}) {
    EXPECT_THROW(ParseYaml(text, "f.yaml"), InputError) << text;
  }
  // Bare carriage returns (fuzz/camera_fuzzer) are refused; CRLF line ends are fine.
  EXPECT_THROW(ParseYaml("a: 1\rb: 2\n", "f.yaml"), InputError);
  EXPECT_EQ(ParseYaml("a: 1\r\nb: 2\r\n", "f.yaml")["b"].as<int>(), 2);
}

TEST(Check, AFailedInvariantThrowsAnInternalErrorNotAnAbort) {
  EXPECT_THROW(CRASHLAB_CHECK(1 + 1 == 3, "arithmetic"), InternalError);
}

}  // namespace
}  // namespace crashlab::core
