// CSV, read and written one way everywhere (RFC 4180): tracks, floor points,
// homework answers, keys and grades, the report's tables.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace crashlab::core {

// One record of a CSV file: its fields and the 1-based line it starts on (a
// quoted field may run over several lines).
struct CsvRow {
  int line = 0;
  std::vector<std::string> fields;
};

struct CsvReadOptions {
  // Strip spaces and tabs around each unquoted field ("1, 2" reads 1 and 2).
  bool trim = false;
  // Skip lines whose first character is '#'.
  bool comments = false;
  // Undo CsvField's formula guard: a field starting with a quote mark before
  // = + - @ tab CR or another quote mark loses that quote mark, so text the
  // writer guarded reads back as it was given.
  bool unguard_formulas = false;
  // More rows than this throws [rows, header included].
  std::size_t max_rows = 1000000;
};

// The records of `text` (RFC 4180): fields separated by commas, records by
// LF or CRLF; a field that starts with a double quote is quoted and may hold
// commas, line breaks and "" for one quote. A UTF-8 byte-order mark is
// skipped and blank lines are passed over. Throws core::InputError naming
// `source` and the line for text that is not UTF-8 (or holds control
// characters), a quoted field that is not closed, text after a closing
// quote, and more than `options.max_rows` rows.
std::vector<CsvRow> ParseCsv(std::string_view text, const std::string& source,
                             const CsvReadOptions& options = {});

// The index of the column named `name` in `header` (spaces around a header
// name ignored), or -1.
int CsvColumn(const CsvRow& header, const std::string& name);

// True for the text of a plain decimal number ("-43.9", "1.2e+05", "7"),
// which a spreadsheet reads as that number and nothing else.
bool IsPlainNumber(std::string_view text);

// A field written for CSV: quoted (and its quotes doubled) where it holds a
// comma, a quote or a line break. With `guard_formulas` (every CSV a person
// opens in a spreadsheet), text a spreadsheet would run as a formula is
// written as text (OWASP's rule): a field that is not a plain number
// (IsPlainNumber) and starts with = + - @ tab or CR, or with a quote mark, is
// prefixed with a quote mark. ParseCsv with unguard_formulas reads it back.
std::string CsvField(std::string_view value, bool guard_formulas = true);
// The fields as one CSV record, ending in "\n".
std::string CsvLine(const std::vector<std::string>& fields, bool guard_formulas = true);

}  // namespace crashlab::core
