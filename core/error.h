// Errors shared by every module.
//
// Bad user input (files, flags, values) throws crashlab::InputError, which names
// the file, line and field and says what was expected. main() catches it,
// prints it and exits with code 2. Internal invariants use CRASHLAB_CHECK, which
// is always on and aborts: a failed check is a bug in crashlab, not in the input.
#pragma once

#include <stdexcept>
#include <string>

namespace crashlab::core {

class InputError : public std::runtime_error {
 public:
  // `line` is 1-based; 0 means "the file as a whole" (no line to point at).
  // `field` is a dotted path such as "vehicles[1].start.x_m"; it may be empty.
  InputError(std::string file, int line, std::string field, std::string message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string message_;
};

// The exit code main() returns for bad input.
inline constexpr int kExitBadInput = 2;

[[noreturn]] void CheckFailed(const char* condition, const char* file, int line,
                              const std::string& message);

}  // namespace crashlab::core

// Always-on invariant check: aborts with the condition, location and message.
#define CRASHLAB_CHECK(condition, message)                                      \
  do {                                                                          \
    if (!(condition)) {                                                         \
      ::crashlab::core::CheckFailed(#condition, __FILE__, __LINE__, (message)); \
    }                                                                           \
  } while (false)
