// Start-up: `crashlab` (no video stack) against `crashlab-video` (every
// command, OpenCV and FFmpeg loaded: what crashlab was as one executable),
// each run as a whole process, for --help and for `simulate` on the bundled
// T-bone. Prints the wall times, the simulation's real-time factor (4 s of
// scenario) and the ratios.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_util.h"

namespace {

std::string g_dir;  // where crashlab and crashlab-video are
std::string g_out;  // simulate's --out

// Runs `exe args...` to completion with its output discarded.
void Run(const std::string& exe, const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) {
      _exit(126);
    }
    std::vector<char*> argv{const_cast<char*>(exe.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) std::abort();
}

void BM_Help(benchmark::State& state, const char* exe) {
  for (auto _ : state) Run(g_dir + "/" + exe, {"--help"});
  state.counters["seconds"] =
      benchmark::Counter(static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Simulate(benchmark::State& state, const char* exe) {
  for (auto _ : state) {
    Run(g_dir + "/" + exe, {"simulate", "datasets/scenarios/t-bone.yaml", "-q", "--out", g_out});
  }
  state.counters["seconds"] =
      benchmark::Counter(static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK_CAPTURE(BM_Help, crashlab, "crashlab")->Repetitions(5)->UseRealTime();
BENCHMARK_CAPTURE(BM_Help, video, "crashlab-video")->Repetitions(5)->UseRealTime();
BENCHMARK_CAPTURE(BM_Simulate, crashlab, "crashlab")->Repetitions(5)->UseRealTime();
BENCHMARK_CAPTURE(BM_Simulate, video, "crashlab-video")->Repetitions(5)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  g_dir = std::filesystem::canonical("/proc/self/exe").parent_path().parent_path().string();
  g_out = (std::filesystem::temp_directory_path() /
           ("crashlab_startup_bench_" + std::to_string(getpid())))
              .string();
  std::vector<char*> storage;
  crashlab::bench::InitializeInterleaved(argc, argv, storage);
  crashlab::bench::MedianReporter reporter("seconds");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::filesystem::remove_all(g_out);
  const double help = reporter.Median("BM_Help/crashlab");
  const double help_video = reporter.Median("BM_Help/video");
  const double sim = reporter.Median("BM_Simulate/crashlab");
  const double sim_video = reporter.Median("BM_Simulate/video");
  if (help > 0 && sim > 0) {
    std::printf(
        "\n--help: crashlab %.3f s, crashlab-video (the whole stack) %.3f s: %.0fx faster\n", help,
        help_video, help_video / help);
    std::printf(
        "simulate t-bone (4 s), whole process: crashlab %.3f s (%.0fx real time), crashlab-video "
        "%.3f s (%.0fx real time): %.1fx faster\n",
        sim, 4.0 / sim, sim_video, 4.0 / sim_video, sim_video / sim);
  }
  return 0;
}
