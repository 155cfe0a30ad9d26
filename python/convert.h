// Between crashlab's files and plain Python objects (internal to python/):
// JSON as dicts and lists, CSV as a dict of columns (numpy arrays), YAML as
// dicts, lists and scalars, and back where a Python object is an input.
#pragma once

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>

namespace crashlab::python {

namespace py = pybind11;

// A JSON value as Python: objects as dicts (in the file's order), arrays as
// lists, numbers as int or float, null as None.
py::object FromJson(const nlohmann::ordered_json& value);
// The JSON text a stage writes, parsed and converted (FromJson).
py::object FromJsonText(const std::string& text);

// A Python object of dicts, lists, str, bool, int, float and None (numpy
// scalars and arrays too) as JSON. Throws core::InputError naming `source`
// and the key path for anything else, or a float that is not finite.
nlohmann::ordered_json ToJson(py::handle value, const std::string& source,
                              const std::string& path = "");

// CSV text (a header line, then rows) as {column: numpy array} in the
// header's order: a column of integers as int64, of numbers as float64 (an
// empty cell NaN), any other as an array of str.
py::dict ColumnsFromCsv(const std::string& text, const std::string& source);
// The reverse, for columns a user hands in (tracks): a dict of equally long
// sequences. Numbers written to 17 significant digits. Throws
// core::InputError naming `source` and the column for a dict that is not one.
std::string CsvFromColumns(py::handle columns, const std::string& source);

// YAML text (the scenario as core::ScenarioToYaml writes it) as dicts, lists
// and scalars: unquoted scalars that read as integers, numbers, booleans or
// null become int, float, bool or None; every other scalar is a str.
py::object FromYamlText(const std::string& text);

}  // namespace crashlab::python
