// Reader for Tracker projects (.trk, the XML files of Open Source Physics'
// Tracker video-analysis tool): clip settings, the image coordinate system
// (calibration), and every point-mass track's hand-marked positions.
//
// Tracker's coordinate system, per frame: an origin (xorigin, yorigin) in image
// pixels, an angle (degrees in the file; the world x axis turned that far
// counter-clockwise *as seen on screen*) and a scale (xscale, yscale: pixels per
// length unit). Tracker's world y axis points up the screen while image v points
// down, so
//   image = origin + R(-angle) * diag(xscale, -yscale) * world      (v down)
//   world = diag(1/xscale, -1/yscale) * R(angle) * (image - origin)
// where R is the usual counter-clockwise rotation in (u, v) numbers. crashlab
// converts the world units to metres with the project's length unit.
//
// The length unit: Tracker 5+ files name it (`length_unit`); older files name
// none, and then the caller must supply it (TrkOptions::length_unit, the CLI's
// --trk-unit). crashlab never guesses it: LoadTrk throws without one.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "video/geometry.h"

namespace crashlab::video {

// Tracker's image coordinates are continuous with (0, 0) at the top-left
// *corner* of the image (Java 2D: pixel i covers [i, i+1)); OpenCV's put integer
// values at pixel *centres*. So opencv_px = tracker_px - kTrackerPixelOffsetPx.
// TrkPoint and TrkProject keep Tracker's convention; CameraFromTrk converts.
inline constexpr double kTrackerPixelOffsetPx = 0.5;

struct TrkOptions {
  // Length unit of the project's world coordinates ("m", "cm", "mm", "km",
  // "in", "ft", "yd"), required when the file names none. When the file names
  // one too, the two must agree.
  std::string length_unit;
  // Mass unit ("kg", "g", "mg"), needed only for TrkTrack::mass_kg when the file
  // names none; same agreement rule.
  std::string mass_unit;

  // Throws core::InputError (field "length_unit" / "mass_unit") for an unknown unit.
  void Check() const;
};

// Tracker's calibration at one frame (the file's units).
struct TrkCoords {
  int frame = 0;  // first frame this entry applies to
  double xorigin_px = 0.0;
  double yorigin_px = 0.0;
  double angle_rad = 0.0;  // counter-clockwise on screen
  double xscale_px_per_unit = 1.0;
  double yscale_px_per_unit = 1.0;
  int line = 0;  // line in the .trk
};

struct TrkPoint {
  int frame = 0;      // video frame index (0-based, as in Tracker)
  double x_px = 0.0;  // image column, Tracker's convention (see kTrackerPixelOffsetPx)
  double y_px = 0.0;  // image row, down, Tracker's convention
  int line = 0;
};

struct TrkTrack {
  std::string name;               // "blue puck"
  std::string kind;               // Tracker class without package: "PointMass"
  std::optional<double> mass;     // in the project's mass unit
  std::optional<double> mass_kg;  // when the mass unit is known
  std::vector<TrkPoint> points;   // sorted by frame
  int line = 0;
};

struct TrkProject {
  std::string source;      // the .trk path, for messages
  std::string video_path;  // as written in the file (relative to the .trk's folder)
  double width_px = 0.0;   // image size recorded by Tracker (0 when absent)
  double height_px = 0.0;
  int start_frame = 0;
  int step_size = 1;
  int step_count = 0;
  double start_time_s = 0.0;
  double delta_t_s = 0.0;   // frame interval Tracker assumes (its clip control)
  std::string length_unit;  // resolved (file or options)
  double metres_per_unit = 1.0;
  std::string mass_unit;          // resolved, may be empty
  std::vector<TrkCoords> coords;  // sorted by frame, at least one
  std::vector<TrkTrack> tracks;   // tracks with hand-marked points, in file order

  // The calibration in force at `frame`: the last entry at or before it (the
  // first entry for earlier frames).
  const TrkCoords& CoordsAt(int frame) const;
  // Image pixel (Tracker's convention) -> floor metres at `frame` (see the
  // header comment).
  Point2 FloorFromImage(int frame, Point2 image_px) const;
  // Floor metres -> image pixel at `frame`.
  Point2 ImageFromFloor(int frame, Point2 floor_m) const;
  // The track named `name`, or nullptr.
  const TrkTrack* FindTrack(const std::string& name) const;
  // Factors {x, y} from this project's image coordinates to those of a video
  // `width` x `height` pixels. Tracker records the frame size it calibrated
  // and marked on (width_px, height_px); a clip re-encoded at another size
  // (resized, e.g. to a multiple of 16 pixels) shows the same scene scaled,
  // so its pixel (corner convention) is the project's times these. {1, 1}
  // when the project records no size or the sizes agree.
  Point2 ScaleToVideo(int video_width_px, int video_height_px) const;
};

// Metres per unit for a length unit name, or nullopt if unknown.
std::optional<double> MetresPerLengthUnit(const std::string& unit);
// Kilograms per unit for a mass unit name, or nullopt if unknown.
std::optional<double> KilogramsPerMassUnit(const std::string& unit);

// The largest .trk read: a project is text, a few numbers per marked frame;
// anything larger is refused before it is parsed (the file comes from
// someone else's machine).
inline constexpr std::size_t kMaxTrkBytes = std::size_t{64} << 20;  // 64 MiB

// Reads a .trk file. Throws core::InputError naming the file, line and field
// for unreadable or malformed XML (including binary data, and a document type
// declaration's entities: they are never expanded, and a reference to one is
// malformed), a file larger than kMaxTrkBytes, a file that is not a Tracker
// project, a missing or non-numeric required value (the coordinate system,
// delta_t), a non-positive scale, or a missing / conflicting length unit.
TrkProject LoadTrk(const std::string& path, const TrkOptions& options = {});
// The same from text; `source_name` is used in error messages.
TrkProject ParseTrk(const std::string& xml_text, const std::string& source_name,
                    const TrkOptions& options = {});

}  // namespace crashlab::video
