// The report page's HTML (report/html.h).
#include "report/html.h"

#include <cstdio>

#include "report/svg.h"

namespace crashlab::report {

std::string Base64(std::string_view bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += i + 1 < bytes.size() ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

void HtmlPage::Heading(const std::string& text) { body_ += "<h2>" + EscapeXml(text) + "</h2>\n"; }

void HtmlPage::Subheading(const std::string& text) {
  body_ += "<h3>" + EscapeXml(text) + "</h3>\n";
}

void HtmlPage::Paragraph(const std::string& text) { body_ += "<p>" + EscapeXml(text) + "</p>\n"; }

void HtmlPage::Lead(const std::string& text) {
  body_ += "<p class=\"lead\">" + EscapeXml(text) + "</p>\n";
}

void HtmlPage::Source(const std::string& text) {
  body_ += "<p class=\"source\">source: " + EscapeXml(text) + "</p>\n";
}

void HtmlPage::List(const std::vector<std::string>& items, const std::string& css_class) {
  if (items.empty()) return;
  body_ += css_class.empty() ? "<ul>\n" : "<ul class=\"" + EscapeXml(css_class) + "\">\n";
  for (const std::string& item : items) body_ += "<li>" + EscapeXml(item) + "</li>\n";
  body_ += "</ul>\n";
}

void HtmlPage::AddTable(const Table& table) {
  std::string s = "<table>\n<tr>";
  for (const std::string& h : table.header) s += "<th>" + EscapeXml(h) + "</th>";
  s += "</tr>\n";
  for (const auto& row : table.rows) {
    s += "<tr>";
    for (const Cell& c : row) {
      // One piece at a time (GCC 12 warns falsely on chains of operator+).
      s.append("<td");
      if (c.numeric) s.append(" class=\"num\"");
      if (!c.source.empty()) s.append(" title=\"").append(EscapeXml(c.source)).append("\"");
      s.append(">").append(EscapeXml(c.text));
      if (c.bar >= 0) {
        char bar[160];
        std::snprintf(bar, sizeof bar,
                      " <svg width=\"80\" height=\"9\" class=\"bar\"><rect width=\"80\" "
                      "height=\"9\" fill=\"#eeeeee\"/><rect width=\"%.1f\" height=\"9\" "
                      "fill=\"#4a7ab0\"/></svg>",
                      80 * c.bar);
        s.append(bar);
      }
      s.append("</td>");
    }
    s += "</tr>\n";
  }
  s += "</table>\n";
  body_ += s;
  if (!table.source.empty()) Source(table.source);
}

void HtmlPage::Svg(const std::string& svg) { body_ += "<figure>\n" + svg + "</figure>\n"; }

void HtmlPage::Jpeg(const std::string& jpeg, const std::string& caption,
                    const std::string& source) {
  body_ += "<figure class=\"frame\"><img alt=\"" + EscapeXml(caption) +
           "\" src=\"data:image/jpeg;base64," + Base64(jpeg) + "\"><figcaption>" +
           EscapeXml(caption) + "<br><span class=\"source\">source: " + EscapeXml(source) +
           "</span></figcaption></figure>\n";
}

std::string HtmlPage::Render() const {
  static constexpr const char* kStyle =
      "body{font-family:sans-serif;margin:24px;color:#222;max-width:1140px}"
      "h1{font-size:22px}h2{font-size:18px;border-bottom:1px solid #ccc;margin-top:28px}"
      "h3{font-size:15px}"
      "table{border-collapse:collapse;margin:6px 0;font-size:13px}"
      "th,td{border:1px solid #ccc;padding:3px 7px;text-align:left}"
      "td.num{text-align:right;font-variant-numeric:tabular-nums}"
      "th{background:#f2f2f2}.source{font-size:11px;color:#666}"
      "p.lead{font-size:16px;background:#f4f8fc;border-left:4px solid #4a7ab0;padding:8px 12px}"
      "ul.warnings li{color:#8a4b00}figure{margin:8px 0}"
      "figure.frame{display:inline-block;margin-right:12px;vertical-align:top}"
      "figure.frame img{max-width:540px;border:1px solid #999}"
      "svg.plot text{font-size:12px;fill:#222}svg.plot text.tick{font-size:11px;fill:#555}"
      "svg.plot text.title{font-size:14px;font-weight:bold}";
  return std::string("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n") +
         "<meta http-equiv=\"Content-Security-Policy\" content=\"" + kContentSecurityPolicy +
         "\">\n<meta name=\"viewport\" content=\"width=device-width\">\n<title>" +
         EscapeXml(title_) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<h1>" +
         EscapeXml(title_) + "</h1>\n" + body_ + "</body>\n</html>\n";
}

}  // namespace crashlab::report
