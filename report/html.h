// The page around the plots (report/report.h): sections, tables whose every
// cell may say where its number came from, images as data: URIs, and the
// head that forbids every request (Content-Security-Policy).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace crashlab::report {

// RFC 4648 base64 of `bytes`, padded.
std::string Base64(std::string_view bytes);

// The Content-Security-Policy of every page: nothing may be fetched; images
// only from data: URIs, styles only inline.
inline constexpr const char* kContentSecurityPolicy =
    "default-src 'none'; img-src data:; style-src 'unsafe-inline'";

struct Cell {
  std::string text;
  std::string source;  // shown on hovering (title); empty: none
  bool numeric = false;
  double bar = -1;  // in [0, 1]: a bar that long is drawn after the text; < 0: none
};

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<Cell>> rows;
  std::string source;  // shown under the table: "source: reconstruction.json → impact"
};

class HtmlPage {
 public:
  explicit HtmlPage(std::string title) : title_(std::move(title)) {}

  void Heading(const std::string& text);     // a section's <h2>
  void Subheading(const std::string& text);  // <h3>
  void Paragraph(const std::string& text);   // escaped
  void Lead(const std::string& text);        // a paragraph set off: a summary's answer
  void Source(const std::string& text);      // a small "source: ..." note
  void List(const std::vector<std::string>& items, const std::string& css_class = "");
  void AddTable(const Table& table);
  void Svg(const std::string& svg);  // a figure, as written by SvgPlot
  void Jpeg(const std::string& jpeg, const std::string& caption, const std::string& source);

  // The whole document: <!DOCTYPE html>, the CSP meta, the inline style, the body.
  std::string Render() const;

 private:
  std::string title_;
  std::string body_;
};

}  // namespace crashlab::report
