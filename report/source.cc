// The report's JSON and CSV inputs (report/source.h).
#include "report/source.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/csv.h"
#include "core/error.h"

namespace crashlab::report {

JsonNode JsonNode::Parse(const std::string& text, const std::string& file) {
  auto name = std::make_shared<const std::string>(file);
  std::shared_ptr<const Json> root;
  try {
    root = std::make_shared<const Json>(Json::parse(text));
  } catch (const Json::parse_error& e) {
    // e.byte is 1-based: the offending character itself is not counted.
    const std::size_t upto = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + upto, '\n'));
    throw core::InputError(file, line, "", std::string("not valid JSON: ") + e.what());
  } catch (const Json::exception& e) {
    // A number past a double's range (1e999): "number overflow parsing
    // '1e999'"; its line is where that text first stands.
    const std::string what = e.what();
    const std::size_t open = what.find('\''), close = what.rfind('\'');
    int line = 0;
    if (open != std::string::npos && close > open + 1) {
      const std::size_t at = text.find(what.substr(open + 1, close - open - 1));
      if (at != std::string::npos) {
        line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
      }
    }
    throw core::InputError(file, line, "", "not valid JSON for crashlab: " + what);
  }
  if (!root->is_object()) {
    throw core::InputError(file, 0, "", "expected a JSON object at the top level");
  }
  return JsonNode(root, root.get(), name, "");
}

void JsonNode::Fail(const std::string& expected) const {
  throw core::InputError(*file_, 0, path_.empty() ? "(top level)" : path_,
                         "expected " + expected + ", got " +
                             (node_ ? std::string(node_->type_name()) : std::string("nothing")));
}

JsonNode JsonNode::operator[](const std::string& key) const {
  const std::string child = path_.empty() ? key : path_ + "." + key;
  if (!node_->is_object()) Fail("an object with '" + key + "'");
  const auto it = node_->find(key);
  if (it == node_->end()) {
    throw core::InputError(*file_, 0, child, "missing (expected by the report)");
  }
  return JsonNode(root_, &*it, file_, child);
}

JsonNode JsonNode::At(std::size_t i) const {
  if (!node_->is_array() || i >= node_->size()) {
    Fail("an array of at least " + std::to_string(i + 1) + " elements");
  }
  return JsonNode(root_, &(*node_)[i], file_, path_ + "[" + std::to_string(i) + "]");
}

bool JsonNode::Has(const std::string& key) const {
  if (!node_->is_object()) return false;
  const auto it = node_->find(key);
  return it != node_->end() && !it->is_null();
}

std::size_t JsonNode::Size() const {
  if (!node_->is_array()) Fail("an array");
  return node_->size();
}

std::vector<std::string> JsonNode::Keys() const {
  if (!node_->is_object()) Fail("an object");
  std::vector<std::string> keys;
  for (auto it = node_->begin(); it != node_->end(); ++it) keys.push_back(it.key());
  return keys;
}

double JsonNode::Number() const {
  if (!node_->is_number()) Fail("a number");
  const double v = node_->get<double>();
  if (!std::isfinite(v)) Fail("a finite number");
  return v;
}

std::optional<double> JsonNode::NumberOrNull() const {
  if (node_->is_null()) return std::nullopt;
  return Number();
}

std::string JsonNode::String() const {
  if (!node_->is_string()) Fail("a string");
  return node_->get<std::string>();
}

bool JsonNode::Bool() const {
  if (!node_->is_boolean()) Fail("true or false");
  return node_->get<bool>();
}

std::string JsonNode::Source() const {
  return path_.empty() ? *file_ : *file_ + " \xE2\x86\x92 " + path_;
}

CsvTable CsvTable::Parse(const std::string& text, const std::string& file) {
  CsvTable t;
  t.file_ = file;
  // grades.csv and the key are guarded against formulas: read them back as
  // they were given.
  std::vector<core::CsvRow> rows = core::ParseCsv(text, file, {.unguard_formulas = true});
  if (rows.empty()) throw core::InputError(file, 0, "", "empty file: expected a header row");
  t.header_ = std::move(rows[0].fields);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].fields.size() != t.header_.size()) {
      throw core::InputError(file, rows[i].line, "",
                             "expected " + std::to_string(t.header_.size()) + " fields, got " +
                                 std::to_string(rows[i].fields.size()));
    }
    t.rows_.push_back(std::move(rows[i].fields));
    t.lines_.push_back(rows[i].line);
  }
  return t;
}

int CsvTable::Column(const std::string& name) const {
  const auto it = std::find(header_.begin(), header_.end(), name);
  return it == header_.end() ? -1 : static_cast<int>(it - header_.begin());
}

int CsvTable::RequireColumn(const std::string& name) const {
  const int c = Column(name);
  if (c < 0) throw core::InputError(file_, 1, name, "missing column");
  return c;
}

double CsvTable::Number(std::size_t row, int column) const {
  const std::string& s = rows_[row][column];
  if (s.empty()) return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !std::isfinite(v)) {
    throw core::InputError(file_, lines_[row], header_[column],
                           "expected a finite number, got '" + s + "'");
  }
  return v;
}

}  // namespace crashlab::report
