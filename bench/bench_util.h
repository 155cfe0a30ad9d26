// What the benchmarks share: random interleaving of the repetitions (drift in
// the load of a shared machine hits the measured and its baseline alike), and
// a console reporter that keeps each benchmark's median of one counter, for
// the ratio printed at the end.
#pragma once

#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace crashlab::bench {

// benchmark::Initialize with --benchmark_enable_random_interleaving=true in
// front of the user's flags (which may override it). `storage` keeps the new
// argv alive.
inline void InitializeInterleaved(int& argc, char**& argv, std::vector<char*>& storage) {
  static char interleave[] = "--benchmark_enable_random_interleaving=true";
  storage.assign(argv, argv + argc);
  storage.insert(storage.begin() + 1, interleave);
  argc = static_cast<int>(storage.size());
  argv = storage.data();
  benchmark::Initialize(&argc, argv);
}

class MedianReporter : public benchmark::ConsoleReporter {
 public:
  explicit MedianReporter(std::string counter) : counter_(std::move(counter)) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Aggregate || r.aggregate_name != "median") continue;
      const auto it = r.counters.find(counter_);
      if (it != r.counters.end()) medians_[r.run_name.function_name] = it->second.value;
    }
  }

  // The median of the counter for a benchmark by its registered name; 0 if it
  // did not run.
  double Median(const std::string& function_name) const {
    const auto it = medians_.find(function_name);
    return it == medians_.end() ? 0.0 : it->second;
  }

 private:
  std::string counter_;
  std::map<std::string, double> medians_;
};

}  // namespace crashlab::bench
