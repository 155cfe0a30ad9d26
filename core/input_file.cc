#include "core/input_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string_view>

#include "core/error.h"

namespace crashlab::core {

std::string_view WithoutByteOrderMark(std::string_view text) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (text.substr(0, kBom.size()) == kBom) text.remove_prefix(kBom.size());
  return text;
}

std::string ReadInputFile(const std::string& path, const std::string& what, std::size_t max_bytes) {
  if (path.empty()) throw InputError(path, 0, "", "no " + what + " given (empty path)");
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw InputError(path, 0, "", "cannot open " + what + ": no such file");
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(path, 0, "", "is a directory; expected a " + what);
  }
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  if (!file) {
    throw InputError(path, 0, "", "cannot open " + what + ": " + std::strerror(errno));
  }
  // Read in chunks up to one byte past the cap: a device (/dev/zero) or a
  // pipe has no size to ask for in advance.
  std::string text;
  char buffer[1 << 16];
  while (text.size() <= max_bytes) {
    const std::size_t n = std::fread(buffer, 1, sizeof buffer, file.get());
    if (n == 0) break;
    text.append(buffer, n);
  }
  if (std::ferror(file.get())) {
    throw InputError(path, 0, "", "cannot read " + what + ": " + std::strerror(errno));
  }
  if (text.size() > max_bytes) {
    throw InputError(path, 0, "",
                     "larger than " + std::to_string(max_bytes >> 20) + " MiB; not a " + what +
                         " (or far too large for one)");
  }
  const std::string_view body = WithoutByteOrderMark(text);
  if (body.size() != text.size()) text.erase(0, text.size() - body.size());
  return text;
}

}  // namespace crashlab::core
