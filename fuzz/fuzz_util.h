// What every libFuzzer harness shares: the input as text, and the rule that a
// parser may reject its input only with core::InputError.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"

namespace crashlab::fuzz {

inline std::string Text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs `parse`; core::InputError is the expected answer to bad input. Any other
// exception escapes and libFuzzer reports it as a crash.
template <typename F>
void ExpectOnlyInputErrors(F&& parse) {
  try {
    parse();
  } catch (const core::InputError&) {
  }
}

}  // namespace crashlab::fuzz
