// Errors shared by every module.
//
// Bad user input (files, flags, values) throws core::InputError, which names
// the file, line and field and says what was expected; main() prints it and
// exits with kExitBadInput (2). An internal invariant that fails
// (CRASHLAB_CHECK) throws core::InternalError: a bug in crashlab, not in the
// input; main() reports it with what was being done and exits with
// kExitInternalError (1). Neither aborts, so staged outputs are cleaned up.
#pragma once

#include <stdexcept>
#include <string>

namespace crashlab::core {

class InputError : public std::runtime_error {
 public:
  // `file`: the file at fault, or empty when the input is a flag or a value
  // given on the command line (then `field` names the flag, "--fov-deg").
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

// A failed internal invariant: what failed and where in crashlab's source.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what) : std::logic_error(what) {}
};

// The exit codes main() returns.
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInternalError = 1;

// Throws InternalError for a CRASHLAB_CHECK that failed.
[[noreturn]] void CheckFailed(const char* condition, const char* file, int line,
                              const std::string& message);

}  // namespace crashlab::core

// Always-on invariant check: throws core::InternalError with the condition,
// location and message.
#define CRASHLAB_CHECK(condition, message)                                      \
  do {                                                                          \
    if (!(condition)) {                                                         \
      ::crashlab::core::CheckFailed(#condition, __FILE__, __LINE__, (message)); \
    }                                                                           \
  } while (false)
