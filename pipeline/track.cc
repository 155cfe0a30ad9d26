#include "pipeline/track.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <system_error>
#include <tuple>
#include <utility>

#include "core/error.h"
#include "core/input_file.h"
#include "core/output_dir.h"
#include "core/units.h"
#include "video/camera.h"
#include "video/marks_frame.h"
#include "video/trk.h"
#include "video/trk_export.h"
#include "video/trz.h"

namespace crashlab::pipeline {
namespace {

// The highest ArUco id of the tracker's dictionary (DICT_4X4_50).
constexpr int kMaxArucoId = 49;

video::TrackMode ParseMode(const std::string& mode) {
  if (mode == "motion") return video::TrackMode::kMotion;
  if (mode == "aruco") return video::TrackMode::kAruco;
  if (mode == "appearance") return video::TrackMode::kAppearance;
  return video::TrackMode::kColor;
}

bool IsTrkPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".trk";
}

// The clip a Tracker project names, relative to the project's folder.
// Throws core::InputError naming the project when it names none, or one
// that is not there.
video::ClipSource ClipOfProject(const video::TrkProject& project, const std::string& trk_path) {
  if (project.video_path.empty()) {
    throw core::InputError(trk_path, 0, "videoclip.path", "the project names no clip");
  }
  const std::filesystem::path named(project.video_path);
  const std::filesystem::path path =
      named.is_absolute() ? named : std::filesystem::path(trk_path).parent_path() / named;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw core::InputError(trk_path, 0, "videoclip.path",
                           "the project names the clip '" + project.video_path +
                               "', which is not there (" + path.string() + ")");
  }
  video::ClipSource clip(path.string());
  clip.frame_interval_s = project.delta_t_s;
  clip.interval_from = "the .trk's frame interval";
  return clip;
}

// --mode auto: ArUco when every vehicle has its own id, colour when every
// vehicle has its own colour, else appearance (look-alikes). The mode's name
// and why.
std::pair<std::string, std::string> ChooseMode(const std::vector<core::VehicleSpec>& specs) {
  bool ids = true, colours = true;
  std::string shared;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    ids = ids && specs[i].marker.aruco_id >= 0 && specs[i].marker.aruco_id <= kMaxArucoId;
    colours = colours && !specs[i].marker.color.empty();
    for (std::size_t j = 0; j < i; ++j) {
      ids = ids && specs[j].marker.aruco_id != specs[i].marker.aruco_id;
      if (!specs[i].marker.color.empty() && specs[j].marker.color == specs[i].marker.color) {
        colours = false;
        shared = "'" + specs[j].name + "' and '" + specs[i].name + "' share the colour " +
                 specs[i].marker.color;
      }
    }
  }
  if (ids) return {"aruco", "every vehicle has an ArUco id of its own"};
  if (colours) return {"color", "every vehicle has a marker colour of its own"};
  if (!shared.empty()) return {"appearance", shared + ": look-alikes, followed by their looks"};
  return {"appearance",
          "not every vehicle has a marker colour: look-alikes, followed by their "
          "looks"};
}

// A vehicle's size in the image: its larger side at the image's centre [px].
double SizeInImage(const core::VehicleSpec& v, const video::FloorMapping& floor) {
  return floor.SizeInImage(std::max(v.length_m, v.width_m));
}

// The project's track that starts each vehicle: --init-from-trk's
// VEHICLE=TRACK pairs, else the track of the vehicle's own name (nullptr:
// none). Throws core::InputError naming --init-from-trk for a malformed
// pair, an unknown vehicle, a vehicle given twice, or a track the project
// lacks (naming the tracks it has).
std::vector<const video::TrkTrack*> TracksOfVehicles(const TrackOptions& options,
                                                     const std::vector<core::VehicleSpec>& specs,
                                                     const video::TrkProject& trk) {
  std::string marked;
  for (const video::TrkTrack& t : trk.tracks) {
    if (!t.points.empty()) marked += (marked.empty() ? "'" : ", '") + t.name + "'";
  }
  if (marked.empty()) marked = "none";
  std::vector<const video::TrkTrack*> tracks(specs.size(), nullptr);
  if (options.init_from_trk_tracks.empty()) {
    for (std::size_t k = 0; k < specs.size(); ++k) tracks[k] = trk.FindTrack(specs[k].name);
    if (options.init_from_trk &&
        std::none_of(tracks.begin(), tracks.end(),
                     [](const video::TrkTrack* t) { return t && !t->points.empty(); })) {
      throw core::InputError(trk.source, 0, "--init-from-trk",
                             "the project has no marked track named like a vehicle (its marked "
                             "tracks: " +
                                 marked +
                                 "; name the vehicles after them, or map them: "
                                 "--init-from-trk 'VEHICLE=TRACK')");
    }
    return tracks;
  }
  for (const std::string& pair : options.init_from_trk_tracks) {
    const std::size_t eq = pair.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == pair.size()) {
      throw core::InputError("", 0, "--init-from-trk",
                             "expected VEHICLE=TRACK (a vehicle of the file, a track of the "
                             "project), got '" +
                                 pair + "'");
    }
    const std::string vehicle = pair.substr(0, eq), track = pair.substr(eq + 1);
    const auto k = std::find_if(specs.begin(), specs.end(),
                                [&](const core::VehicleSpec& v) { return v.name == vehicle; }) -
                   specs.begin();
    if (k == static_cast<long>(specs.size())) {
      throw core::InputError("", 0, "--init-from-trk",
                             "no vehicle named '" + vehicle + "' in the file");
    }
    if (tracks[static_cast<std::size_t>(k)]) {
      throw core::InputError("", 0, "--init-from-trk", "vehicle '" + vehicle + "' is given twice");
    }
    const video::TrkTrack* t = trk.FindTrack(track);
    if (!t || t->points.empty()) {
      throw core::InputError(trk.source, 0, "--init-from-trk",
                             "the project has no marked track named '" + track +
                                 "' (its marked tracks: " + marked + ")");
    }
    tracks[static_cast<std::size_t>(k)] = t;
  }
  return tracks;
}

// Appearance mode: the vehicles not started by --init start at the first
// hand mark of their track (TracksOfVehicles): by default only a track
// marked from frame 0, with --init-from-trk any; a note says which.
void StartsFromMarks(const TrackOptions& options, const std::vector<core::VehicleSpec>& specs,
                     const video::TrkProject& trk, const video::ClipInfo& info,
                     video::TrackerOptions& tracker, std::vector<std::string>& notes) {
  const std::vector<const video::TrkTrack*> tracks = TracksOfVehicles(options, specs, trk);
  const video::Point2 scale = trk.ScaleToVideo(info.width_px, info.height_px);
  const auto pixel = [&](const video::TrkPoint& p) {
    return video::Point2{scale.x * p.x_px - video::kTrackerPixelOffsetPx,
                         scale.y * p.y_px - video::kTrackerPixelOffsetPx};
  };
  tracker.identity_marks_px.assign(specs.size(), {});
  std::string which;
  int unmatched = 0;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    if (tracker.start_px[k]) continue;
    const video::TrkTrack* track = tracks[k];
    if (!track || track->points.empty()) {
      ++unmatched;
      continue;
    }
    const video::TrkPoint& p = track->points.front();
    if (p.frame != 0 && !options.init_from_trk) {
      // Marked from frame 0 only starts it by default; its marks still say
      // which look-alike it is.
      for (const video::TrkPoint& q : track->points) {
        tracker.identity_marks_px[k].push_back({q.frame, pixel(q)});
      }
      continue;
    }
    tracker.start_px[k] = pixel(p);
    tracker.start_frame[k] = p.frame;
    which += (which.empty() ? "" : ", ") + specs[k].name +
             (track->name == specs[k].name ? "" : " ('" + track->name + "')") + " (frame " +
             std::to_string(p.frame) + ")";
  }
  if (which.empty()) return;
  notes.push_back(
      "appearance mode: " + which +
      " started at the first hand mark of its track in the project, as a "
      "click in Tracker starts its autotracker (that point is followed; every later "
      "position is tracked)" +
      (options.init_from_trk && unmatched > 0
           ? "; no track for " + std::to_string(unmatched) + " vehicle(s), found automatically"
           : std::string()));
}

// Appearance mode's start pixels and frames, in the vehicles' order: --init
// NAME:u,v[@FRAME], then (with --init-from-trk, or by default when the
// project has tracks of the vehicles' names marked from frame 0) the first
// hand mark of the project's track of that name. Throws core::InputError
// naming --init for a malformed entry, an unknown name, a vehicle given twice,
// a pixel outside the frame or a frame outside the clip.
void StartPixels(const TrackOptions& options, const std::vector<core::VehicleSpec>& specs,
                 const std::optional<video::TrkProject>& trk, const video::ClipInfo& info,
                 video::TrackerOptions& tracker, std::vector<std::string>& notes) {
  std::vector<std::optional<video::Point2>>& start = tracker.start_px;
  std::vector<int>& frame = tracker.start_frame;
  start.assign(specs.size(), std::nullopt);
  frame.assign(specs.size(), 0);
  const auto index_of = [&](const std::string& name) -> long {
    for (std::size_t k = 0; k < specs.size(); ++k) {
      if (specs[k].name == name) return static_cast<long>(k);
    }
    return -1;
  };
  for (const std::string& entry : options.init) {
    const std::size_t colon = entry.rfind(':');
    double u = 0, v = 0;
    int f = 0, used = 0;
    const char* rest = colon == std::string::npos ? "" : entry.c_str() + colon + 1;
    const int got = std::sscanf(rest, "%lf,%lf%n@%d%n", &u, &v, &used, &f, &used);
    if (colon == std::string::npos || got < 2 || rest[used] != '\0' ||
        (got == 2 && std::string(rest).find('@') != std::string::npos)) {
      throw core::InputError("", 0, "--init",
                             "expected NAME:u,v or NAME:u,v@FRAME (pixels; the frame 0-based), "
                             "got '" +
                                 entry + "'");
    }
    const long k = index_of(entry.substr(0, colon));
    if (k < 0) {
      throw core::InputError("", 0, "--init",
                             "no vehicle named '" + entry.substr(0, colon) + "' in the file");
    }
    if (start[static_cast<std::size_t>(k)]) {
      throw core::InputError("", 0, "--init",
                             "vehicle '" + entry.substr(0, colon) + "' is given twice");
    }
    if (!(u >= 0 && v >= 0 && u <= info.width_px - 1 && v <= info.height_px - 1)) {
      throw core::InputError("", 0, "--init",
                             "'" + entry + "' lies outside the " + std::to_string(info.width_px) +
                                 "x" + std::to_string(info.height_px) + " frame");
    }
    if (f < 0 || (info.frames > 0 && f >= info.frames)) {
      throw core::InputError("", 0, "--init",
                             "'" + entry + "': frame " + std::to_string(f) +
                                 " is outside the clip (frames 0-" +
                                 std::to_string(info.frames - 1) + ")");
    }
    start[static_cast<std::size_t>(k)] = video::Point2{u, v};
    frame[static_cast<std::size_t>(k)] = f;
  }
  if (!trk) {
    if (options.init_from_trk) {
      throw core::InputError("", 0, "--init-from-trk", "needs a Tracker project (--trk or .trz)");
    }
    return;
  }
  StartsFromMarks(options, specs, *trk, info, tracker, notes);
}

// Appearance mode: each vehicle's size as measured in the picture beside
// the one stated (a note), and a warning where they differ by more than
// kSizeWarnShare.
constexpr double kSizeWarnShare = 0.25;
void MeasuredSizes(const std::vector<core::VehicleSpec>& specs,
                   const std::vector<video::VehicleToTrack>& vehicles, TrackOutput& output) {
  const video::TrackSummary& s = output.result.summary;
  std::string sizes;
  for (std::size_t k = 0; k < vehicles.size() && k < s.measured_size_px.size(); ++k) {
    const double stated_m = std::max(specs[k].length_m, specs[k].width_m);
    if (!(s.measured_size_px[k] > 0.0) || !(vehicles[k].size_px > 0.0)) continue;
    const double measured_m = stated_m * s.measured_size_px[k] / vehicles[k].size_px;
    // A robot's colour is its cap, smaller than the robot: only a region
    // larger than the robot is doubtful.
    const bool cap = specs[k].body == core::BodyKind::kRobot && vehicles[k].color.has_value();
    char buf[300];
    std::snprintf(buf, sizeof buf, "%s%s: %s%.3f m across in the picture, %.3f m stated",
                  sizes.empty() ? "" : "; ", specs[k].name.c_str(), cap ? "its cap " : "",
                  measured_m, stated_m);
    sizes += buf;
    if (cap ? measured_m > (1.0 + kSizeWarnShare) * stated_m
            : std::fabs(measured_m / stated_m - 1.0) > kSizeWarnShare) {
      std::snprintf(buf, sizeof buf,
                    "vehicle '%s' measures %.3f m across in the picture but %.3f m is stated "
                    "(%+.0f %%): check its size in the vehicles file, or whether the tracker "
                    "follows the right object (--overlay)",
                    specs[k].name.c_str(), measured_m, stated_m,
                    100.0 * (measured_m / stated_m - 1.0));
      output.warnings.push_back(buf);
    }
  }
  if (!sizes.empty()) output.notes.push_back("sizes measured in the picture: " + sizes);
}

// Appearance mode: how look-alikes found automatically were told apart
// (TrackNaming), a note; a warning where those named by position differ in
// mass or size, since then a name on the wrong object changes the answer
// and nothing in the footage says which is which.
void LookAlikeNames(const std::vector<core::VehicleSpec>& specs,
                    const std::vector<video::VehicleToTrack>& vehicles, TrackOutput& output) {
  const video::TrackSummary& s = output.result.summary;
  const std::size_t n = vehicles.size();
  if (s.naming.size() != n || s.start_frames.size() != n) return;
  using video::TrackNaming;
  std::string by_marks;
  std::vector<bool> done(n, false);
  for (std::size_t k = 0; k < n; ++k) {
    if (s.naming[k] == TrackNaming::kMarks)
      by_marks += (by_marks.empty() ? "" : ", ") + specs[k].name;
    const bool positional =
        s.naming[k] == TrackNaming::kLeftToRight || s.naming[k] == TrackNaming::kOrderSeen;
    if (done[k] || !positional) continue;
    std::vector<std::size_t> group;
    for (std::size_t j = k; j < n; ++j) {
      if (vehicles[j].color == vehicles[k].color && s.naming[j] == s.naming[k]) group.push_back(j);
    }
    if (group.size() < 2) continue;
    std::string where, masses;
    bool differ = false;
    for (std::size_t j : group) {
      done[j] = true;
      const std::size_t row = static_cast<std::size_t>(s.start_frames[j]) * n + j;
      char buf[200];
      if (row < output.result.points.size()) {
        const video::Detection& d = output.result.points[row];
        std::snprintf(buf, sizeof buf, "%s'%s' at (%.0f, %.0f) px in frame %d",
                      where.empty() ? "" : ", ", specs[j].name.c_str(), d.u_px, d.v_px, d.frame);
        where += buf;
      }
      std::snprintf(buf, sizeof buf, "%s%g", masses.empty() ? "" : " and ", specs[j].mass_kg);
      masses += buf;
      const core::VehicleSpec& a = specs[group.front()];
      differ = differ || std::fabs(specs[j].mass_kg / a.mass_kg - 1.0) > 0.01 ||
               std::fabs(specs[j].length_m / a.length_m - 1.0) > 0.05 ||
               std::fabs(specs[j].width_m / a.width_m - 1.0) > 0.05;
    }
    const std::string how =
        s.naming[k] == TrackNaming::kLeftToRight
            ? "named in the file's order from left to right (then top to bottom) in the first "
              "frame where they were all whole"
            : "named in the file's order as each came whole into the picture (they were never "
              "all whole together within a second's frames)";
    if (!differ) {
      output.notes.push_back("look-alikes " + how + ": " + where);
      continue;
    }
    output.warnings.push_back(
        "vehicles of one look (" + where + ") differ in mass (" + masses +
        " kg) or size, but nothing in the footage says which is which: they were " + how +
        ". A name on the wrong object makes every answer about it wrong: check the overlay, "
        "then reorder them in the vehicles file or start each where it is with --init "
        "'NAME:U,V@FRAME'");
  }
  if (!by_marks.empty()) {
    output.notes.push_back("look-alikes " + by_marks +
                           " found automatically, each told from the others by the project's "
                           "hand marks of its track");
  }
}

// A Tracker project's hand marks far from the tracked centres (a median
// over 8 px) where an affine map brings them within half that: the images
// are not the ones it was marked, and calibrated, on (resized or cropped
// since): a warning with the map's scales.
void MarksInAnotherFrame(const video::TrkProject& trk, const video::ClipInfo& info,
                         TrackOutput& output) {
  const std::optional<video::MarksMap> map = video::FitMarksMap(
      video::MarksInVideo(trk, info.width_px, info.height_px), output.result.points, 80.0);
  if (!map || map->median_offset_px < 8.0 || map->rms_px > 0.5 * map->median_offset_px) return;
  const double across = std::hypot(map->ax[0], map->ay[0]);
  const double down = std::hypot(map->ax[1], map->ay[1]);
  char text[600];
  std::snprintf(text, sizeof text,
                "the Tracker project's hand marks lie a median %.0f px from the tracked centres "
                "(%d marks), and an affine map (x%.3f across, x%.3f down) brings them within "
                "%.1f px RMS: its images were resized or cropped after it was marked, so its "
                "calibration, set in that frame, may be off by up to %.0f %% in these images; "
                "check it against a known length",
                map->median_offset_px, map->pairs, across, down, map->rms_px,
                100.0 * std::max(std::abs(across - 1.0), std::abs(down - 1.0)));
  output.warnings.push_back(text);
}

// A vehicle found mostly cut by the picture's edge (more than half of the
// frames it was found in) may be something else at the edge (a sleeve, a
// floor mat of its colour): said, naming it.
void EdgeOnly(TrackOutput& output) {
  for (std::size_t k = 0; k < output.names.size(); ++k) {
    int found = 0, border = 0;
    for (const video::Detection& d : output.result.points) {
      if (d.vehicle != static_cast<int>(k) || !d.found()) continue;
      ++found;
      if (d.quality == video::TrackQuality::kBorder) ++border;
    }
    if (found > 0 && 2 * border > found) {
      output.warnings.push_back("vehicle '" + output.names[k] +
                                "' was found cut by the "
                                "picture's edge in " +
                                std::to_string(border) + " of the " + std::to_string(found) +
                                " frames it was found in: it may be something else at the edge; "
                                "check its description (--overlay)");
    }
  }
}

// Colour mode: a vehicle whose marker region is under a share of its stated
// size across (median over the frames it was found in) may follow a speck of
// its colour, not its marker: said, naming it. A round vehicle (a puck, its
// own colour) is its marker: half; a robot's cap is a third of it or more.
constexpr double kTinyMarkerShareRound = 0.5;
constexpr double kTinyMarkerShare = 0.15;
// ... and over this share, larger than the vehicle.
constexpr double kLargeMarkerShare = 1.35;
void MarkerSizes(const core::VehiclesFile& file, const video::FloorMapping& floor,
                 TrackOutput& output) {
  for (std::size_t k = 0; k < file.vehicles.size(); ++k) {
    std::vector<double> across;
    for (const video::Detection& d : output.result.points) {
      if (d.vehicle == static_cast<int>(k) && d.quality == video::TrackQuality::kOk) {
        across.push_back(2.0 * std::sqrt(d.area_px2 / M_PI));
      }
    }
    const double size_px = SizeInImage(file.vehicles[k], floor);
    if (across.empty() || !(size_px > 0.0)) continue;
    std::nth_element(across.begin(), across.begin() + across.size() / 2, across.end());
    const double median = across[across.size() / 2];
    const core::VehicleSpec& v = file.vehicles[k];
    const bool round = std::min(v.length_m, v.width_m) > 0.8 * std::max(v.length_m, v.width_m);
    if (median > kLargeMarkerShare * size_px) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "vehicle '%s': its marker region is %.1f px across (median of %zu frames), "
                    "%.0f %% of the vehicle's %.0f px: larger than the vehicle, it may follow "
                    "something else of the colour %s (an arm, a floor); check its colour and "
                    "size (--overlay)",
                    v.name.c_str(), median, across.size(), 100.0 * median / size_px, size_px,
                    v.marker.color.c_str());
      output.warnings.push_back(buf);
    } else if (median < (round ? kTinyMarkerShareRound : kTinyMarkerShare) * size_px) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "vehicle '%s': its marker region is only %.1f px across (median of %zu "
                    "frames), %.0f %% of the vehicle's %.0f px: it may follow a speck of the "
                    "colour %s, not its marker; check its colour (--overlay)",
                    file.vehicles[k].name.c_str(), median, across.size(), 100.0 * median / size_px,
                    size_px, file.vehicles[k].marker.color.c_str());
      output.warnings.push_back(buf);
    }
  }
}

// How the clip's pixels lie on the floor: the camera, or else the Tracker
// project; a camera for images of another size is refused.
video::FloorMapping FloorOfTheClip(const TrackOptions& options,
                                   const std::optional<video::Camera>& camera,
                                   const std::optional<video::TrkProject>& trk,
                                   const video::ClipInfo& info) {
  if (!camera) return video::FloorMapping(*trk, info.width_px, info.height_px);
  if (camera->width_px != info.width_px || camera->height_px != info.height_px) {
    throw core::InputError(options.camera, 0, "image_width",
                           "the camera is for " + std::to_string(camera->width_px) + "x" +
                               std::to_string(camera->height_px) + " images but the video is " +
                               std::to_string(info.width_px) + "x" +
                               std::to_string(info.height_px));
  }
  return video::FloorMapping(*camera);
}

struct LoadedVehicles {
  std::vector<video::VehicleToTrack> vehicles;
  std::vector<double> heights_m;  // each vehicle's height_m: its marker's plane
};

// The vehicles to follow, with what `mode` needs of each checked against the
// file (line and field named).
LoadedVehicles VehiclesToTrack(const core::VehiclesFile& file, video::TrackMode mode) {
  const std::vector<core::VehicleSpec>& specs = file.vehicles;
  LoadedVehicles out;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const core::VehicleSpec& v = specs[i];
    const std::string field = "vehicles[" + std::to_string(i) + "].marker.color";
    video::VehicleToTrack t;
    t.name = v.name;
    t.aruco_id = v.marker.aruco_id;
    if (!v.marker.color.empty()) {
      t.color = video::ParseMarkerColor(v.marker.color);
      if (!t.color) {
        throw core::InputError(
            file.path, v.source_line, field,
            "unknown colour '" + v.marker.color +
                "'; expected red, orange, yellow, green, cyan, blue, purple, magenta, pink or "
                "hsv(H1-H2, S1-S2, V1-V2) (hue in degrees, saturation and value 0-1)");
      }
    } else if (mode == video::TrackMode::kColor) {
      throw core::InputError(file.path, v.source_line, field,
                             "vehicle '" + v.name +
                                 "' has no marker colour; --mode color needs one per vehicle "
                                 "(or use --mode appearance)");
    }
    if (mode == video::TrackMode::kColor) {
      for (std::size_t j = 0; j < i; ++j) {
        if (specs[j].marker.color == v.marker.color) {
          throw core::InputError(file.path, v.source_line, field,
                                 "vehicles '" + specs[j].name + "' and '" + v.name +
                                     "' share the colour '" + v.marker.color +
                                     "'; --mode color tells vehicles apart by colour (use "
                                     "--mode appearance for look-alike vehicles)");
        }
      }
    }
    if (mode == video::TrackMode::kAruco) {
      const std::string id_field = "vehicles[" + std::to_string(i) + "].marker.aruco_id";
      if (v.marker.aruco_id < 0 || v.marker.aruco_id > kMaxArucoId) {
        throw core::InputError(file.path, v.source_line, id_field,
                               "vehicle '" + v.name +
                                   "' has no ArUco id; --mode aruco needs one per vehicle, 0-" +
                                   std::to_string(kMaxArucoId) + " (DICT_4X4_50)");
      }
      for (std::size_t j = 0; j < i; ++j) {
        if (specs[j].marker.aruco_id == v.marker.aruco_id) {
          throw core::InputError(file.path, v.source_line, id_field,
                                 "vehicles '" + specs[j].name + "' and '" + v.name +
                                     "' share ArUco id " + std::to_string(v.marker.aruco_id) +
                                     "; the id names the vehicle");
        }
      }
    }
    out.vehicles.push_back(std::move(t));
    out.heights_m.push_back(v.height_m);
  }
  return out;
}

// The planes the vehicles' pixels are mapped to: a marker lies on the
// vehicle's top; an unmarked silhouette (motion mode) spans the body, its
// centroid about halfway up.
std::vector<double> MarkerPlanes(const LoadedVehicles& loaded, video::TrackMode mode) {
  std::vector<double> planes_m = loaded.heights_m;
  const bool silhouettes = mode == video::TrackMode::kMotion ||
                           (mode == video::TrackMode::kAppearance && !loaded.vehicles[0].color);
  if (silhouettes) {
    for (double& z : planes_m) z *= 0.5;
  }
  return planes_m;
}

// tracks.json: where the tracks come from (docs/tracking.md): the clip and
// how its frames are timed, the mode and why, the calibration and its axes,
// and what was adjusted on the way.
std::string Provenance(const TrackOptions& options, const video::ClipSource& clip,
                       const video::ClipInfo& info, const TrackOutput& output,
                       double axes_angle_rad, const core::OutputDir& out) {
  // A path in the staging folder (the demo's own footage) as it will be
  // once committed: the bytes do not depend on the run's process id.
  const std::string staging = out.Path("").string();
  const auto shown = [&](const std::string& path) {
    return path.rfind(staging, 0) == 0 ? (out.out() / path.substr(staging.size())).string() : path;
  };
  nlohmann::json j;
  j["clip"] = shown(clip.Name());
  j["image_sequence"] = info.image_sequence;
  j["frames"] = output.result.summary.frames_read;
  j["width_px"] = info.width_px;
  j["height_px"] = info.height_px;
  j["time_source"] = info.time_source;
  j["mode"] = output.mode;
  j["mode_reason"] = output.mode_reason;
  j["calibration"] = shown(!options.camera.empty() ? options.camera
                           : !options.trk.empty()  ? options.trk
                                                   : options.video);
  j["floor_axes_angle_deg"] = core::DegFromRad(axes_angle_rad);
  j["vehicles"] = output.names;
  j["notes"] = output.notes;
  j["warnings"] = output.warnings;
  return j.dump(2) + "\n";
}

}  // namespace

void TrackOptions::Check() const {
  if (video.empty()) throw core::InputError("", 0, "video", "give the footage");
  if (vehicles.empty()) throw core::InputError("", 0, "--vehicles", "give the vehicles file");
  if (!camera.empty() && !trk.empty()) {
    throw core::InputError("", 0, "--camera/--trk",
                           "give one of --camera camera.yaml or --trk FILE.trk, not both");
  }
  if (camera.empty() && trk.empty() && !video::IsTrzPath(video) && !IsTrkPath(video)) {
    throw core::InputError("", 0, "--camera/--trk",
                           "give --camera camera.yaml or --trk FILE.trk (a .trz bundle brings "
                           "its own project)");
  }
  if (!std::isfinite(fps) || fps < 0.0 || fps > 10000.0) {
    throw core::InputError("", 0, "--fps", "expected frames per second in (0, 10000]");
  }
  if (!trk_unit.empty() && trk.empty() && !IsTrkPath(video) && !video::IsTrzPath(video)) {
    throw core::InputError(
        "", 0, "--trk-unit",
        "applies only with a Tracker project (--trk, or a .trk or .trz as the clip)");
  }
  if (!trk_mass_unit.empty() && trk_mass_unit != "g" && trk_mass_unit != "kg") {
    throw core::InputError("", 0, "--trk-mass-unit",
                           "expected g or kg, got '" + trk_mass_unit + "'");
  }
  if (!trk_mass_unit.empty() && trk.empty() && !IsTrkPath(video) && !video::IsTrzPath(video)) {
    throw core::InputError(
        "", 0, "--trk-mass-unit",
        "applies only with a Tracker project (--trk, or a .trk or .trz as the clip)");
  }
  if (mode != "auto" && mode != "color" && mode != "aruco" && mode != "motion" &&
      mode != "appearance") {
    throw core::InputError("", 0, "--mode",
                           "expected auto, color, aruco, motion or appearance, got '" + mode + "'");
  }
  if (count < 0 || count > 6) throw core::InputError("", 0, "--count", "expected 1-6");
  core::CheckOutputFolder(out);
}

TrackOutput TrackClip(const TrackOptions& options, const core::VehiclesFile& file,
                      core::OutputDir& out, const Progress& progress) {
  options.Check();
  // Everything is validated before the video is decoded.
  video::TrackerOptions tracker;
  TrackOutput output;
  output.mode = options.mode;
  if (options.mode == "auto") std::tie(output.mode, output.mode_reason) = ChooseMode(file.vehicles);
  tracker.mode = ParseMode(output.mode);
  LoadedVehicles loaded = VehiclesToTrack(file, tracker.mode);
  tracker.count = options.count > 0 ? options.count : static_cast<int>(loaded.vehicles.size());
  if (tracker.mode == video::TrackMode::kMotion &&
      tracker.count != static_cast<int>(loaded.vehicles.size())) {
    throw core::InputError(file.path, 0, "vehicles",
                           "--count " + std::to_string(tracker.count) + " but the file lists " +
                               std::to_string(loaded.vehicles.size()) +
                               " vehicles; name one vehicle per object");
  }
  std::optional<video::Camera> camera;
  std::optional<video::TrkProject> trk;
  video::TrkOptions trk_options;
  trk_options.length_unit = options.trk_unit;
  trk_options.mass_unit = options.trk_mass_unit;
  std::optional<video::TrzBundle> bundle;
  if (video::IsTrzPath(options.video)) {
    bundle = video::OpenTrz(options.video, trk_options);
    if (!bundle->note.empty()) output.notes.push_back(bundle->note);
  }
  video::ClipSource clip = bundle ? bundle->clip : video::ClipSource(options.video);
  // A Tracker project given as the clip: the video it names, beside it.
  std::optional<video::TrkProject> own;
  if (IsTrkPath(options.video)) {
    own = video::LoadTrk(options.video, trk_options);
    clip = ClipOfProject(*own, options.video);
  }
  if (!options.camera.empty()) {
    camera = video::LoadCamera(options.camera);
  } else if (!options.trk.empty()) {
    trk = video::LoadTrk(options.trk, trk_options);
  } else {
    trk = own ? *own : bundle->project;
  }
  if (options.fps > 0.0) {
    clip.frame_interval_s = 1.0 / options.fps;
    clip.interval_from = "--fps";
  } else if (clip.frame_interval_s <= 0.0 && trk && trk->delta_t_s > 0.0) {
    clip.frame_interval_s = trk->delta_t_s;
    clip.interval_from = "the .trk's frame interval";
  }
  const video::ClipInfo info = video::ProbeClip(clip);
  if (trk) output.trk_mass_unit = trk->mass_unit;
  for (const core::VehicleSpec& v : file.vehicles) {
    const video::TrkTrack* t = trk ? trk->FindTrack(v.name) : nullptr;
    output.trk_mass.push_back(t ? t->mass : std::nullopt);
    output.trk_mass_kg.push_back(t && !options.trk_mass_unit.empty() ? t->mass_kg : std::nullopt);
  }
  if (options.fps > 0.0 && !info.image_sequence) {
    throw core::InputError(clip.Name(), 0, "--fps",
                           "applies to image sequences only: a video's frames carry their own "
                           "times");
  }
  const std::string trk_name = !options.trk.empty() ? options.trk : options.video;
  const video::FloorMapping floor = FloorOfTheClip(options, camera, trk, info);
  for (const std::string& note : floor.Notes(trk_name)) output.notes.push_back(note);
  if (tracker.mode == video::TrackMode::kAppearance) {
    StartPixels(options, file.vehicles, trk, info, tracker, output.notes);
    for (std::size_t k = 0; k < loaded.vehicles.size(); ++k) {
      loaded.vehicles[k].size_px = SizeInImage(file.vehicles[k], floor);
      const core::VehicleSpec& v = file.vehicles[k];
      loaded.vehicles[k].aspect = std::min(v.length_m, v.width_m) / std::max(v.length_m, v.width_m);
    }
  } else if (!options.init.empty() || options.init_from_trk) {
    throw core::InputError("", 0, options.init.empty() ? "--init-from-trk" : "--init",
                           "start positions apply to appearance mode (look-alike vehicles)");
  }
  if (options.trk_out && !trk) {
    throw core::InputError("", 0, "--trk-out",
                           "writes the tracks into a Tracker project: give --trk or a .trz");
  }
  if (options.overlay) tracker.overlay_path = out.Path("overlay.mp4").string();
  tracker.image_from_floor = [floor](video::Point2 f) { return floor.ImageFromFloor(f); };
  tracker.Check();

  output.result = video::TrackVideo(clip, loaded.vehicles, tracker, [&](int d, int t) {
    if (progress) progress("tracking", d, t);
  });
  video::MapTracksToFloor(floor, tracker.min_speed_for_heading_mps, output.result,
                          MarkerPlanes(loaded, tracker.mode));
  for (const auto& v : loaded.vehicles) output.names.push_back(v.name);
  EdgeOnly(output);
  if (trk) MarksInAnotherFrame(*trk, info, output);
  if (tracker.mode == video::TrackMode::kAppearance) {
    MeasuredSizes(file.vehicles, loaded.vehicles, output);
  } else if (tracker.mode == video::TrackMode::kColor) {
    MarkerSizes(file, floor, output);
  }
  // The tracker's own warnings, in every mode (a colour mode's vehicle
  // found by its looks instead, or seldom found), after the sizes'.
  const std::vector<std::string>& tracker_warnings = output.result.summary.warnings;
  output.warnings.insert(output.warnings.end(), tracker_warnings.begin(), tracker_warnings.end());
  if (tracker.mode == video::TrackMode::kAppearance) {
    LookAlikeNames(file.vehicles, loaded.vehicles, output);
  }
  const std::string csv = video::TracksCsv(output.names, output.result);
  out.Write("tracks.csv", csv);
  out.Write("tracks.json", Provenance(options, clip, info, output, floor.AxesAngleRad(), out));
  if (options.trk_out) {
    // The project as written, with the tracks added; a plain project's copy
    // names the video by its absolute path (it is written elsewhere), a
    // bundle's keeps its own (open it beside the bundle's unpacked files).
    const std::string text =
        bundle && options.trk.empty()
            ? bundle->trk_text
            : core::ReadInputFile(trk_name, "Tracker project", video::kMaxTrkBytes);
    const std::string video_path =
        bundle ? std::string() : std::filesystem::weakly_canonical(clip.path).string();
    out.Write("tracks.trk", video::TrkWithTracks(text, trk_name, *trk, output.names, output.result,
                                                 info.width_px, info.height_px, video_path));
  }
  // The fit reads exactly the numbers the file holds.
  output.tracks = core::ParseTracksCsv(csv, (out.out() / "tracks.csv").string());
  return output;
}

TrackOutput Track(const TrackOptions& options, const Progress& progress) {
  options.Check();
  const core::VehiclesFile vehicles = core::LoadVehiclesFile(options.vehicles);
  core::OutputDir out(options.out);
  TrackOutput output = TrackClip(options, vehicles, out, progress);
  const video::TrackSummary& summary = output.result.summary;
  if (summary.truncated && !options.keep_truncated) {
    // Nothing half-written: the tracks of part of a clip only on request.
    throw core::InputError(options.video, 0, "",
                           summary.truncation +
                               "; nothing written (--keep-truncated keeps the tracks up to the "
                               "failure, flagged 'truncated')");
  }
  out.Commit();
  return output;
}

}  // namespace crashlab::pipeline
