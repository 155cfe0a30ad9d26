#include "core/zip_archive.h"

#include <zip.h>

#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace crashlab::core {

ZipArchive::ZipArchive(const std::string& path, const std::string& what) : path_(path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw core::InputError(path, 0, "", "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw core::InputError(path, 0, "", "not a regular file");
  }
  int error = 0;
  archive_ = zip_open(path.c_str(), ZIP_RDONLY, &error);
  if (archive_ == nullptr) {
    zip_error_t e;
    zip_error_init_with_code(&e, error);
    const std::string why = zip_error_strerror(&e);
    zip_error_fini(&e);
    throw core::InputError(path, 0, "", "not a " + what + ": " + why);
  }
}

ZipArchive::~ZipArchive() {
  if (archive_ != nullptr) zip_discard(archive_);
}

std::vector<std::string> ZipArchive::Names() const {
  std::vector<std::string> names;
  const zip_int64_t n = zip_get_num_entries(archive_, 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    const char* name = zip_get_name(archive_, static_cast<zip_uint64_t>(i), 0);
    names.push_back(name != nullptr ? name : "");
  }
  return names;
}

std::optional<long> ZipArchive::Find(const std::string& name) const {
  const zip_int64_t i = zip_name_locate(archive_, name.c_str(), 0);
  if (i < 0) return std::nullopt;
  return static_cast<long>(i);
}

std::string ZipArchive::Read(long index, std::size_t max_bytes) const {
  const char* raw = zip_get_name(archive_, static_cast<zip_uint64_t>(index), 0);
  const std::string name = path_ + ":" + (raw != nullptr ? raw : "?");
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_stat_index(archive_, static_cast<zip_uint64_t>(index), 0, &st) != 0 ||
      (st.valid & ZIP_STAT_SIZE) == 0) {
    throw core::InputError(name, 0, "", "cannot read the entry's size");
  }
  if (st.size > max_bytes) {
    throw core::InputError(name, 0, "",
                           "the entry is " + std::to_string(st.size) + " bytes, more than the " +
                               std::to_string(max_bytes) + " read");
  }
  zip_file_t* file = zip_fopen_index(archive_, static_cast<zip_uint64_t>(index), 0);
  if (file == nullptr) {
    throw core::InputError(name, 0, "",
                           std::string("cannot open the entry: ") + zip_strerror(archive_));
  }
  std::string bytes(static_cast<std::size_t>(st.size), '\0');
  zip_int64_t got = 0;
  while (got < static_cast<zip_int64_t>(bytes.size())) {
    const zip_int64_t r = zip_fread(file, bytes.data() + got, bytes.size() - got);
    if (r <= 0) break;
    got += r;
  }
  // One more read reaches the end, where libzip checks the CRC.
  char probe = 0;
  const zip_int64_t tail =
      got == static_cast<zip_int64_t>(bytes.size()) ? zip_fread(file, &probe, 1) : -1;
  const std::string why = zip_file_strerror(file);
  zip_fclose(file);
  if (got != static_cast<zip_int64_t>(bytes.size()) || tail != 0) {
    throw core::InputError(name, 0, "", "the entry is damaged: " + why);
  }
  return bytes;
}

}  // namespace crashlab::core
