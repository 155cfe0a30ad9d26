// A progress bar on stderr, shown only when stderr is a terminal.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <string>

namespace crashlab::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label) : label_(std::move(label)), on_(::isatty(2) != 0) {}
  ~ProgressBar() {
    if (on_ && shown_) std::fputc('\n', stderr);
  }
  void Update(int done, int total) {
    if (!on_ || total <= 0) return;
    const int percent = static_cast<int>(100LL * done / total);
    if (percent == last_percent_) return;
    last_percent_ = percent;
    shown_ = true;
    constexpr int kWidth = 40;
    const int filled = kWidth * done / total;
    std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% (%d/%d)", label_.c_str(), filled,
                 "########################################", kWidth - filled, "", percent, done,
                 total);
    std::fflush(stderr);
  }

 private:
  std::string label_;
  bool on_;
  bool shown_ = false;
  int last_percent_ = -1;
};

}  // namespace crashlab::cli
