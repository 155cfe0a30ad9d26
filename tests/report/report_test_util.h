// Shared helpers for the report tests.
#pragma once

#include <cstddef>
#include <string>

namespace crashlab::report::testing {

// How many times `what` occurs in `text` (overlapping occurrences counted).
inline int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

}  // namespace crashlab::report::testing
