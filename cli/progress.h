// Progress bars on stderr, shown only when stderr is a terminal.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>

#include "pipeline/progress.h"

namespace crashlab::cli {

// One bar per stage: a new stage's name ends the previous bar's line.
class ProgressBars {
 public:
  explicit ProgressBars(bool quiet) : on_(!quiet && ::isatty(2) != 0) {}
  ~ProgressBars() { EndLine(); }
  ProgressBars(const ProgressBars&) = delete;
  ProgressBars& operator=(const ProgressBars&) = delete;

  void Update(const std::string& stage, int done, int total) {
    if (!on_ || total <= 0) return;
    if (stage != stage_) {
      EndLine();
      stage_ = stage;
      last_percent_ = -1;
    }
    const int percent = static_cast<int>(100LL * done / total);
    if (percent == last_percent_) return;
    last_percent_ = percent;
    shown_ = true;
    constexpr int kWidth = 40;
    const int filled = static_cast<int>(static_cast<long long>(kWidth) * done / total);
    std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% (%d/%d)", stage_.c_str(), filled,
                 "########################################", kWidth - filled, "", percent, done,
                 total);
    std::fflush(stderr);
  }

  // The callback the pipeline reports to; valid while this object lives.
  pipeline::Progress Callback() {
    return [this](const std::string& stage, int done, int total) { Update(stage, done, total); };
  }

 private:
  void EndLine() {
    if (on_ && shown_) std::fputc('\n', stderr);
    shown_ = false;
  }

  bool on_;
  bool shown_ = false;
  std::string stage_;
  int last_percent_ = -1;
};

}  // namespace crashlab::cli
