#include "python/convert.h"

#include <pybind11/numpy.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "core/csv.h"
#include "core/error.h"

namespace crashlab::python {
namespace {

// The integer of `text`, when the whole of it is one ("-12", not "1.5").
bool ParseInteger(const std::string& text, long long* value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  *value = std::strtoll(text.c_str(), &end, 10);
  return errno == 0 && *end == '\0';
}

bool ParseNumber(const std::string& text, double* value) {
  if (text.empty() || !core::IsPlainNumber(text)) return false;
  *value = std::strtod(text.c_str(), nullptr);
  return true;
}

// One CSV column as numpy: int64, float64 (empty cells NaN) or str.
py::object Column(const std::vector<core::CsvRow>& rows, std::size_t column) {
  const std::size_t n = rows.size() - 1;
  auto cell = [&](std::size_t i) -> const std::string& {
    static const std::string empty;
    const auto& fields = rows[i + 1].fields;
    return column < fields.size() ? fields[column] : empty;
  };
  bool integers = n > 0, numbers = true;
  for (std::size_t i = 0; i < n && numbers; ++i) {
    long long k = 0;
    double x = 0.0;
    integers = integers && ParseInteger(cell(i), &k);
    numbers = cell(i).empty() || ParseNumber(cell(i), &x);
  }
  if (integers) {
    py::array_t<long long> out(static_cast<py::ssize_t>(n));
    auto view = out.mutable_unchecked<1>();
    for (std::size_t i = 0; i < n; ++i) ParseInteger(cell(i), &view(static_cast<py::ssize_t>(i)));
    return out;
  }
  if (numbers) {
    py::array_t<double> out(static_cast<py::ssize_t>(n));
    auto view = out.mutable_unchecked<1>();
    for (std::size_t i = 0; i < n; ++i) {
      double x = std::numeric_limits<double>::quiet_NaN();
      ParseNumber(cell(i), &x);
      view(static_cast<py::ssize_t>(i)) = x;
    }
    return out;
  }
  py::list text;
  for (std::size_t i = 0; i < n; ++i) text.append(py::str(cell(i)));
  return py::module_::import("numpy").attr("array")(text, py::arg("dtype") = "str");
}

std::string Child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

py::object FromYaml(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      py::dict out;
      for (const auto& kv : node) out[py::str(kv.first.Scalar())] = FromYaml(kv.second);
      return out;
    }
    case YAML::NodeType::Sequence: {
      py::list out;
      for (const auto& item : node) out.append(FromYaml(item));
      return out;
    }
    case YAML::NodeType::Scalar: {
      const std::string& s = node.Scalar();
      if (node.Tag() == "!") return py::str(s);  // quoted: text
      long long k = 0;
      double x = 0.0;
      if (ParseInteger(s, &k)) return py::int_(k);
      if (ParseNumber(s, &x)) return py::float_(x);
      if (s == "true" || s == "True") return py::bool_(true);
      if (s == "false" || s == "False") return py::bool_(false);
      if (s == "null" || s == "~") return py::none();
      return py::str(s);
    }
    default:
      return py::none();
  }
}

}  // namespace

py::object FromJson(const nlohmann::ordered_json& value) {
  switch (value.type()) {
    case nlohmann::ordered_json::value_t::object: {
      py::dict out;
      for (const auto& [key, item] : value.items()) out[py::str(key)] = FromJson(item);
      return out;
    }
    case nlohmann::ordered_json::value_t::array: {
      py::list out;
      for (const auto& item : value) out.append(FromJson(item));
      return out;
    }
    case nlohmann::ordered_json::value_t::string:
      return py::str(value.get<std::string>());
    case nlohmann::ordered_json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case nlohmann::ordered_json::value_t::number_integer:
      return py::int_(value.get<long long>());
    case nlohmann::ordered_json::value_t::number_unsigned:
      return py::int_(value.get<unsigned long long>());
    case nlohmann::ordered_json::value_t::number_float:
      return py::float_(value.get<double>());
    default:
      return py::none();
  }
}

py::object FromJsonText(const std::string& text) {
  return FromJson(nlohmann::ordered_json::parse(text));
}

nlohmann::ordered_json ToJson(py::handle value, const std::string& source,
                              const std::string& path) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    for (const auto& [key, item] : value.cast<py::dict>()) {
      const std::string name = py::str(key).cast<std::string>();
      out[name] = ToJson(item, source, Child(path, name));
    }
    return out;
  }
  const py::module_ numpy = py::module_::import("numpy");
  if (py::isinstance(value, numpy.attr("ndarray")))
    return ToJson(value.attr("tolist")(), source, path);
  if (py::isinstance(value, numpy.attr("integer")) || py::isinstance<py::int_>(value)) {
    return value.cast<long long>();
  }
  if (py::isinstance(value, numpy.attr("floating")) || py::isinstance<py::float_>(value)) {
    const double x = value.cast<double>();
    if (!std::isfinite(x)) throw core::InputError(source, 0, path, "expected a finite number");
    return x;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    int i = 0;
    for (const auto& item : value) {
      out.push_back(ToJson(item, source, path + "[" + std::to_string(i++) + "]"));
    }
    return out;
  }
  throw core::InputError(source, 0, path,
                         "expected a dict, list, str, number, bool or None, not a " +
                             py::str(value.get_type().attr("__name__")).cast<std::string>());
}

py::dict ColumnsFromCsv(const std::string& text, const std::string& source) {
  const std::vector<core::CsvRow> rows = core::ParseCsv(text, source);
  py::dict out;
  if (rows.empty()) return out;
  for (std::size_t c = 0; c < rows[0].fields.size(); ++c) {
    out[py::str(rows[0].fields[c])] = Column(rows, c);
  }
  return out;
}

std::string CsvFromColumns(py::handle columns, const std::string& source) {
  if (!py::isinstance<py::dict>(columns)) {
    throw core::InputError(source, 0, "", "expected a dict of columns (as track() returns)");
  }
  std::vector<std::string> names;
  std::vector<py::list> cells;
  for (const auto& [key, column] : columns.cast<py::dict>()) {
    names.push_back(py::str(key).cast<std::string>());
    if (!py::isinstance<py::sequence>(column) && !py::hasattr(column, "tolist")) {
      throw core::InputError(source, 0, names.back(), "expected a column: a list or an array");
    }
    const py::object values = py::hasattr(column, "tolist")
                                  ? column.attr("tolist")()
                                  : py::reinterpret_borrow<py::object>(column);
    cells.push_back(py::list(values));
    if (cells.back().size() != cells.front().size()) {
      throw core::InputError(source, 0, names.back(),
                             "expected " + std::to_string(cells.front().size()) +
                                 " values, as the first column has, not " +
                                 std::to_string(cells.back().size()));
    }
  }
  std::string text = core::CsvLine(names);
  const std::size_t n = cells.empty() ? 0 : cells.front().size();
  std::vector<std::string> row(names.size());
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < names.size(); ++c) {
      const py::handle cell = cells[c][i];
      if (py::isinstance<py::float_>(cell)) {
        const double x = cell.cast<double>();
        char number[32] = "";
        if (!std::isnan(x)) std::snprintf(number, sizeof number, "%.17g", x);
        row[c] = number;
      } else {
        row[c] = py::str(cell).cast<std::string>();
      }
    }
    text += core::CsvLine(row);
  }
  return text;
}

py::object FromYamlText(const std::string& text) { return FromYaml(YAML::Load(text)); }

}  // namespace crashlab::python
