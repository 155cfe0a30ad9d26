#include "video/trk.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "video/xml_lite.h"

namespace crashlab::video {
namespace {

using xml::Element;

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::string NameOf(const Element& e) {
  const std::string* n = e.Attribute("name");
  return n ? *n : "";
}

// Direct child <property name="...">, or nullptr.
const Element* Prop(const Element* parent, const std::string& name) {
  if (parent == nullptr) return nullptr;
  for (const auto& c : parent->children) {
    if (c->name == "property" && NameOf(*c) == name) return c.get();
  }
  return nullptr;
}

// The <object> inside an object-typed property, or nullptr.
const Element* ObjectOf(const Element* prop) {
  if (prop == nullptr) return nullptr;
  for (const auto& c : prop->children) {
    if (c->name == "object") return c.get();
  }
  return nullptr;
}

std::string ShortClass(const Element& object) {
  const std::string* cls = object.Attribute("class");
  if (cls == nullptr) return "";
  const auto dot = cls->find_last_of(".$");
  return dot == std::string::npos ? *cls : cls->substr(dot + 1);
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(int line, const std::string& field, const std::string& message) const {
    throw core::InputError(source_, line, field, message);
  }

  double Number(const Element* parent, const std::string& name, const std::string& field) const {
    const Element* p = Prop(parent, name);
    if (p == nullptr) Fail(parent ? parent->line : 0, field, "missing; expected a number");
    const std::string text = Trim(p->text);
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
      Fail(p->line, field, "expected a finite number, got '" + text + "'");
    }
    return v;
  }

  std::optional<double> OptionalNumber(const Element* parent, const std::string& name,
                                       const std::string& field) const {
    if (Prop(parent, name) == nullptr) return std::nullopt;
    return Number(parent, name, field);
  }

  int Integer(const Element* parent, const std::string& name, const std::string& field,
              std::optional<int> fallback) const {
    if (Prop(parent, name) == nullptr && fallback) return *fallback;
    const double v = Number(parent, name, field);
    if (v != std::floor(v) || std::fabs(v) > 1e9) {
      Fail(Prop(parent, name)->line, field, "expected an integer");
    }
    return static_cast<int>(v);
  }

  // "[17]" -> 17
  int Index(const Element& prop, const std::string& field) const {
    const std::string n = NameOf(prop);
    if (n.size() < 3 || n.front() != '[' || n.back() != ']') {
      Fail(prop.line, field, "expected an array entry named [N], got '" + n + "'");
    }
    const std::string digits = n.substr(1, n.size() - 2);
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) {
      Fail(prop.line, field, "expected an array entry named [N], got '" + n + "'");
    }
    return std::stoi(digits);
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError(path, 0, "", "cannot open the Tracker project for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw core::InputError(path, 0, "", "cannot read the Tracker project");
  return s.str();
}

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
  return ParseTrk(ReadWholeFile(path), path, options);
}

TrkProject ParseTrk(const std::string& xml_text, const std::string& source_name,
                    const TrkOptions& options) {
  options.Check();
  const Reader r(source_name);
  const auto root = xml::Parse(xml_text, source_name);
  if (root->name != "object" || ShortClass(*root) != "TrackerPanel") {
    r.Fail(root->line, "", "not a Tracker project: the root is not a TrackerPanel object");
  }
  TrkProject p;
  p.source = source_name;
  p.width_px = r.OptionalNumber(root.get(), "width", "width").value_or(0.0);
  p.height_px = r.OptionalNumber(root.get(), "height", "height").value_or(0.0);

  // Clip settings.
  const Element* clip = ObjectOf(Prop(root.get(), "videoclip"));
  if (clip == nullptr) r.Fail(root->line, "videoclip", "missing; expected the video clip settings");
  if (const Element* video = ObjectOf(Prop(clip, "video"))) {
    if (const Element* path = Prop(video, "path")) p.video_path = Trim(path->text);
  }
  p.start_frame = r.Integer(clip, "startframe", "videoclip.startframe", 0);
  p.step_size = r.Integer(clip, "stepsize", "videoclip.stepsize", 1);
  p.step_count = r.Integer(clip, "stepcount", "videoclip.stepcount", 0);
  p.start_time_s =
      r.OptionalNumber(clip, "starttime", "videoclip.starttime").value_or(0.0) / 1000.0;
  if (p.start_frame < 0)
    r.Fail(Prop(clip, "startframe")->line, "videoclip.startframe", "expected >= 0");
  if (p.step_size < 1) r.Fail(Prop(clip, "stepsize")->line, "videoclip.stepsize", "expected >= 1");
  const Element* control = ObjectOf(Prop(root.get(), "clipcontrol"));
  if (control == nullptr)
    r.Fail(root->line, "clipcontrol", "missing; expected the clip control (delta_t)");
  p.delta_t_s = r.Number(control, "delta_t", "clipcontrol.delta_t") / 1000.0;
  if (!(p.delta_t_s > 0.0))
    r.Fail(Prop(control, "delta_t")->line, "clipcontrol.delta_t", "expected > 0 ms");

  // Units.
  const Element* length_unit = Prop(root.get(), "length_unit");
  const Element* mass_unit = Prop(root.get(), "mass_unit");
  const std::string file_length = length_unit ? Trim(length_unit->text) : "";
  const std::string file_mass = mass_unit ? Trim(mass_unit->text) : "";
  if (!file_length.empty() && !MetresPerLengthUnit(file_length)) {
    r.Fail(length_unit->line, "length_unit", "unknown length unit '" + file_length + "'");
  }
  if (!file_mass.empty() && !KilogramsPerMassUnit(file_mass)) {
    r.Fail(mass_unit->line, "mass_unit", "unknown mass unit '" + file_mass + "'");
  }
  p.length_unit = ResolveUnit(r, file_length, length_unit ? length_unit->line : 0,
                              options.length_unit, "length_unit", "--trk-unit");
  if (p.length_unit.empty()) {
    r.Fail(0, "length_unit",
           "the project names no length unit (Tracker before 5.0 did not record it); pass it, "
           "e.g. --trk-unit cm");
  }
  p.metres_per_unit = *MetresPerLengthUnit(p.length_unit);
  p.mass_unit = ResolveUnit(r, file_mass, mass_unit ? mass_unit->line : 0, options.mass_unit,
                            "mass_unit", "--trk-mass-unit");

  // Coordinate system.
  const Element* coords = ObjectOf(Prop(root.get(), "coords"));
  if (coords == nullptr) r.Fail(root->line, "coords", "missing; expected the coordinate system");
  const Element* frames = Prop(coords, "framedata");
  if (frames == nullptr)
    r.Fail(coords->line, "coords.framedata", "missing; expected the calibration");
  for (const auto& entry : frames->children) {
    if (entry->name != "property") continue;
    const std::string field = "coords.framedata" + NameOf(*entry);
    const Element* fd = ObjectOf(entry.get());
    if (fd == nullptr) r.Fail(entry->line, field, "expected a FrameData object");
    TrkCoords c;
    c.frame = r.Index(*entry, field);
    c.line = entry->line;
    c.xorigin_px = r.Number(fd, "xorigin", field + ".xorigin");
    c.yorigin_px = r.Number(fd, "yorigin", field + ".yorigin");
    c.angle_rad = r.Number(fd, "angle", field + ".angle") * M_PI / 180.0;
    c.xscale_px_per_unit = r.Number(fd, "xscale", field + ".xscale");
    c.yscale_px_per_unit = r.Number(fd, "yscale", field + ".yscale");
    if (!(c.xscale_px_per_unit > 0.0))
      r.Fail(Prop(fd, "xscale")->line, field + ".xscale", "expected > 0");
    if (!(c.yscale_px_per_unit > 0.0))
      r.Fail(Prop(fd, "yscale")->line, field + ".yscale", "expected > 0");
    p.coords.push_back(c);
  }
  if (p.coords.empty())
    r.Fail(frames->line, "coords.framedata", "empty; expected at least one entry");
  std::stable_sort(p.coords.begin(), p.coords.end(),
                   [](const TrkCoords& a, const TrkCoords& b) { return a.frame < b.frame; });
  for (std::size_t i = 1; i < p.coords.size(); ++i) {
    if (p.coords[i].frame == p.coords[i - 1].frame) {
      r.Fail(p.coords[i].line, "coords.framedata",
             "two entries for frame " + std::to_string(p.coords[i].frame));
    }
  }

  // Tracks with hand-marked points.
  const std::optional<double> kg_per_unit =
      p.mass_unit.empty() ? std::nullopt : KilogramsPerMassUnit(p.mass_unit);
  if (const Element* tracks = Prop(root.get(), "tracks")) {
    int item = 0;
    for (const auto& entry : tracks->children) {
      if (entry->name != "property") continue;
      const std::string field = "tracks[" + std::to_string(item++) + "]";
      const Element* obj = ObjectOf(entry.get());
      if (obj == nullptr) continue;
      const Element* points = Prop(obj, "framedata");
      const std::string kind = ShortClass(*obj);
      // Only tracks marked as points (PointMass and its kin); tapes, axes and
      // derived tracks (centre of mass) carry no hand marks of a position.
      if (points == nullptr || kind == "TapeMeasure" || kind == "CoordAxes" || kind == "Protractor")
        continue;
      TrkTrack t;
      t.kind = kind;
      t.line = obj->line;
      if (const Element* name = Prop(obj, "name")) t.name = Trim(name->text);
      t.mass = r.OptionalNumber(obj, "mass", field + ".mass");
      if (t.mass && kg_per_unit) t.mass_kg = *t.mass * *kg_per_unit;
      for (const auto& pe : points->children) {
        if (pe->name != "property") continue;
        const std::string pfield = field + ".framedata" + NameOf(*pe);
        const Element* fd = ObjectOf(pe.get());
        if (fd == nullptr) continue;  // Tracker writes null entries for unmarked frames
        // Frames with a FrameData but no position (e.g. only a step marker) are not points.
        if (Prop(fd, "x") == nullptr && Prop(fd, "y") == nullptr) continue;
        TrkPoint pt;
        pt.frame = r.Index(*pe, pfield);
        pt.line = pe->line;
        pt.x_px = r.Number(fd, "x", pfield + ".x");
        pt.y_px = r.Number(fd, "y", pfield + ".y");
        t.points.push_back(pt);
      }
      std::stable_sort(t.points.begin(), t.points.end(),
                       [](const TrkPoint& a, const TrkPoint& b) { return a.frame < b.frame; });
      if (!t.points.empty()) p.tracks.push_back(std::move(t));
    }
  }
  return p;
}

}  // namespace crashlab::video
