#include "pipeline/shard.h"

#include <charconv>
#include <cstdio>

#include "core/error.h"

namespace crashlab::pipeline {
namespace {

constexpr int kMaxShards = 100000;

}  // namespace

void Shard::Check(const std::string& flag) const {
  if (count < 1 || count > kMaxShards) {
    throw core::InputError("", 0, flag,
                           "the shard count N of K/N must be 1 to " + std::to_string(kMaxShards) +
                               ", got " + std::to_string(count));
  }
  if (index < 1 || index > count) {
    throw core::InputError("", 0, flag,
                           "shard " + Text() + ": K of K/N must be 1 to N (" +
                               std::to_string(count) + "), got " + std::to_string(index));
  }
}

Shard ParseShard(std::string_view text, const std::string& flag) {
  const std::size_t slash = text.find('/');
  Shard s;
  auto parse = [&](std::string_view part, int* value) {
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), *value);
    return !part.empty() && ec == std::errc() && end == part.data() + part.size();
  };
  if (slash == std::string_view::npos || !parse(text.substr(0, slash), &s.index) ||
      !parse(text.substr(slash + 1), &s.count)) {
    throw core::InputError(
        "", 0, flag,
        "expected K/N (this machine's shard K of N, 1 <= K <= N), got '" + std::string(text) + "'");
  }
  s.Check(flag);
  return s;
}

std::string Fingerprint(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace crashlab::pipeline
