#include "core/yaml_reader.h"

#include <yaml.h>

#include <cctype>
#include <cmath>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/input_file.h"

namespace crashlab::core {

namespace {

// At most this many nodes are walked: aliases (*a) repeat a node without
// copying it, so a few lines can name billions of nodes.
constexpr long kMaxYamlNodes = 1000000;

// The deepest nesting read; yaml-cpp and libyaml recurse or grow a stack per
// level, so a million unclosed '[' is refused before either parser sees it.
constexpr int kMaxYamlDepth = 64;

// Throws for a map that holds a key twice (yaml-cpp keeps both and reads the
// first: a silent surprise). Nesting and size are bounded, so the walk is too.
void RejectDuplicateKeys(const YAML::Node& node, const std::string& source, int depth,
                         long& nodes) {
  if (depth > kMaxYamlDepth) {
    throw InputError(source, NodeLine(node), "",
                     "nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
  }
  if (++nodes > kMaxYamlNodes) {
    throw InputError(source, NodeLine(node), "",
                     "more than a million values (aliases repeating aliases?)");
  }
  if (node.IsMap()) {
    std::set<std::string> keys;
    for (const auto& entry : node) {
      if (!entry.first.IsScalar()) {
        throw InputError(source, NodeLine(entry.first), "", "a key must be plain text");
      }
      if (!keys.insert(entry.first.Scalar()).second) {
        throw InputError(source, NodeLine(entry.first), entry.first.Scalar(),
                         "duplicate key (each key may appear once in a map)");
      }
      RejectDuplicateKeys(entry.second, source, depth + 1, nodes);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) RejectDuplicateKeys(item, source, depth + 1, nodes);
  }
}

// yaml-cpp 0.7 (Debian 12's) never returns on a ',' outside any [list] or
// {map} where a node may start at the document's top: " ,", "[a] ,",
// "\"a\"\n,", "a: 1\n...\n,", "&x ,". Such text is not YAML a crashlab file
// holds, so it is refused before the parser sees it: a ',' in block context
// at the start of a line or right after a closed [list], {map} or quoted
// scalar; a top level that starts with an anchor or tag; a document-end
// marker. Quoted scalars, comments and flow collections are followed so that
// a ',' inside them is left alone.
void RejectParserHangs(const std::string& text, const std::string& source) {
  // yaml-cpp also hangs on control characters ("\0,"); YAML text holds none,
  // and names go into JSON, which must be UTF-8.
  if (const int bad = FirstLineNotText(text); bad > 0) {
    throw InputError(source, bad, "",
                     "not YAML text: a control character or a byte that is not UTF-8");
  }
  // yaml-cpp never returns on some text with bare carriage returns (old Mac
  // line ends; found by fuzz/camera_fuzzer): a '\r' must end a CRLF line.
  for (std::size_t i = 0, line_no = 1; i < text.size(); ++i) {
    if (text[i] == '\n') ++line_no;
    if (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n')) {
      throw InputError(source, static_cast<int>(line_no), "",
                       "a carriage return that does not end a line (old Mac line ends): save the "
                       "file with LF or CRLF line ends");
    }
  }
  int line = 1;
  int flow_depth = 0;
  char quote = 0;
  bool line_blank = true;     // only whitespace so far on this line (outside quotes)
  char last = '\n';           // the last character outside whitespace on this line
  bool seen_content = false;  // a node of the top level has begun
  auto fail = [&](const std::string& what) {
    throw InputError(source, line, "", "not valid YAML for crashlab: " + what);
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_blank = true;
      last = '\n';
      continue;
    }
    if (quote != 0) {
      if (quote == '"' && c == '\\') {
        ++i;
      } else if (c == quote) {
        if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
          ++i;
        } else {
          quote = 0;
          last = c;
        }
      }
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') continue;
    const bool token_start = line_blank || last == ' ' ||
                             std::string_view("[{,:-?").find(last) != std::string_view::npos;
    if (c == '#' && (line_blank || (i > 0 && (text[i - 1] == ' ' || text[i - 1] == '\t')))) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    if (line_blank && flow_depth == 0 && text.compare(i, 3, "...") == 0 &&
        (i + 3 == text.size() || std::isspace(static_cast<unsigned char>(text[i + 3])))) {
      fail("a document-end marker '...' (one document per file)");
    }
    if ((c == '"' || c == '\'') &&
        (line_blank || i == 0 || text[i - 1] == ' ' ||
         std::string_view("[{,:-?").find(text[i - 1]) != std::string_view::npos)) {
      quote = c;
      line_blank = false;
      seen_content = true;
      continue;
    }
    if (!seen_content && flow_depth == 0 && (c == '&' || c == '!') && token_start) {
      fail("an anchor or tag on the top level (expected a map of fields)");
    }
    if ((c == '[' || c == '{') && ++flow_depth > kMaxYamlDepth) {
      fail("[lists] or {maps} nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
    }
    if ((c == ']' || c == '}') && flow_depth > 0) --flow_depth;
    if (c == ',' && flow_depth == 0 &&
        (line_blank || last == ']' || last == '}' || last == '"' || last == '\'')) {
      fail("a ',' outside any [list] or {map}");
    }
    if (c != '-') seen_content = true;
    line_blank = false;
    last = c;
  }
}

// libyaml, the reference C parser (fuzzed for years), reads the text first,
// to its end: only text it accepts reaches yaml-cpp, which hangs on malformed
// input of many shapes that libyaml refuses at once. Its events are counted,
// so a file of millions of tiny nodes is refused too.
void RequireWellFormedYaml(const std::string& text, const std::string& source) {
  constexpr long kMaxEvents = 4000000;
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) throw InternalError("libyaml: out of memory");
  yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(text.data()),
                               text.size());
  long events = 0;
  int documents = 0;
  std::string problem;
  int line = 0;
  for (;;) {
    yaml_event_t event;
    if (!yaml_parser_parse(&parser, &event)) {
      problem = parser.problem ? parser.problem : "malformed";
      if (parser.context) problem = std::string(parser.context) + ": " + problem;
      line = static_cast<int>(parser.problem_mark.line) + 1;
      break;
    }
    const bool end = event.type == YAML_STREAM_END_EVENT;
    const bool second = event.type == YAML_DOCUMENT_START_EVENT && ++documents > 1;
    line = static_cast<int>(event.start_mark.line) + 1;
    yaml_event_delete(&event);
    if (end) break;
    if (second) {
      problem = "two or more YAML documents; expected one (no second '---')";
      break;
    }
    if (++events > kMaxEvents) {
      problem = "more than four million values";
      break;
    }
  }
  yaml_parser_delete(&parser);
  if (problem.empty()) line = 0;
  if (!problem.empty()) throw InputError(source, line, "", "not valid YAML: " + problem);
}

// The checks made before yaml-cpp reads the text (UTF-8 without control
// characters, no shape known to hang yaml-cpp, well-formed for libyaml).
void CheckYamlText(const std::string& text, const std::string& source) {
  RejectParserHangs(text, source);
  RequireWellFormedYaml(text, source);
}

}  // namespace

YAML::Node ParseYaml(const std::string& text, const std::string& source) {
  CheckYamlText(text, source);
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source, e.mark.line + 1, "", "not valid YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line + 1, "", "not valid YAML: " + e.msg);
  }
  if (documents.size() > 1) {
    throw InputError(source, NodeLine(documents[1]), "",
                     "holds " + std::to_string(documents.size()) +
                         " YAML documents; expected one (no second '---')");
  }
  if (documents.empty()) return YAML::Node();
  long nodes = 0;
  RejectDuplicateKeys(documents[0], source, 0, nodes);
  return documents[0];
}

int NodeLine(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.line < 0 ? 0 : mark.line + 1;
}

MapReader::MapReader(const YAML::Node& node, const std::string& file, std::string path)
    : node_(node), file_(file), path_(std::move(path)) {
  if (!node_.IsMap()) {
    throw InputError(file_, NodeLine(node_), path_.empty() ? "" : path_,
                     node_.IsDefined() && !node_.IsNull()
                         ? std::string("expected a map of fields (key: value)")
                         : std::string("empty; expected a map of fields (key: value)"));
  }
}

std::string MapReader::FieldPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

int MapReader::Line() const { return NodeLine(node_); }

int MapReader::LineOf(const std::string& key) const {
  const YAML::Node child = node_[key];
  const int line = NodeLine(child);
  return line > 0 ? line : Line();
}

void MapReader::Fail(const std::string& key, const std::string& message) const {
  throw InputError(file_, LineOf(key), FieldPath(key), message);
}

bool MapReader::Has(const std::string& key) {
  known_.insert(key);
  const YAML::Node child = node_[key];
  return child.IsDefined() && !child.IsNull();
}

YAML::Node MapReader::Child(const std::string& key) {
  known_.insert(key);
  return node_[key];
}

double MapReader::Number(const std::string& key, std::optional<double> fallback,
                         const std::function<std::string(double)>& check) {
  if (!Has(key)) {
    if (fallback) return *fallback;
    Fail(key, "missing required number");
  }
  const YAML::Node child = node_[key];
  double value = 0.0;
  bool ok = child.IsScalar();
  if (ok) {
    try {
      value = child.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok)
    Fail(key,
         "expected a number, got '" + (child.IsScalar() ? child.Scalar() : "a list or map") + "'");
  if (!std::isfinite(value)) Fail(key, "expected a finite number");
  if (check) {
    const std::string expected = check(value);
    if (!expected.empty()) {
      std::ostringstream text;
      text << "expected " << expected << ", got " << child.Scalar();
      Fail(key, text.str());
    }
  }
  // The field's own range first (its message says more), then the bound of
  // every number.
  if (std::abs(value) > kMaxNumberMagnitude) {
    Fail(key, "expected a number of magnitude at most 1e6, got " + child.Scalar());
  }
  return value;
}

long long MapReader::Integer(const std::string& key, std::optional<long long> fallback,
                             long long min, long long max) {
  if (!Has(key)) {
    if (fallback) return *fallback;
    Fail(key, "missing required integer");
  }
  const YAML::Node child = node_[key];
  long long value = 0;
  bool ok = child.IsScalar();
  if (ok) {
    try {
      value = child.as<long long>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok)
    Fail(key, "expected a whole number, got '" +
                  (child.IsScalar() ? child.Scalar() : "a list or map") + "'");
  if (value < min || value > max) {
    Fail(key, "expected a whole number in [" + std::to_string(min) + ", " + std::to_string(max) +
                  "], got " + std::to_string(value));
  }
  return value;
}

std::string MapReader::String(const std::string& key, std::optional<std::string> fallback) {
  if (!Has(key)) {
    if (fallback) return *fallback;
    Fail(key, "missing required text");
  }
  const YAML::Node child = node_[key];
  if (!child.IsScalar()) Fail(key, "expected text, got a list or map");
  return child.Scalar();
}

void MapReader::Finish() const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (known_.count(key) == 0) {
      std::string expected;
      for (const auto& k : known_) expected += (expected.empty() ? "" : ", ") + k;
      throw InputError(file_, NodeLine(entry.first), FieldPath(key),
                       "unknown key (expected one of: " + expected + ")");
    }
  }
}

std::function<std::string(double)> Positive() {
  return [](double v) { return v > 0.0 ? std::string() : std::string("a number > 0"); };
}

std::function<std::string(double)> NonNegative() {
  return [](double v) { return v >= 0.0 ? std::string() : std::string("a number >= 0"); };
}

std::function<std::string(double)> InRange(double lo, double hi) {
  return [lo, hi](double v) {
    if (v >= lo && v <= hi) return std::string();
    std::ostringstream text;
    text << "a number in [" << lo << ", " << hi << "]";
    return text.str();
  };
}

}  // namespace crashlab::core
