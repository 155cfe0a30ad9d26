// crashlab track: follow the vehicles through footage, write tracks.csv in
// floor metres (and overlay.mp4 with --overlay).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/progress.h"
#include "cli/tracking.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/scenario.h"
#include "video/camera.h"
#include "video/tracker.h"
#include "video/trk.h"

namespace crashlab::cli {
namespace {

struct LoadedVehicles {
  std::vector<video::VehicleToTrack> vehicles;
  std::vector<double> heights_m;  // each vehicle's height_m: its marker's plane
};

// The vehicles to follow, from a scenario or a vehicles-only file, with what
// `mode` needs of each checked against the file (line and field named).
LoadedVehicles LoadVehiclesToTrack(const std::string& path, video::TrackMode mode) {
  const std::vector<core::VehicleSpec> specs = core::LoadVehicles(path);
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
            path, v.source_line, field,
            "unknown colour '" + v.marker.color +
                "'; expected red, orange, yellow, green, cyan, blue, purple, magenta or "
                "hsv(H1-H2, S1-S2, V1-V2) (hue in degrees, saturation and value 0-1)");
      }
    } else if (mode == video::TrackMode::kColor) {
      throw core::InputError(path, v.source_line, field,
                             "vehicle '" + v.name +
                                 "' has no marker colour; --mode color needs one per vehicle "
                                 "(or use --mode motion)");
    }
    if (mode == video::TrackMode::kAruco) {
      const std::string id_field = "vehicles[" + std::to_string(i) + "].marker.aruco_id";
      if (v.marker.aruco_id < 0 || v.marker.aruco_id > 49) {
        throw core::InputError(path, v.source_line, id_field,
                               "vehicle '" + v.name +
                                   "' has no ArUco id; --mode aruco needs one per vehicle, 0-49 "
                                   "(DICT_4X4_50)");
      }
      for (std::size_t j = 0; j < i; ++j) {
        if (specs[j].marker.aruco_id == v.marker.aruco_id) {
          throw core::InputError(path, v.source_line, id_field,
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

video::TrackMode ParseMode(const std::string& mode) {
  if (mode == "motion") return video::TrackMode::kMotion;
  if (mode == "aruco") return video::TrackMode::kAruco;
  return video::TrackMode::kColor;
}

}  // namespace

TrackingOutput RunTracking(const TrackArgs& args) {
  // Everything is validated before the video is decoded.
  if (args.camera.empty() == args.trk.empty()) {
    throw core::InputError("", 0, "--camera/--trk",
                           "give exactly one of --camera camera.yaml or --trk FILE.trk");
  }
  if (!args.trk_unit.empty() && args.trk.empty()) {
    throw core::InputError("", 0, "--trk-unit", "applies only with --trk");
  }
  video::TrackerOptions options;
  options.mode = ParseMode(args.mode);
  const LoadedVehicles loaded = LoadVehiclesToTrack(args.vehicles, options.mode);
  const std::vector<video::VehicleToTrack>& vehicles = loaded.vehicles;
  options.count = args.count > 0 ? args.count : static_cast<int>(vehicles.size());
  if (options.mode == video::TrackMode::kMotion &&
      options.count != static_cast<int>(vehicles.size())) {
    throw core::InputError(args.vehicles, 0, "vehicles",
                           "--count " + std::to_string(options.count) + " but the file lists " +
                               std::to_string(vehicles.size()) +
                               " vehicles; name one vehicle per object");
  }
  std::optional<video::Camera> camera;
  std::optional<video::TrkProject> trk;
  if (!args.camera.empty()) {
    camera = video::LoadCamera(args.camera);
  } else {
    video::TrkOptions trk_options;
    trk_options.length_unit = args.trk_unit;
    trk = video::LoadTrk(args.trk, trk_options);
  }
  const video::VideoInfo info = video::ProbeVideo(args.video);
  if (trk) {
    const video::Point2 scale = trk->ScaleToVideo(info.width_px, info.height_px);
    if (!args.quiet && (scale.x != 1.0 || scale.y != 1.0)) {
      std::fprintf(stderr,
                   "crashlab: note: %s was calibrated and marked on %.0fx%.0f frames, the video is "
                   "%dx%d: its coordinates are scaled to the video (x %.4f, y %.4f), as for a "
                   "resized clip (a cropped one needs a new calibration)\n",
                   args.trk.c_str(), trk->width_px, trk->height_px, info.width_px, info.height_px,
                   scale.x, scale.y);
    }
  }
  if (camera) {
    if (camera->width_px != info.width_px || camera->height_px != info.height_px) {
      throw core::InputError(args.camera, 0, "image_width",
                             "the camera is for " + std::to_string(camera->width_px) + "x" +
                                 std::to_string(camera->height_px) + " images but the video is " +
                                 std::to_string(info.width_px) + "x" +
                                 std::to_string(info.height_px));
    }
  }
  const std::filesystem::path out(args.out);
  if (args.overlay) options.overlay_path = (out / "overlay.mp4").string();
  options.Check();

  video::TrackResult result;
  {
    ProgressBar bar("tracking");
    result = video::TrackVideo(args.video, vehicles, options, [&](int done, int total) {
      if (!args.quiet) bar.Update(done, total);
    });
  }
  if (camera) {
    // Markers lie on the plane of the vehicle's top; an unmarked silhouette
    // (motion mode) spans the body, its centroid about halfway up.
    std::vector<double> planes_m = loaded.heights_m;
    if (options.mode == video::TrackMode::kMotion) {
      for (double& z : planes_m) z *= 0.5;
    }
    video::MapTracksToFloor(*camera, options.min_speed_for_heading_mps, result, planes_m);
  } else {
    video::MapTracksToFloor(*trk, options.min_speed_for_heading_mps, result);
  }
  std::vector<std::string> names;
  for (const auto& v : vehicles) names.push_back(v.name);
  core::WriteFileAtomically(out / "tracks.csv", video::TracksCsv(names, result));

  // Gaps are reported, never filled.
  for (const video::TrackGap& g : result.summary.gaps) {
    std::fprintf(stderr,
                 "crashlab: warning: vehicle '%s' not found in frames %d-%d (t=%.3f-%.3f s): gap "
                 "rows in tracks.csv\n",
                 names[g.vehicle].c_str(), g.first_frame, g.last_frame, g.first_t_s, g.last_t_s);
  }
  if (!args.quiet) {
    std::printf("%s: %s\n", args.video.c_str(), result.summary.BriefReport().c_str());
    std::printf("wrote %s/tracks.csv%s\n", out.string().c_str(),
                args.overlay ? " and overlay.mp4" : "");
  }
  if (result.summary.truncated) {
    throw core::InputError(args.video, 0, "",
                           result.summary.truncation + "; the tracks up to the failure are in " +
                               (out / "tracks.csv").string() + ", flagged 'truncated'");
  }
  return {names, std::move(result)};
}

void AddTrackOptions(CLI::App* cmd, TrackArgs& args) {
  cmd->add_option("video", args.video, "Video file (time from its container timestamps)")
      ->required();
  cmd->add_option("--camera", args.camera, "Camera model (OpenCV FileStorage YAML, camera.yaml)");
  cmd->add_option("--trk", args.trk,
                  "Tracker project (.trk) whose calibration maps pixels to the floor");
  cmd->add_option(
      "--trk-unit", args.trk_unit,
      "Length unit of the .trk's coordinates when the file names none (m, cm, mm, in, ft, ...)");
  cmd->add_option("--vehicles", args.vehicles,
                  "Scenario or vehicles-only YAML: names, markers (colour or ArUco id) and "
                  "heights (the marker plane)")
      ->required();
  cmd->add_option("--mode", args.mode,
                  "color: a marker colour per vehicle; aruco: an ArUco tag (DICT_4X4_50, "
                  "marker.aruco_id) per vehicle, which also gives its heading; motion: unmarked "
                  "moving objects")
      ->check(CLI::IsMember({"color", "aruco", "motion"}));
  cmd->add_option("--count", args.count,
                  "Motion mode: number of moving objects (default: the vehicles' count)")
      ->check(CLI::Range(1, 6));
  cmd->add_option("--out", args.out, "Output directory (created if missing)")->required();
  cmd->add_flag("--overlay", args.overlay, "Also write overlay.mp4 with the detections drawn");
  cmd->add_flag("--quiet,-q", args.quiet, "Print nothing on success");
}

void AddTrackCommand(CLI::App& app) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* cmd = app.add_subcommand("track",
                                     "Track the vehicles in footage; write tracks.csv (floor "
                                     "metres) and, with --overlay, overlay.mp4");
  AddTrackOptions(cmd, *args);
  cmd->callback([args] { RunTracking(*args); });
}

}  // namespace crashlab::cli
