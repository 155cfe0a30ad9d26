// Strict reading of YAML maps: typed fields with range checks, every error
// naming file, line and field path, and unknown keys rejected.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <string>

namespace crashlab::core {

// Every number read from a file is finite and at most this in magnitude;
// fields state tighter ranges of their own (docs/scenario.md).
inline constexpr double kMaxNumberMagnitude = 1e6;

// Reads the fields of one YAML map. Call Finish() after the last field: it
// throws for any key that no Get/Has call asked for (a typo is an error, not
// silently ignored).
class MapReader {
 public:
  // Throws InputError if `node` is not a map.
  MapReader(const YAML::Node& node, const std::string& file, std::string path);

  bool Has(const std::string& key);
  // The child node, or a null node; marks `key` as known.
  YAML::Node Child(const std::string& key);

  // Required numbers and strings; `check` (when given) returns an empty string
  // if the value is fine, else what was expected ("> 0").
  double Number(const std::string& key, std::optional<double> fallback = std::nullopt,
                const std::function<std::string(double)>& check = {});
  long long Integer(const std::string& key, std::optional<long long> fallback = std::nullopt,
                    long long min = std::numeric_limits<long long>::min(),
                    long long max = std::numeric_limits<long long>::max());
  std::string String(const std::string& key, std::optional<std::string> fallback = std::nullopt);

  // "vehicles[0].start" + ".x_m"
  std::string FieldPath(const std::string& key) const;
  int Line() const;                          // 1-based line of the map itself
  int LineOf(const std::string& key) const;  // line of a key's value, else the map's
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  void Finish() const;

  // Throws InputError for `key` of this map.
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> known_;
};

// Parses YAML text: one document, each map's keys unique, nested at most 64
// levels. Throws InputError naming `source` and the line for text that is
// not YAML, a second document, a duplicate key or a non-text key.
YAML::Node ParseYaml(const std::string& text, const std::string& source);

// Line (1-based) of a node, 0 if it has none.
int NodeLine(const YAML::Node& node);

// Value checks for MapReader::Number.
std::function<std::string(double)> Positive();
std::function<std::string(double)> NonNegative();
std::function<std::string(double)> InRange(double lo, double hi);

}  // namespace crashlab::core
