// The report's inputs as it reads them: a JSON document whose every node
// knows the file and the path it came from (so each number on the page can
// say where it is from, and each bad field is named), and a CSV table read by
// column name.
#pragma once

#include <cstddef>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace crashlab::report {

// A node of a JSON file: its value, the file ("reconstruction.json") and its
// dotted path ("impact.delta_v_mps.red"). Accessors throw core::InputError
// naming the file and the field when the node is missing or of the wrong type.
class JsonNode {
 public:
  // Parses `text`; throws core::InputError naming `file` and the line for
  // text that is not JSON, or whose top level is not an object.
  static JsonNode Parse(const std::string& text, const std::string& file);

  // The member `key`: throws when this is not an object or has no `key`.
  JsonNode operator[](const std::string& key) const;
  // The element `i` of an array: throws when this is not an array that long.
  JsonNode At(std::size_t i) const;
  // True when this is an object with a member `key` that is not null.
  bool Has(const std::string& key) const;
  // True when this is an object with a member `key`, null or not.
  bool Contains(const std::string& key) const {
    return node_->is_object() && node_->find(key) != node_->end();
  }
  bool IsNull() const { return node_->is_null(); }
  bool IsString() const { return node_->is_string(); }
  bool IsObject() const { return node_->is_object(); }
  bool IsArray() const { return node_->is_array(); }
  // Elements of an array (throws for anything else).
  std::size_t Size() const;
  // Member names of an object, in the file's order (throws for anything else).
  std::vector<std::string> Keys() const;

  // A finite number (throws for anything else).
  double Number() const;
  // A finite number, or nullopt for null (throws for anything else).
  std::optional<double> NumberOrNull() const;
  std::string String() const;
  bool Bool() const;

  const std::string& file() const { return *file_; }
  const std::string& path() const { return path_; }
  // "reconstruction.json → impact.delta_v_mps.red": what the page shows as a source.
  std::string Source() const;

 private:
  using Json = nlohmann::ordered_json;
  JsonNode(std::shared_ptr<const Json> root, const Json* node,
           std::shared_ptr<const std::string> file, std::string path)
      : root_(std::move(root)), node_(node), file_(std::move(file)), path_(std::move(path)) {}
  [[noreturn]] void Fail(const std::string& expected) const;

  std::shared_ptr<const Json> root_;  // keeps node_ alive
  const Json* node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

// A CSV file with a header row, read by column name, as core/csv.h reads it:
// a field may be quoted ("a, b", "say ""hi""", a line break), and text the
// writer guarded against formulas reads back as it was given.
class CsvTable {
 public:
  // Throws core::InputError naming `file` and the line for a row whose field
  // count differs from the header's, and for an empty file.
  static CsvTable Parse(const std::string& text, const std::string& file);

  // The column's index, or -1 when absent.
  int Column(const std::string& name) const;
  // The column's index; throws core::InputError naming the file and the
  // column when absent.
  int RequireColumn(const std::string& name) const;
  std::size_t Rows() const { return rows_.size(); }
  const std::string& Text(std::size_t row, int column) const { return rows_[row][column]; }
  // The field as a finite number; NaN when empty. Throws core::InputError
  // naming the file, line and column for anything else.
  double Number(std::size_t row, int column) const;
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<int> lines_;
};

}  // namespace crashlab::report
