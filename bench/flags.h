// The command line of the benchmarks that are programs of their own (not
// Google Benchmark's): "--flag value" pairs, --help, and an unknown flag or a
// flag without its value refused (exit 2), never silently run with defaults.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>

namespace crashlab::bench {

// Calls `set(flag, value)` for each pair; `set` returns false for a flag it
// does not know. --help (-h) prints `usage` and exits 0.
inline void ParseFlags(int argc, char** argv, const char* usage,
                       const std::function<bool(const std::string&, const std::string&)>& set) {
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::fputs(usage, stdout);
      std::exit(0);
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s: %s needs a value (--help)\n", argv[0], flag.c_str());
      std::exit(2);
    }
    if (!set(flag, argv[i + 1])) {
      std::fprintf(stderr, "%s: unknown flag %s (--help)\n", argv[0], flag.c_str());
      std::exit(2);
    }
  }
}

}  // namespace crashlab::bench
