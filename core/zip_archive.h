// Reading a zip archive (a Tracker bundle, .trz; a class's zipped
// submissions) with libzip: entry names, and
// an entry's bytes, size-capped. The archive comes from someone else's
// machine: every entry is read through libzip's checks (sizes, CRC).
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct zip;

namespace crashlab::core {

class ZipArchive {
 public:
  // Opens `path` read-only. Throws core::InputError naming it when it is
  // missing or not a zip archive ("not a `what`: ...").
  explicit ZipArchive(const std::string& path, const std::string& what = "zip archive");
  ~ZipArchive();
  ZipArchive(const ZipArchive&) = delete;
  ZipArchive& operator=(const ZipArchive&) = delete;

  const std::string& path() const { return path_; }
  // Every entry's name, in the archive's order ("videos/clip00.jpg").
  std::vector<std::string> Names() const;
  // The entry's index, or nullopt when there is none of that name.
  std::optional<long> Find(const std::string& name) const;
  // The entry's bytes. Throws core::InputError naming "archive:name" when it
  // is larger than `max_bytes` or fails libzip's checks.
  std::string Read(long index, std::size_t max_bytes) const;

 private:
  std::string path_;
  zip* archive_ = nullptr;
};

}  // namespace crashlab::core
