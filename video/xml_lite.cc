#include "video/xml_lite.h"

#include <cstdint>

#include "core/error.h"

namespace crashlab::video::xml {
namespace {

class Parser {
 public:
  Parser(const std::string& text, const std::string& source) : s_(text), source_(source) {}

  std::unique_ptr<Element> Document() {
    SkipMisc();
    if (AtEnd() || s_[pos_] != '<') Fail("expected the root element");
    auto root = ParseElement();
    SkipMisc();
    if (!AtEnd()) Fail("unexpected content after the root element");
    return root;
  }

 private:
  bool AtEnd() const { return pos_ >= s_.size(); }
  bool StartsWith(const char* prefix) const {
    return s_.compare(pos_, std::char_traits<char>::length(prefix), prefix) == 0;
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw core::InputError(source_, line_, "", "malformed XML: " + what);
  }

  void Advance(std::size_t n) {
    for (std::size_t i = 0; i < n && pos_ < s_.size(); ++i, ++pos_) {
      if (s_[pos_] == '\n') ++line_;
    }
  }

  // Advances past the next occurrence of `terminator`.
  void SkipPast(const char* terminator, const char* what) {
    const std::size_t end = s_.find(terminator, pos_);
    if (end == std::string::npos) Fail(std::string("unterminated ") + what);
    Advance(end - pos_ + std::char_traits<char>::length(terminator));
  }

  void SkipSpace() {
    while (!AtEnd() &&
           (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\r' || s_[pos_] == '\n'))
      Advance(1);
  }

  // Whitespace, comments, processing instructions and DOCTYPE outside the root.
  void SkipMisc() {
    for (;;) {
      SkipSpace();
      if (StartsWith("<?")) {
        SkipPast("?>", "processing instruction");
      } else if (StartsWith("<!--")) {
        SkipPast("-->", "comment");
      } else if (StartsWith("<!DOCTYPE")) {
        SkipPast(">", "DOCTYPE");
      } else {
        return;
      }
    }
  }

  static bool IsNameChar(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.' || c == ':' || static_cast<unsigned char>(c) >= 0x80;
  }

  std::string Name() {
    const std::size_t start = pos_;
    while (!AtEnd() && IsNameChar(s_[pos_])) Advance(1);
    if (pos_ == start) Fail("expected a name");
    return s_.substr(start, pos_ - start);
  }

  static void AppendUtf8(std::string& out, std::uint32_t cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  // At '&': decodes one entity into `out`.
  void Entity(std::string& out) {
    const std::size_t end = s_.find(';', pos_);
    if (end == std::string::npos || end - pos_ > 12) Fail("bad character reference");
    const std::string name = s_.substr(pos_ + 1, end - pos_ - 1);
    if (name == "lt") {
      out += '<';
    } else if (name == "gt") {
      out += '>';
    } else if (name == "amp") {
      out += '&';
    } else if (name == "quot") {
      out += '"';
    } else if (name == "apos") {
      out += '\'';
    } else if (name.size() > 1 && name[0] == '#') {
      const bool hex = name[1] == 'x' || name[1] == 'X';
      const std::string digits = name.substr(hex ? 2 : 1);
      if (digits.empty()) Fail("bad character reference &" + name + ";");
      std::uint32_t cp = 0;
      for (char c : digits) {
        int d;
        if (c >= '0' && c <= '9') {
          d = c - '0';
        } else if (hex && c >= 'a' && c <= 'f') {
          d = c - 'a' + 10;
        } else if (hex && c >= 'A' && c <= 'F') {
          d = c - 'A' + 10;
        } else {
          Fail("bad character reference &" + name + ";");
        }
        cp = cp * (hex ? 16 : 10) + static_cast<std::uint32_t>(d);
        if (cp > 0x10FFFF) Fail("character reference out of range");
      }
      AppendUtf8(out, cp);
    } else {
      Fail("unknown entity &" + name + ";");
    }
    Advance(end - pos_ + 1);
  }

  std::string AttributeValue() {
    if (AtEnd() || (s_[pos_] != '"' && s_[pos_] != '\'')) Fail("expected a quoted attribute value");
    const char quote = s_[pos_];
    Advance(1);
    std::string value;
    while (!AtEnd() && s_[pos_] != quote) {
      if (s_[pos_] == '<') Fail("'<' inside an attribute value");
      if (s_[pos_] == '&') {
        Entity(value);
      } else {
        value += s_[pos_];
        Advance(1);
      }
    }
    if (AtEnd()) Fail("unterminated attribute value");
    Advance(1);
    return value;
  }

  // At '<' of a start tag.
  std::unique_ptr<Element> ParseElement() {
    if (++depth_ > kMaxDepth) Fail("elements nested too deeply");
    auto element = std::make_unique<Element>();
    element->line = line_;
    Advance(1);
    element->name = Name();
    for (;;) {
      SkipSpace();
      if (AtEnd()) Fail("unterminated start tag <" + element->name + ">");
      if (StartsWith("/>")) {
        Advance(2);
        --depth_;
        return element;
      }
      if (s_[pos_] == '>') {
        Advance(1);
        break;
      }
      std::string key = Name();
      SkipSpace();
      if (AtEnd() || s_[pos_] != '=') Fail("expected '=' after attribute " + key);
      Advance(1);
      SkipSpace();
      std::string value = AttributeValue();
      if (element->Attribute(key) != nullptr) Fail("duplicate attribute " + key);
      element->attributes.emplace_back(std::move(key), std::move(value));
    }
    // Content.
    for (;;) {
      if (AtEnd())
        Fail("element <" + element->name + "> (line " + std::to_string(element->line) +
             ") is not closed");
      const char c = s_[pos_];
      if (c == '<') {
        if (StartsWith("</")) {
          Advance(2);
          const std::string closing = Name();
          if (closing != element->name) {
            Fail("</" + closing + "> closes <" + element->name + "> of line " +
                 std::to_string(element->line));
          }
          SkipSpace();
          if (AtEnd() || s_[pos_] != '>') Fail("expected '>'");
          Advance(1);
          --depth_;
          return element;
        }
        if (StartsWith("<!--")) {
          SkipPast("-->", "comment");
        } else if (StartsWith("<![CDATA[")) {
          Advance(9);
          const std::size_t end = s_.find("]]>", pos_);
          if (end == std::string::npos) Fail("unterminated CDATA section");
          element->text += s_.substr(pos_, end - pos_);
          Advance(end - pos_ + 3);
        } else if (StartsWith("<?")) {
          SkipPast("?>", "processing instruction");
        } else {
          element->children.push_back(ParseElement());
        }
      } else if (c == '&') {
        Entity(element->text);
      } else {
        element->text += c;
        Advance(1);
      }
    }
  }

  static constexpr int kMaxDepth = 256;
  const std::string& s_;
  const std::string& source_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int depth_ = 0;
};

}  // namespace

const std::string* Element::Attribute(const std::string& key) const {
  for (const auto& [k, v] : attributes) {
    if (k == key) return &v;
  }
  return nullptr;
}

std::unique_ptr<Element> Parse(const std::string& text, const std::string& source_name) {
  return Parser(text, source_name).Document();
}

}  // namespace crashlab::video::xml
