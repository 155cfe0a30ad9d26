#include "video/trk.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <pugixml.hpp>
#include <string_view>
#include <system_error>

#include "core/error.h"
#include "core/input_file.h"
#include "core/units.h"

namespace crashlab::video {
namespace {

using Node = pugi::xml_node;

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

void AppendUtf8(std::string& out, std::uint32_t cp) {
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

[[noreturn]] void TooLarge(const std::string& source, std::uintmax_t bytes) {
  throw core::InputError(source, 0, "",
                         "too large for a Tracker project: " + std::to_string(bytes) +
                             " bytes, more than the " + std::to_string(kMaxTrkBytes >> 20) +
                             " MiB crashlab reads (kMaxTrkBytes)");
}

// A .trk's XML, parsed by pugixml and checked whole, strictly: one root
// element, nothing but markup and white space around it, no element nested
// deeper than kMaxDepth, no attribute given twice, and no entity reference but
// the five predefined ones and numeric character references. A DTD is skipped
// (never parsed into the tree: its entities are never expanded, and a
// reference to one is malformed). Malformed input throws core::InputError
// naming the source and the line.
//
// pugixml parses a copy of the text in place, so every name and value points
// into that copy at its offset in the text; lines are counted in the text.
class XmlDocument {
 public:
  XmlDocument(const std::string& text, const std::string& source) : source_(source), buffer_(text) {
    if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
      Fail(LineAtOffset(text, nul), "a NUL byte: binary data, not a Tracker project");
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') newlines_.push_back(i);
    }
    buffer_.push_back('\0');  // the terminator pugixml scans for
    // No parse_escapes: references are decoded here, strictly (Decode). No
    // parse_doctype. parse_fragment keeps character data outside the root
    // element, so that it can be refused. Text and attribute values as
    // written (no parse_eol, no parse_wconv_attribute), white space included.
    const unsigned options = pugi::parse_cdata | pugi::parse_ws_pcdata | pugi::parse_fragment;
    const pugi::xml_parse_result result =
        doc_.load_buffer_inplace(buffer_.data(), buffer_.size(), options, pugi::encoding_utf8);
    if (!result) {
      const std::size_t at = static_cast<std::size_t>(std::max<std::ptrdiff_t>(result.offset, 0));
      std::string what = result.description();
      if (!what.empty())
        what[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(what[0])));
      if (at + 1 >= text.size() || text.find_first_not_of(" \t\r\n", at + 1) == std::string::npos)
        what += " at the end of the file: is it cut short?";
      Fail(LineAt(at), what);
    }
    CheckWhole();
  }
  XmlDocument(const XmlDocument&) = delete;
  XmlDocument& operator=(const XmlDocument&) = delete;

  Node root() const { return doc_.document_element(); }

  // 1-based line of an element's start tag; 0 for none.
  int Line(Node element) const { return element ? LineOf(element.name()) : 0; }

  bool Is(Node element, const char* name) const {
    return element.type() == pugi::node_element && std::strcmp(element.name(), name) == 0;
  }

  // The attribute's value (references decoded), or nullopt when absent.
  std::optional<std::string> Attribute(Node element, const char* key) const {
    const pugi::xml_attribute a = element.attribute(key);
    if (!a) return std::nullopt;
    return Decode(a.value(), Line(element));
  }

  // Character data (references decoded) and CDATA sections directly inside,
  // concatenated.
  std::string Text(Node element) const {
    std::string text;
    for (Node c = element.first_child(); c; c = c.next_sibling()) {
      if (c.type() == pugi::node_pcdata) text += Decode(c.value(), ValueLine(c));
      if (c.type() == pugi::node_cdata) text += c.value();
    }
    return text;
  }

 private:
  static constexpr int kMaxDepth = 256;

  [[noreturn]] void Fail(int line, const std::string& what) const {
    throw core::InputError(source_, line, "", "malformed XML: " + what);
  }

  static int LineAtOffset(const std::string& text, std::size_t offset) {
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + offset, '\n'));
  }

  int LineAt(std::size_t offset) const {
    return 1 + static_cast<int>(std::lower_bound(newlines_.begin(), newlines_.end(), offset) -
                                newlines_.begin());
  }

  // The line of a name or value pugixml parsed in place; 0 for one that does
  // not point into the buffer.
  int LineOf(const char* p) const {
    if (p < buffer_.data() || p >= buffer_.data() + buffer_.size()) return 0;
    return LineAt(static_cast<std::size_t>(p - buffer_.data()));
  }

  int ValueLine(Node n) const { return LineOf(n.value()); }

  // The whole document, in document order, so that the first problem is the
  // one reported.
  void CheckWhole() const {
    bool root_seen = false;
    for (Node c = doc_.first_child(); c; c = c.next_sibling()) {
      if (c.type() == pugi::node_element) {
        if (root_seen) Fail(Line(c), "unexpected content after the root element");
        root_seen = true;
        CheckElement(c);
      } else if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) {
        const std::string_view text = c.value();
        const std::size_t first = text.find_first_not_of(" \t\r\n");
        if (first != std::string_view::npos) {
          Fail(
              ValueLine(c) + static_cast<int>(std::count(text.begin(), text.begin() + first, '\n')),
              root_seen ? "unexpected content after the root element"
                        : "expected the root element");
        }
      }
    }
    if (!root_seen) Fail(LineAt(buffer_.size()), "expected the root element");
  }

  // `top` and everything inside it. Iterative: depth costs no stack.
  void CheckElement(Node top) const {
    Node n = top;
    int depth = 1;
    while (n) {
      if (n.type() == pugi::node_element) {
        if (depth > kMaxDepth) Fail(Line(n), "elements nested too deeply");
        for (pugi::xml_attribute a = n.first_attribute(); a; a = a.next_attribute()) {
          for (pugi::xml_attribute b = n.first_attribute(); b != a; b = b.next_attribute()) {
            if (std::strcmp(a.name(), b.name()) == 0)
              Fail(Line(n), std::string("duplicate attribute ") + a.name());
          }
          if (std::strchr(a.value(), '<') != nullptr)
            Fail(Line(n), "'<' inside an attribute value");
          Decode(a.value(), Line(n));
        }
      } else if (n.type() == pugi::node_pcdata) {
        Decode(n.value(), ValueLine(n));
      }
      // Next in document order: the first child, else the next sibling of
      // the nearest ancestor (or itself) that has one, within `top`.
      if (const Node child = n.first_child()) {
        n = child;
        ++depth;
        continue;
      }
      while (n != top && !n.next_sibling()) {
        n = n.parent();
        --depth;
      }
      n = n == top ? Node() : n.next_sibling();
    }
  }

  // `raw` with its references decoded: &lt; &gt; &amp; &quot; &apos; and
  // numeric character references; anything else is malformed (reported at
  // `line`, the line where `raw` starts, plus the line breaks before it).
  std::string Decode(const char* raw, int line) const {
    std::string out;
    const std::size_t size = std::strlen(raw);
    for (std::size_t i = 0; i < size;) {
      if (raw[i] != '&') {
        out += raw[i++];
        continue;
      }
      const int at = line + static_cast<int>(std::count(raw, raw + i, '\n'));
      const char* semicolon = static_cast<const char*>(std::memchr(raw + i, ';', size - i));
      const std::size_t end = semicolon ? static_cast<std::size_t>(semicolon - raw) : size;
      if (semicolon == nullptr || end - i > 12) Fail(at, "bad character reference");
      const std::string name(raw + i + 1, end - i - 1);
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
        AppendUtf8(out, CodePoint(name, at));
      } else {
        Fail(at, "unknown entity &" + name + ";");
      }
      i = end + 1;
    }
    return out;
  }

  // "#65" or "#x41" -> 65.
  std::uint32_t CodePoint(const std::string& name, int line) const {
    const bool hex = name[1] == 'x' || name[1] == 'X';
    const std::string digits = name.substr(hex ? 2 : 1);
    if (digits.empty()) Fail(line, "bad character reference &" + name + ";");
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
        Fail(line, "bad character reference &" + name + ";");
      }
      cp = cp * (hex ? 16 : 10) + static_cast<std::uint32_t>(d);
      if (cp > 0x10FFFF) Fail(line, "character reference out of range");
    }
    return cp;
  }

  std::string source_;
  std::string buffer_;                 // parsed in place
  std::vector<std::size_t> newlines_;  // offsets of '\n' in the text
  pugi::xml_document doc_;
};

class Reader {
 public:
  Reader(const XmlDocument& doc, std::string source) : doc_(doc), source_(std::move(source)) {}

  [[noreturn]] void Fail(int line, const std::string& field, const std::string& message) const {
    throw core::InputError(source_, line, field, message);
  }

  int Line(Node element) const { return doc_.Line(element); }
  std::string Text(Node element) const { return doc_.Text(element); }

  std::string NameOf(Node e) const { return doc_.Attribute(e, "name").value_or(""); }

  // Direct child <property name="...">, or none.
  Node Prop(Node parent, const std::string& name) const {
    if (!parent) return {};
    for (Node c = parent.first_child(); c; c = c.next_sibling()) {
      if (doc_.Is(c, "property") && NameOf(c) == name) return c;
    }
    return {};
  }

  // The <object> inside an object-typed property, or none.
  Node ObjectOf(Node prop) const {
    if (!prop) return {};
    for (Node c = prop.first_child(); c; c = c.next_sibling()) {
      if (doc_.Is(c, "object")) return c;
    }
    return {};
  }

  // The direct <property> children.
  std::vector<Node> Properties(Node parent) const {
    std::vector<Node> out;
    for (Node c = parent.first_child(); c; c = c.next_sibling()) {
      if (doc_.Is(c, "property")) out.push_back(c);
    }
    return out;
  }

  bool Is(Node element, const char* name) const { return doc_.Is(element, name); }

  std::string ShortClass(Node object) const {
    const std::optional<std::string> cls = doc_.Attribute(object, "class");
    if (!cls) return "";
    const auto dot = cls->find_last_of(".$");
    return dot == std::string::npos ? *cls : cls->substr(dot + 1);
  }

  double Number(Node parent, const std::string& name, const std::string& field) const {
    const Node p = Prop(parent, name);
    if (!p) Fail(parent ? Line(parent) : 0, field, "missing; expected a number");
    const std::string text = Trim(Text(p));
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
      Fail(Line(p), field, "expected a finite number, got '" + text + "'");
    }
    return v;
  }

  std::optional<double> OptionalNumber(Node parent, const std::string& name,
                                       const std::string& field) const {
    if (!Prop(parent, name)) return std::nullopt;
    return Number(parent, name, field);
  }

  int Integer(Node parent, const std::string& name, const std::string& field,
              std::optional<int> fallback) const {
    if (!Prop(parent, name) && fallback) return *fallback;
    const double v = Number(parent, name, field);
    if (v != std::floor(v) || std::fabs(v) > 1e9) {
      Fail(Line(Prop(parent, name)), field, "expected an integer");
    }
    return static_cast<int>(v);
  }

  // "[17]" -> 17
  int Index(Node prop, const std::string& field) const {
    const std::string n = NameOf(prop);
    if (n.size() < 3 || n.front() != '[' || n.back() != ']') {
      Fail(Line(prop), field, "expected an array entry named [N], got '" + n + "'");
    }
    const std::string digits = n.substr(1, n.size() - 2);
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) {
      Fail(Line(prop), field, "expected an array entry named [N], got '" + n + "'");
    }
    return std::stoi(digits);
  }

 private:
  const XmlDocument& doc_;
  std::string source_;
};

// The unit a caller passes agrees with the file's, or fills it in.
std::string ResolveUnit(const Reader& r, const std::string& from_file, int file_line,
                        const std::string& from_options, const std::string& field,
                        const char* flag) {
  if (!from_file.empty() && !from_options.empty() && from_file != from_options) {
    r.Fail(file_line, field,
           "the file says '" + from_file + "' but '" + from_options + "' was given (" + flag + ")");
  }
  return from_file.empty() ? from_options : from_file;
}

}  // namespace

std::optional<double> MetresPerLengthUnit(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  if (unit == "km") return 1000.0;
  if (unit == "in") return 0.0254;
  if (unit == "ft") return 0.3048;
  if (unit == "yd") return 0.9144;
  return std::nullopt;
}

std::optional<double> KilogramsPerMassUnit(const std::string& unit) {
  if (unit == "kg") return 1.0;
  if (unit == "g") return 0.001;
  if (unit == "mg") return 1e-6;
  return std::nullopt;
}

void TrkOptions::Check() const {
  if (!length_unit.empty() && !MetresPerLengthUnit(length_unit)) {
    throw core::InputError(
        "", 0, "length_unit",
        "unknown length unit '" + length_unit + "'; expected m, cm, mm, km, in, ft or yd");
  }
  if (!mass_unit.empty() && !KilogramsPerMassUnit(mass_unit)) {
    throw core::InputError("", 0, "mass_unit",
                           "unknown mass unit '" + mass_unit + "'; expected kg, g or mg");
  }
}

const TrkCoords& TrkProject::CoordsAt(int frame) const {
  CRASHLAB_CHECK(!coords.empty(), "a TrkProject always has a coordinate system");
  const TrkCoords* best = &coords.front();
  for (const auto& c : coords) {
    if (c.frame <= frame) best = &c;
  }
  return *best;
}

Point2 TrkProject::FloorFromImage(int frame, Point2 image_px) const {
  const TrkCoords& c = CoordsAt(frame);
  const double du = image_px.x - c.xorigin_px;
  const double dv = image_px.y - c.yorigin_px;
  const double cs = std::cos(c.angle_rad);
  const double sn = std::sin(c.angle_rad);
  const double wx = (cs * du - sn * dv) / c.xscale_px_per_unit;
  const double wy = -(sn * du + cs * dv) / c.yscale_px_per_unit;
  return {wx * metres_per_unit, wy * metres_per_unit};
}

Point2 TrkProject::ImageFromFloor(int frame, Point2 floor_m) const {
  const TrkCoords& c = CoordsAt(frame);
  const double sx = floor_m.x / metres_per_unit * c.xscale_px_per_unit;
  const double sy = -floor_m.y / metres_per_unit * c.yscale_px_per_unit;
  const double cs = std::cos(c.angle_rad);
  const double sn = std::sin(c.angle_rad);
  // R(-angle) = [[cos, sin], [-sin, cos]]
  return {c.xorigin_px + cs * sx + sn * sy, c.yorigin_px - sn * sx + cs * sy};
}

Point2 TrkProject::ScaleToVideo(int video_width_px, int video_height_px) const {
  if (!(width_px > 0.0 && height_px > 0.0) || video_width_px <= 0 || video_height_px <= 0) {
    return {1.0, 1.0};
  }
  return {video_width_px / width_px, video_height_px / height_px};
}

const TrkTrack* TrkProject::FindTrack(const std::string& name) const {
  for (const auto& t : tracks) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

TrkProject LoadTrk(const std::string& path, const TrkOptions& options) {
  return ParseTrk(core::ReadInputFile(path, "Tracker project", kMaxTrkBytes), path, options);
}

namespace {

// The clip settings and the clip control (frame interval).
void ReadClip(const Reader& r, Node root, TrkProject& p) {
  const Node clip = r.ObjectOf(r.Prop(root, "videoclip"));
  if (!clip) r.Fail(r.Line(root), "videoclip", "missing; expected the video clip settings");
  if (const Node video = r.ObjectOf(r.Prop(clip, "video"))) {
    if (const Node path = r.Prop(video, "path")) p.video_path = Trim(r.Text(path));
  }
  p.start_frame = r.Integer(clip, "startframe", "videoclip.startframe", 0);
  p.step_size = r.Integer(clip, "stepsize", "videoclip.stepsize", 1);
  p.step_count = r.Integer(clip, "stepcount", "videoclip.stepcount", 0);
  p.start_time_s =
      r.OptionalNumber(clip, "starttime", "videoclip.starttime").value_or(0.0) / 1000.0;
  if (p.start_frame < 0)
    r.Fail(r.Line(r.Prop(clip, "startframe")), "videoclip.startframe", "expected >= 0");
  if (p.step_size < 1)
    r.Fail(r.Line(r.Prop(clip, "stepsize")), "videoclip.stepsize", "expected >= 1");
  const Node control = r.ObjectOf(r.Prop(root, "clipcontrol"));
  if (!control) r.Fail(r.Line(root), "clipcontrol", "missing; expected the clip control (delta_t)");
  p.delta_t_s = r.Number(control, "delta_t", "clipcontrol.delta_t") / 1000.0;
  if (!(p.delta_t_s > 0.0))
    r.Fail(r.Line(r.Prop(control, "delta_t")), "clipcontrol.delta_t", "expected > 0 ms");
}

// The length and mass units: the file's, the options', or both agreeing.
void ReadUnits(const Reader& r, Node root, const TrkOptions& options, TrkProject& p) {
  const Node length_unit = r.Prop(root, "length_unit");
  const Node mass_unit = r.Prop(root, "mass_unit");
  const std::string file_length = length_unit ? Trim(r.Text(length_unit)) : "";
  const std::string file_mass = mass_unit ? Trim(r.Text(mass_unit)) : "";
  if (!file_length.empty() && !MetresPerLengthUnit(file_length)) {
    r.Fail(r.Line(length_unit), "length_unit", "unknown length unit '" + file_length + "'");
  }
  if (!file_mass.empty() && !KilogramsPerMassUnit(file_mass)) {
    r.Fail(r.Line(mass_unit), "mass_unit", "unknown mass unit '" + file_mass + "'");
  }
  p.length_unit = ResolveUnit(r, file_length, r.Line(length_unit), options.length_unit,
                              "length_unit", "--trk-unit");
  if (p.length_unit.empty()) {
    r.Fail(0, "length_unit",
           "the project names no length unit (Tracker before 5.0 did not record it); pass it, "
           "e.g. --trk-unit cm");
  }
  p.metres_per_unit = *MetresPerLengthUnit(p.length_unit);
  p.mass_unit = ResolveUnit(r, file_mass, r.Line(mass_unit), options.mass_unit, "mass_unit",
                            "--trk-mass-unit");
}

// The coordinate system: one calibration per entry of coords.framedata.
void ReadCoords(const Reader& r, Node root, TrkProject& p) {
  const Node coords = r.ObjectOf(r.Prop(root, "coords"));
  if (!coords) r.Fail(r.Line(root), "coords", "missing; expected the coordinate system");
  const Node frames = r.Prop(coords, "framedata");
  if (!frames) r.Fail(r.Line(coords), "coords.framedata", "missing; expected the calibration");
  for (const Node entry : r.Properties(frames)) {
    const std::string field = "coords.framedata" + r.NameOf(entry);
    const Node fd = r.ObjectOf(entry);
    if (!fd) r.Fail(r.Line(entry), field, "expected a FrameData object");
    TrkCoords c;
    c.frame = r.Index(entry, field);
    c.line = r.Line(entry);
    c.xorigin_px = r.Number(fd, "xorigin", field + ".xorigin");
    c.yorigin_px = r.Number(fd, "yorigin", field + ".yorigin");
    c.angle_rad = core::RadFromDeg(r.Number(fd, "angle", field + ".angle"));
    c.xscale_px_per_unit = r.Number(fd, "xscale", field + ".xscale");
    c.yscale_px_per_unit = r.Number(fd, "yscale", field + ".yscale");
    if (!(c.xscale_px_per_unit > 0.0))
      r.Fail(r.Line(r.Prop(fd, "xscale")), field + ".xscale", "expected > 0");
    if (!(c.yscale_px_per_unit > 0.0))
      r.Fail(r.Line(r.Prop(fd, "yscale")), field + ".yscale", "expected > 0");
    p.coords.push_back(c);
  }
  if (p.coords.empty())
    r.Fail(r.Line(frames), "coords.framedata", "empty; expected at least one entry");
  std::stable_sort(p.coords.begin(), p.coords.end(),
                   [](const TrkCoords& a, const TrkCoords& b) { return a.frame < b.frame; });
  for (std::size_t i = 1; i < p.coords.size(); ++i) {
    if (p.coords[i].frame == p.coords[i - 1].frame) {
      r.Fail(p.coords[i].line, "coords.framedata",
             "two entries for frame " + std::to_string(p.coords[i].frame));
    }
  }
}

// The tracks with hand-marked points, in file order.
void ReadTracks(const Reader& r, Node root, TrkProject& p) {
  const std::optional<double> kg_per_unit =
      p.mass_unit.empty() ? std::nullopt : KilogramsPerMassUnit(p.mass_unit);
  const Node tracks = r.Prop(root, "tracks");
  if (!tracks) return;
  int item = 0;
  for (const Node entry : r.Properties(tracks)) {
    const std::string field = "tracks[" + std::to_string(item++) + "]";
    const Node obj = r.ObjectOf(entry);
    if (!obj) continue;
    const Node points = r.Prop(obj, "framedata");
    const std::string kind = r.ShortClass(obj);
    // Only tracks marked as points (PointMass and its kin); tapes, axes and
    // derived tracks (centre of mass) carry no hand marks of a position.
    if (!points || kind == "TapeMeasure" || kind == "CoordAxes" || kind == "Protractor") continue;
    TrkTrack t;
    t.kind = kind;
    t.line = r.Line(obj);
    if (const Node name = r.Prop(obj, "name")) t.name = Trim(r.Text(name));
    t.mass = r.OptionalNumber(obj, "mass", field + ".mass");
    if (t.mass && kg_per_unit) t.mass_kg = *t.mass * *kg_per_unit;
    for (const Node pe : r.Properties(points)) {
      const std::string pfield = field + ".framedata" + r.NameOf(pe);
      const Node fd = r.ObjectOf(pe);
      if (!fd) continue;  // Tracker writes null entries for unmarked frames
      // Frames with a FrameData but no position (e.g. only a step marker) are not points.
      if (!r.Prop(fd, "x") && !r.Prop(fd, "y")) continue;
      TrkPoint pt;
      pt.frame = r.Index(pe, pfield);
      pt.line = r.Line(pe);
      pt.x_px = r.Number(fd, "x", pfield + ".x");
      pt.y_px = r.Number(fd, "y", pfield + ".y");
      t.points.push_back(pt);
    }
    std::stable_sort(t.points.begin(), t.points.end(),
                     [](const TrkPoint& a, const TrkPoint& b) { return a.frame < b.frame; });
    if (!t.points.empty()) p.tracks.push_back(std::move(t));
  }
}

}  // namespace

TrkProject ParseTrk(const std::string& xml_text, const std::string& source_name,
                    const TrkOptions& options) {
  options.Check();
  if (xml_text.size() > kMaxTrkBytes) TooLarge(source_name, xml_text.size());
  const XmlDocument doc(xml_text, source_name);
  const Reader r(doc, source_name);
  const Node root = doc.root();
  if (!r.Is(root, "object") || r.ShortClass(root) != "TrackerPanel") {
    r.Fail(r.Line(root), "", "not a Tracker project: the root is not a TrackerPanel object");
  }
  TrkProject p;
  p.source = source_name;
  p.width_px = r.OptionalNumber(root, "width", "width").value_or(0.0);
  p.height_px = r.OptionalNumber(root, "height", "height").value_or(0.0);
  ReadClip(r, root, p);
  ReadUnits(r, root, options, p);
  ReadCoords(r, root, p);
  ReadTracks(r, root, p);
  return p;
}

}  // namespace crashlab::video
