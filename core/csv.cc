#include "core/csv.h"

#include <cctype>

#include "core/error.h"
#include "core/input_file.h"

namespace crashlab::core {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

bool FormulaStart(char c) {
  return c == '=' || c == '+' || c == '-' || c == '@' || c == '\t' || c == '\r';
}

void TrimField(std::string& f) {
  std::size_t b = 0;
  while (b < f.size() && IsBlank(f[b])) ++b;
  std::size_t e = f.size();
  while (e > b && IsBlank(f[e - 1])) --e;
  f = f.substr(b, e - b);
}

// The reader's state over one text: where it is, the line, the rows so far.
class Reader {
 public:
  Reader(std::string_view text, const std::string& source, const CsvReadOptions& options)
      : text_(text), source_(source), options_(options) {}

  std::vector<CsvRow> Run() {
    while (pos_ < text_.size()) {
      if (AtLineStart() && SkipLine()) continue;
      ReadRecord();
    }
    return std::move(rows_);
  }

 private:
  bool AtLineStart() const { return pos_ == 0 || text_[pos_ - 1] == '\n'; }

  // Passes over a blank line or a comment line; false for a record.
  bool SkipLine() {
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    const std::string_view line = text_.substr(pos_, end - pos_);
    const bool comment = options_.comments && !line.empty() && line[0] == '#';
    bool blank = true;
    for (char c : line) blank = blank && (c == '\r' || (options_.trim && IsBlank(c)));
    if (!blank && !comment) return false;
    pos_ = end + 1;
    ++line_;
    return true;
  }

  void ReadRecord() {
    CsvRow row;
    row.line = line_;
    while (true) {
      std::string field;
      bool quoted = false;
      ReadField(field, quoted);
      if (options_.trim && !quoted) TrimField(field);
      if (options_.unguard_formulas && field.size() >= 2 && field[0] == '\'' &&
          (FormulaStart(field[1]) || field[1] == '\'')) {
        field.erase(0, 1);
      }
      row.fields.push_back(std::move(field));
      if (pos_ >= text_.size()) break;
      const char c = text_[pos_++];
      if (c == '\n') {
        ++line_;
        break;
      }
      // c == ',': the next field.
    }
    rows_.push_back(std::move(row));
    if (rows_.size() > options_.max_rows) {
      throw InputError(source_, rows_.back().line, "",
                       "more than " + std::to_string(options_.max_rows) + " rows");
    }
  }

  // One field, up to (not past) the comma or line end that closes it.
  void ReadField(std::string& field, bool& quoted) {
    std::size_t b = pos_;
    if (options_.trim) {
      while (b < text_.size() && IsBlank(text_[b])) ++b;
    }
    if (b < text_.size() && text_[b] == '"') {
      quoted = true;
      pos_ = b + 1;
      ReadQuoted(field);
      return;
    }
    while (pos_ < text_.size() && text_[pos_] != ',' && text_[pos_] != '\n') {
      field += text_[pos_++];
    }
    if (!field.empty() && field.back() == '\r') {
      field.pop_back();
    }
  }

  void ReadQuoted(std::string& field) {
    const int start_line = line_;
    while (true) {
      if (pos_ >= text_.size()) {
        throw InputError(source_, start_line, "", "a quoted field is not closed");
      }
      const char c = text_[pos_++];
      if (c == '"') {
        if (pos_ < text_.size() && text_[pos_] == '"') {
          field += '"';
          ++pos_;
          continue;
        }
        break;
      }
      if (c == '\n') ++line_;
      field += c;
    }
    // After the closing quote: the field's end (blanks allowed when trimming).
    while (options_.trim && pos_ < text_.size() && IsBlank(text_[pos_])) ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '\r' && pos_ + 1 < text_.size() &&
        text_[pos_ + 1] == '\n') {
      ++pos_;
    } else if (pos_ == text_.size() - 1 && text_[pos_] == '\r') {
      ++pos_;
    }
    if (pos_ < text_.size() && text_[pos_] != ',' && text_[pos_] != '\n') {
      throw InputError(source_, line_, "",
                       "text after the closing quote of a quoted field (a quote inside a "
                       "quoted field is written \"\")");
    }
  }

  std::string_view text_;
  const std::string& source_;
  const CsvReadOptions& options_;
  std::size_t pos_ = 0;
  int line_ = 1;
  std::vector<CsvRow> rows_;
};

}  // namespace

std::vector<CsvRow> ParseCsv(std::string_view text, const std::string& source,
                             const CsvReadOptions& options) {
  const std::string_view body = WithoutByteOrderMark(text);
  if (const int bad = FirstLineNotText(body); bad != 0) {
    throw InputError(source, bad, "",
                     "not CSV text: a control character or a byte that is not UTF-8 (binary "
                     "data, or another encoding such as UTF-16)");
  }
  return Reader(body, source, options).Run();
}

int CsvColumn(const CsvRow& header, const std::string& name) {
  for (std::size_t i = 0; i < header.fields.size(); ++i) {
    std::string f = header.fields[i];
    TrimField(f);
    if (f == name) return static_cast<int>(i);
  }
  return -1;
}

bool IsPlainNumber(std::string_view t) {
  std::size_t i = 0;
  if (i < t.size() && t[i] == '-') ++i;
  std::size_t digits = 0;
  while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i, ++digits;
  if (i < t.size() && t[i] == '.') {
    ++i;
    while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    std::size_t exp = 0;
    while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i, ++exp;
    if (exp == 0) return false;
  }
  return i == t.size();
}

std::string CsvField(std::string_view value, bool guard_formulas) {
  std::string v(value);
  // A leading quote mark is doubled where the reader would take it for the
  // guard, so that every text reads back as written.
  const bool guarded_look = v.size() >= 2 && v[0] == '\'' && (FormulaStart(v[1]) || v[1] == '\'');
  if (guard_formulas && !v.empty() && (FormulaStart(v[0]) || guarded_look) && !IsPlainNumber(v)) {
    v = "'" + v;
  }
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string CsvLine(const std::vector<std::string>& fields, bool guard_formulas) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) s += ',';
    s += CsvField(fields[i], guard_formulas);
  }
  s += '\n';
  return s;
}

}  // namespace crashlab::core
