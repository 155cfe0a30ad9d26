// What the homework tests share: a scratch folder, files, grades.csv read back.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/csv.h"
#include "pipeline/homework_internal.h"

namespace crashlab::homework::testing {

// A fresh folder under the system's temporary folder, removed at the end.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("crashlab_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteText(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// grades.csv as rows keyed by "student/question", each a column -> value map.
inline std::map<std::string, std::map<std::string, std::string>> ReadGrades(
    const std::filesystem::path& p) {
  const auto rows = core::ParseCsv(ReadText(p), p.string(), {.unguard_formulas = true});
  std::map<std::string, std::map<std::string, std::string>> out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::map<std::string, std::string> r;
    for (std::size_t c = 0; c < rows[0].fields.size() && c < rows[i].fields.size(); ++c)
      r[rows[0].fields[c]] = rows[i].fields[c];
    out[r["student"] + "/" + r["question"]] = r;
  }
  return out;
}

}  // namespace crashlab::homework::testing
