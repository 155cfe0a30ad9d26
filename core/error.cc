#include "core/error.h"

namespace crashlab::core {
namespace {

std::string Compose(const std::string& file, int line, const std::string& field,
                    const std::string& message) {
  // Appends one piece at a time (GCC 12 warns falsely on chains of operator+).
  std::string text;
  if (!file.empty()) {
    text.append(file);
    if (line > 0) text.append(":").append(std::to_string(line));
    text.append(": ");
  }
  if (!field.empty()) text.append(field).append(": ");
  text.append(message);
  return text;
}

}  // namespace

InputError::InputError(std::string file, int line, std::string field, std::string message)
    : std::runtime_error(Compose(file, line, field, message)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      message_(std::move(message)) {}

void CheckFailed(const char* condition, const char* file, int line, const std::string& message) {
  std::string text = "check failed at ";
  text.append(file).append(":").append(std::to_string(line)).append(": ");
  text.append(condition).append(": ").append(message);
  throw InternalError(text);
}

}  // namespace crashlab::core
