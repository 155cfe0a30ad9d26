#include "video/trk_export.h"

#include <cstdio>
#include <pugixml.hpp>
#include <sstream>

#include "core/error.h"

namespace crashlab::video {
namespace {

pugi::xml_node Property(pugi::xml_node parent, const char* name, const char* type) {
  pugi::xml_node p = parent.append_child("property");
  p.append_attribute("name") = name;
  p.append_attribute("type") = type;
  return p;
}

void Value(pugi::xml_node parent, const char* name, const char* type, const std::string& text) {
  Property(parent, name, type).text() = text.c_str();
}

std::string Number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// Tracker's colours for the added tracks, one per vehicle, in turn.
constexpr int kColours[][3] = {{255, 128, 0}, {0, 160, 255}, {200, 0, 200}, {0, 180, 0}};

}  // namespace

std::string TrkWithTracks(const std::string& xml_text, const std::string& source,
                          const TrkProject& project, const std::vector<std::string>& names,
                          const TrackResult& result, int video_width_px, int video_height_px,
                          const std::string& video_path) {
  pugi::xml_document doc;
  // The text was checked by ParseTrk (no document type, no entities).
  if (!doc.load_buffer(xml_text.data(), xml_text.size(), pugi::parse_default,
                       pugi::encoding_utf8)) {
    throw core::InputError(source, 0, "", "cannot read the project to copy it");
  }
  pugi::xml_node root = doc.document_element();
  pugi::xml_node tracks;
  for (pugi::xml_node p : root.children("property")) {
    if (std::string(p.attribute("name").value()) == "tracks") tracks = p;
  }
  if (!tracks) {
    tracks = root.append_child("property");
    tracks.append_attribute("name") = "tracks";
    tracks.append_attribute("type") = "collection";
    tracks.append_attribute("class") = "java.util.ArrayList";
  }
  if (!video_path.empty()) {
    for (pugi::xpath_node n :
         root.select_nodes("property[@name='videoclip']/object/property[@name='video']/object/"
                           "property[@name='path']")) {
      n.node().text() = video_path.c_str();
    }
  }
  const Point2 scale = project.ScaleToVideo(video_width_px, video_height_px);
  for (std::size_t k = 0; k < names.size(); ++k) {
    pugi::xml_node item = Property(tracks, "item", "object");
    pugi::xml_node pm = item.append_child("object");
    pm.append_attribute("class") = "org.opensourcephysics.cabrillo.tracker.PointMass";
    Value(pm, "name", "string", "crashlab " + names[k]);
    pugi::xml_node colour = Property(pm, "color", "object").append_child("object");
    colour.append_attribute("class") = "java.awt.Color";
    const int* c = kColours[k % 4];
    Value(colour, "red", "int", std::to_string(c[0]));
    Value(colour, "green", "int", std::to_string(c[1]));
    Value(colour, "blue", "int", std::to_string(c[2]));
    Value(colour, "alpha", "int", "255");
    Value(pm, "footprint", "string", "Footprint.Circle");
    Value(pm, "visible", "boolean", "true");
    Value(pm, "trail", "boolean", "true");
    pugi::xml_node frames = Property(pm, "framedata", "array");
    frames.append_attribute("class") =
        "[Lorg.opensourcephysics.cabrillo.tracker.PointMass$FrameData;";
    for (const Detection& d : result.points) {
      if (d.vehicle != static_cast<int>(k) || !d.found()) continue;
      pugi::xml_node fd = Property(frames, ("[" + std::to_string(d.frame) + "]").c_str(), "object")
                              .append_child("object");
      fd.append_attribute("class") = "org.opensourcephysics.cabrillo.tracker.PointMass$FrameData";
      Value(fd, "x", "double", Number((d.u_px + kTrackerPixelOffsetPx) / scale.x));
      Value(fd, "y", "double", Number((d.v_px + kTrackerPixelOffsetPx) / scale.y));
    }
  }
  std::ostringstream out;
  doc.save(out, "    ", pugi::format_default, pugi::encoding_utf8);
  return out.str();
}

}  // namespace crashlab::video
