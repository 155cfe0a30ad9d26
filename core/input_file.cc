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

int FirstLineNotText(std::string_view text) {
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') ++line;
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) return line;
      ++i;
      continue;
    }
    // A multi-byte sequence: its length from the lead byte, then continuation
    // bytes; overlong forms, surrogates and values past U+10FFFF refused.
    int n = 0;
    unsigned int cp = 0;
    if (c >= 0xc2 && c <= 0xdf) {
      n = 1;
      cp = c & 0x1f;
    } else if (c >= 0xe0 && c <= 0xef) {
      n = 2;
      cp = c & 0x0f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      n = 3;
      cp = c & 0x07;
    } else {
      return line;
    }
    for (int k = 1; k <= n; ++k) {
      if (i + static_cast<std::size_t>(k) >= text.size()) return line;
      const auto d = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
      if ((d & 0xc0) != 0x80) return line;
      cp = (cp << 6) | (d & 0x3f);
    }
    if ((n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10ffff)) ||
        (cp >= 0xd800 && cp <= 0xdfff)) {
      return line;
    }
    i += static_cast<std::size_t>(n) + 1;
  }
  return 0;
}

void RequireRegularFile(const std::string& path, const std::string& what) {
  if (path.empty()) throw InputError(path, 0, "", "no " + what + " given (empty path)");
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw InputError(path, 0, "", "cannot open " + what + ": no such file");
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(path, 0, "", "is a directory; expected a " + what);
  }
  if (!std::filesystem::is_regular_file(status)) {
    const char* kind = std::filesystem::is_fifo(status)     ? "a pipe (FIFO)"
                       : std::filesystem::is_socket(status) ? "a socket"
                                                            : "a device";
    throw InputError(path, 0, "",
                     std::string("is ") + kind + ", not a regular file; expected a " + what +
                         " (not read: it may never end)");
  }
}

std::string ReadInputFile(const std::string& path, const std::string& what, std::size_t max_bytes) {
  RequireRegularFile(path, what);
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             &std::fclose);
  if (!file) {
    throw InputError(path, 0, "", "cannot open " + what + ": " + std::strerror(errno));
  }
  // Read in chunks up to one byte past the cap: the file may grow while it
  // is read (a /proc file has no size to ask for in advance).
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
