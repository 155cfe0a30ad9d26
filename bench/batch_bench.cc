// crashlab batch on 1 core against the same batch on J cores (2 by
// default), whole processes, interleaved (1, J, 1, J, ...: drift in a shared
// machine's load hits both alike), each run from scratch (--redo into a fresh
// folder). Like with like: the baseline is `--jobs 1` pinned to one core
// (sched_setaffinity, as `taskset -c 0` does), so that no thread of it (the
// decoder's, OpenCV's) runs on a second one; the other is `--jobs J` on the
// first J cores. Prints every run's wall time, CPU time, how busy its cores
// were and the load average before it; the medians, the ratio, and whether
// every run wrote the same bytes. Run from the project root:
//
//   build/bench/batch_bench [--reps N] [--jobs J] INPUT [crashlab batch flags...]
//
// INPUT defaults to datasets/real/clips.csv (four real clips, a second or
// two); a folder of rendered crashes (docs/cluster.md) shows the pool better.
#include <sched.h>
#include <sys/resource.h>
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

struct RunTime {
  double wall_s = -1.0;  // -1: the run failed
  double cpu_s = 0.0;    // user + system, every thread
};

// Runs `exe args...` on the first `cores` cores with its output discarded.
RunTime Run(const std::string& exe, const std::vector<std::string>& args, int cores) {
  std::fflush(stdout);  // else the child's freopen writes our buffer again
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c = 0; c < cores; ++c) CPU_SET(c, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) _exit(125);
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
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  RunTime t;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return t;
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  auto seconds = [](const timeval& v) { return v.tv_sec + 1e-6 * v.tv_usec; };
  t.cpu_s = seconds(usage.ru_utime) + seconds(usage.ru_stime);
  return t;
}

// The 1-minute load average, as /proc/loadavg has it.
std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one.empty() ? "?" : one;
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
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  if (jobs > cores) {
    std::fprintf(stderr, "batch_bench: --jobs %d, but this machine has %d core(s)\n", jobs, cores);
    return 2;
  }
  const std::string exe =
      (fs::canonical("/proc/self/exe").parent_path().parent_path() / "crashlab").string();
  const fs::path tmp =
      fs::temp_directory_path() / ("crashlab_batch_bench_" + std::to_string(getpid()));
  std::vector<double> one, many;
  std::string flags;
  for (const std::string& r : rest) flags += " " + r;
  std::printf(
      "crashlab batch%s: %d repetitions, --jobs 1 on 1 core and --jobs %d on %d cores, "
      "interleaved (%d cores here)\n",
      flags.c_str(), reps, jobs, jobs, cores);
  std::map<std::string, std::string> first;
  bool same = true;
  for (int r = 0; r < reps; ++r) {
    for (const int j : {1, jobs}) {
      const fs::path out = tmp / ("r" + std::to_string(r) + "j" + std::to_string(j));
      std::vector<std::string> args = {"batch"};
      args.insert(args.end(), rest.begin(), rest.end());
      args.insert(args.end(), {"--jobs", std::to_string(j), "--quiet", "--out", out.string()});
      const std::string load = LoadAverage();
      const RunTime t = Run(exe, args, j);
      if (t.wall_s < 0) {
        std::fprintf(stderr, "batch_bench: crashlab batch failed (--jobs %d)\n", j);
        return 1;
      }
      (j == 1 ? one : many).push_back(t.wall_s);
      std::printf(
          "  run %d, --jobs %d on %d core(s): %6.2f s wall, %6.2f s CPU, cores %3.0f %% busy "
          "(load average before: %s)\n",
          r + 1, j, j, t.wall_s, t.cpu_s, 100.0 * t.cpu_s / (t.wall_s * j), load.c_str());
      std::fflush(stdout);
      const std::map<std::string, std::string> tree = Tree(out);
      if (first.empty()) {
        first = tree;
      } else {
        same = same && tree == first;
      }
      fs::remove_all(out);
    }
  }
  fs::remove_all(tmp);
  const double m1 = Median(one), mj = Median(many);
  std::printf(
      "median: 1 core %.2f s, %d cores %.2f s: %.2fx faster on %d cores; outputs of all %d runs "
      "%s\n",
      m1, jobs, mj, m1 / mj, jobs, 2 * reps, same ? "byte-identical" : "DIFFER");
  return same ? 0 : 1;
}
