#include "pipeline/track.h"

#include <cstdio>
#include <optional>

#include "core/error.h"
#include "core/output_dir.h"
#include "video/camera.h"
#include "video/trk.h"

namespace crashlab::pipeline {
namespace {

// The highest ArUco id of the tracker's dictionary (DICT_4X4_50).
constexpr int kMaxArucoId = 49;

video::TrackMode ParseMode(const std::string& mode) {
  if (mode == "motion") return video::TrackMode::kMotion;
  if (mode == "aruco") return video::TrackMode::kAruco;
  return video::TrackMode::kColor;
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
                "'; expected red, orange, yellow, green, cyan, blue, purple, magenta or "
                "hsv(H1-H2, S1-S2, V1-V2) (hue in degrees, saturation and value 0-1)");
      }
    } else if (mode == video::TrackMode::kColor) {
      throw core::InputError(file.path, v.source_line, field,
                             "vehicle '" + v.name +
                                 "' has no marker colour; --mode color needs one per vehicle "
                                 "(or use --mode motion)");
    }
    if (mode == video::TrackMode::kColor) {
      for (std::size_t j = 0; j < i; ++j) {
        if (specs[j].marker.color == v.marker.color) {
          throw core::InputError(file.path, v.source_line, field,
                                 "vehicles '" + specs[j].name + "' and '" + v.name +
                                     "' share the colour '" + v.marker.color +
                                     "'; --mode color tells vehicles apart by colour (use "
                                     "--mode motion for look-alike vehicles)");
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
  if (mode == video::TrackMode::kMotion) {
    for (double& z : planes_m) z *= 0.5;
  }
  return planes_m;
}

}  // namespace

void TrackOptions::Check() const {
  if (video.empty()) throw core::InputError("", 0, "video", "give the footage");
  if (vehicles.empty()) throw core::InputError("", 0, "--vehicles", "give the vehicles file");
  if (camera.empty() == trk.empty()) {
    throw core::InputError("", 0, "--camera/--trk",
                           "give exactly one of --camera camera.yaml or --trk FILE.trk");
  }
  if (!trk_unit.empty() && trk.empty()) {
    throw core::InputError("", 0, "--trk-unit", "applies only with --trk");
  }
  if (mode != "color" && mode != "aruco" && mode != "motion") {
    throw core::InputError("", 0, "--mode", "expected color, aruco or motion, got '" + mode + "'");
  }
  if (count < 0 || count > 6) throw core::InputError("", 0, "--count", "expected 1-6");
  core::CheckOutputFolder(out);
}

TrackOutput TrackClip(const TrackOptions& options, const core::VehiclesFile& file,
                      core::OutputDir& out, const Progress& progress) {
  options.Check();
  // Everything is validated before the video is decoded.
  video::TrackerOptions tracker;
  tracker.mode = ParseMode(options.mode);
  const LoadedVehicles loaded = VehiclesToTrack(file, tracker.mode);
  tracker.count = options.count > 0 ? options.count : static_cast<int>(loaded.vehicles.size());
  if (tracker.mode == video::TrackMode::kMotion &&
      tracker.count != static_cast<int>(loaded.vehicles.size())) {
    throw core::InputError(file.path, 0, "vehicles",
                           "--count " + std::to_string(tracker.count) + " but the file lists " +
                               std::to_string(loaded.vehicles.size()) +
                               " vehicles; name one vehicle per object");
  }
  TrackOutput output;
  std::optional<video::Camera> camera;
  std::optional<video::TrkProject> trk;
  if (!options.camera.empty()) {
    camera = video::LoadCamera(options.camera);
  } else {
    video::TrkOptions trk_options;
    trk_options.length_unit = options.trk_unit;
    trk = video::LoadTrk(options.trk, trk_options);
  }
  const video::VideoInfo info = video::ProbeVideo(options.video);
  if (trk) {
    const video::Point2 scale = trk->ScaleToVideo(info.width_px, info.height_px);
    if (scale.x != 1.0 || scale.y != 1.0) {
      char note[400];
      std::snprintf(note, sizeof note,
                    "%s was calibrated and marked on %.0fx%.0f frames, the video is %dx%d: its "
                    "coordinates are scaled to the video (x %.4f, y %.4f), as for a resized clip "
                    "(a cropped one needs a new calibration)",
                    options.trk.c_str(), trk->width_px, trk->height_px, info.width_px,
                    info.height_px, scale.x, scale.y);
      output.notes.push_back(note);
    }
  }
  if (camera && (camera->width_px != info.width_px || camera->height_px != info.height_px)) {
    throw core::InputError(options.camera, 0, "image_width",
                           "the camera is for " + std::to_string(camera->width_px) + "x" +
                               std::to_string(camera->height_px) + " images but the video is " +
                               std::to_string(info.width_px) + "x" +
                               std::to_string(info.height_px));
  }
  if (options.overlay) tracker.overlay_path = out.Path("overlay.mp4").string();
  tracker.Check();

  output.result = video::TrackVideo(options.video, loaded.vehicles, tracker, [&](int d, int t) {
    if (progress) progress("tracking", d, t);
  });
  if (camera) {
    video::MapTracksToFloor(*camera, tracker.min_speed_for_heading_mps, output.result,
                            MarkerPlanes(loaded, tracker.mode));
  } else {
    video::MapTracksToFloor(*trk, tracker.min_speed_for_heading_mps, output.result);
  }
  for (const auto& v : loaded.vehicles) output.names.push_back(v.name);
  const std::string csv = video::TracksCsv(output.names, output.result);
  out.Write("tracks.csv", csv);
  // The fit reads exactly the numbers the file holds.
  output.tracks = core::ParseTracksCsv(csv, (out.out() / "tracks.csv").string());
  return output;
}

TrackOutput Track(const TrackOptions& options, const Progress& progress) {
  options.Check();
  const core::VehiclesFile vehicles = core::LoadVehiclesFile(options.vehicles);
  core::OutputDir out(options.out);
  TrackOutput output = TrackClip(options, vehicles, out, progress);
  out.Commit();
  const video::TrackSummary& summary = output.result.summary;
  if (summary.truncated) {
    throw core::InputError(options.video, 0, "",
                           summary.truncation + "; the tracks up to the failure are in " +
                               (out.out() / "tracks.csv").string() + ", flagged 'truncated'");
  }
  return output;
}

}  // namespace crashlab::pipeline
