// The executable as a user meets it: it starts without the video stack, runs
// from any folder, and an interrupt leaves nothing behind.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "e2e_util.h"

namespace crashlab::e2e {
namespace {

namespace fs = std::filesystem;

// Output of a shell command (stdout and stderr).
std::string Shell(const std::string& command) {
  std::string out;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  pclose(pipe);
  return out;
}

TEST(Startup, CrashlabLoadsNeitherCeresNorVideo) {
  const std::string bin = std::getenv("CRASHLAB_BIN");
  const std::string libs = Shell("ldd " + bin);
  ASSERT_NE(libs.find("libc.so"), std::string::npos) << libs;
  // Debian links Ceres statically; its solvers' libraries show it.
  EXPECT_EQ(libs.find("libcholmod"), std::string::npos) << libs;
  EXPECT_EQ(libs.find("opencv"), std::string::npos) << libs;
  EXPECT_EQ(libs.find("libavcodec"), std::string::npos) << libs;
  const std::string fit = Shell("ldd " + bin + "-fit");
  ASSERT_NE(fit.find("libcholmod"), std::string::npos) << fit;
  EXPECT_EQ(fit.find("opencv"), std::string::npos) << fit;
}

TEST(Startup, FitAndMomentumRunInTheFitExecutable) {
  const RunResult help = RunCrashlab("fit --help");
  EXPECT_EQ(help.exit_code, 0) << help.output;
  EXPECT_NE(help.output.find("Usage: crashlab fit"), std::string::npos) << help.output;
}

TEST(Startup, VideoCommandsRunInTheVideoExecutable) {
  const RunResult help = RunCrashlab("render --help");
  EXPECT_EQ(help.exit_code, 0) << help.output;
  EXPECT_NE(help.output.find("Usage: crashlab render"), std::string::npos) << help.output;
  const RunResult all = RunCrashlab("--help");
  for (const char* command : {"simulate", "render", "calibrate", "markers", "track", "momentum",
                              "fit", "reconstruct", "demo"}) {
    EXPECT_NE(all.output.find(std::string("  ") + command + " "), std::string::npos) << command;
  }
}

TEST(Startup, TheDemoRunsFromAnyFolder) {
  const fs::path dir = TempDir("demo_elsewhere");
  const std::string bin = std::getenv("CRASHLAB_BIN");
  const RunResult r = RunCrashlab("demo --skip-simulation-fit --out " + (dir / "demo").string());
  // RunCrashlab runs in the project root; run it from the temp folder too.
  const std::string elsewhere =
      Shell("cd " + dir.string() + " && " + bin + " demo --skip-simulation-fit --out here");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(elsewhere.find("restitution"), std::string::npos) << elsewhere;
  EXPECT_TRUE(fs::exists(dir / "here" / "reconstruction.json")) << elsewhere;
  EXPECT_EQ(ReadFile(dir / "here" / "reconstruction.json"),
            ReadFile(dir / "demo" / "reconstruction.json"))
      << "the compiled-in scenario is the bundled file";
}

TEST(Interrupts, SigintDuringARenderLeavesNothingBehind) {
  const fs::path dir = TempDir("sigint");
  const std::string bin = std::getenv("CRASHLAB_BIN");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::execl(bin.c_str(), bin.c_str(), "render", "datasets/scenarios/t-bone.yaml", "--out",
            (dir / "out").c_str(), nullptr);
    ::_exit(127);
  }
  // Signal once the render is staging its files (crashlab has started, and
  // handed the command to crashlab-video, which has started too).
  auto staging = [&] {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().filename().string().rfind(".out.staging.", 0) == 0) return true;
    }
    return false;
  };
  for (int i = 0; i < 600 && !staging(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "died on the signal instead of cleaning up";
  if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the render finished before the signal";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(fs::exists(dir / "out"));
  for (const auto& e : fs::directory_iterator(dir)) ADD_FAILURE() << "left " << e.path();
}

}  // namespace
}  // namespace crashlab::e2e
