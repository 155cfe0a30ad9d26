// crashlab batch on 1 job against the same batch on 2, whole processes,
// interleaved (1, 2, 1, 2, ...: drift in a shared machine's load hits both
// alike), each run from scratch (--redo into a fresh folder). Prints every
// run's wall time, the medians, the ratio, and whether the two outputs are
// the same bytes. Run from the project root:
//
//   build/bench/batch_bench [--reps N] [--jobs J] INPUT [crashlab batch flags...]
//
// INPUT defaults to datasets/real/clips.csv (four real clips, a second or
// two); a folder of rendered crashes (docs/cluster.md) shows the pool better.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Runs `exe args...` with its output discarded; the wall time [s], or -1
// when it fails.
double Run(const std::string& exe, const std::vector<std::string>& args) {
  std::fflush(stdout);  // else the child's freopen writes our buffer again
  const auto start = std::chrono::steady_clock::now();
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
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::map<std::string, std::string> Tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    files[fs::relative(e.path(), dir).string()] = s.str();
  }
  return files;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 3, jobs = 2;
  std::vector<std::string> rest;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--reps" && i + 1 < argc) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--jobs" && i + 1 < argc) {
      jobs = std::max(2, std::atoi(argv[++i]));
    } else {
      rest.push_back(a);
    }
  }
  if (rest.empty()) rest.push_back("datasets/real/clips.csv");
  const std::string exe =
      (fs::canonical("/proc/self/exe").parent_path().parent_path() / "crashlab").string();
  const fs::path tmp =
      fs::temp_directory_path() / ("crashlab_batch_bench_" + std::to_string(getpid()));
  std::vector<double> one, many;
  std::string flags;
  for (const std::string& r : rest) flags += " " + r;
  std::printf("crashlab batch%s: %d repetitions, --jobs 1 and --jobs %d interleaved\n",
              flags.c_str(), reps, jobs);
  for (int r = 0; r < reps; ++r) {
    for (const int j : {1, jobs}) {
      const fs::path out = tmp / ("j" + std::to_string(j));
      fs::remove_all(out);
      std::vector<std::string> args = {"batch"};
      args.insert(args.end(), rest.begin(), rest.end());
      args.insert(args.end(), {"--jobs", std::to_string(j), "--quiet", "--out", out.string()});
      const double s = Run(exe, args);
      if (s < 0) {
        std::fprintf(stderr, "batch_bench: crashlab batch failed (--jobs %d)\n", j);
        return 1;
      }
      (j == 1 ? one : many).push_back(s);
      std::printf("  run %d, --jobs %d: %.2f s\n", r + 1, j, s);
      std::fflush(stdout);
    }
  }
  const bool same = Tree(tmp / "j1") == Tree(tmp / ("j" + std::to_string(jobs)));
  fs::remove_all(tmp);
  const double m1 = Median(one), mj = Median(many);
  std::printf(
      "median: --jobs 1 %.2f s, --jobs %d %.2f s: %.2fx faster on %d jobs (%u cores "
      "here); outputs %s\n",
      m1, jobs, mj, m1 / mj, jobs, std::thread::hardware_concurrency(),
      same ? "byte-identical" : "DIFFER");
  return same ? 0 : 1;
}
