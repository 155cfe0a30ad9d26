// crashlab track: follow the vehicles through footage and map them to the
// floor (tracks.csv, and overlay.mp4 on request).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/output_dir.h"
#include "core/scenario.h"
#include "estimation/reconstruction.h"
#include "pipeline/progress.h"
#include "video/tracker.h"

namespace crashlab::pipeline {

struct TrackOptions {
  std::string video;     // footage: a video, an image sequence or a .trz (video/clip.h)
  double fps = 0.0;      // image sequences: frames per second (0: the .trk's interval)
  std::string camera;    // camera.yaml; or:
  std::string trk;       // a Tracker project whose calibration maps pixels to the floor
                         // (a .trz's own project when neither is given)
  std::string trk_unit;  // the .trk's length unit when it names none
  // A Tracker project's masses have no unit, or Tracker's default one: they
  // are used (for vehicles whose file gives no mass_kg) only with this unit,
  // "g" or "kg" (--trk-mass-unit; it must agree with a unit the file
  // names); the vehicles file's masses win.
  std::string trk_mass_unit;
  std::string vehicles;  // scenario or vehicles-only file: names, markers, heights
  // auto (from the vehicles file: ArUco ids, distinct colours, else
  // look-alikes), color, aruco, motion or appearance.
  std::string mode = "auto";
  // Appearance mode: start pixels "NAME:u,v" (OpenCV pixels of the first
  // frame), and/or each vehicle's first hand mark in the Tracker project.
  std::vector<std::string> init;
  bool init_from_trk = false;
  // With init_from_trk: "VEHICLE=TRACK" pairs, the project's track that
  // starts each named vehicle; empty: the track of the vehicle's own name.
  std::vector<std::string> init_from_trk_tracks;
  int count = 0;         // motion mode: objects to follow; 0: as many as vehicles
  std::string out;       // output folder
  bool overlay = false;  // also write overlay.mp4
  bool trk_out = false;  // also write tracks.trk: the Tracker project with the tracks added
  // `track` only: a clip cut short or damaged part-way keeps the tracks up to
  // the failure (flagged 'truncated') and exits 0 with a warning; without it
  // such a clip fails (exit 2) and nothing is written.
  bool keep_truncated = false;
  // Throws core::InputError naming the flag for a missing or contradictory value.
  void Check() const;
};

struct TrackOutput {
  std::vector<std::string> names;  // vehicle names, in the vehicles file's order
  video::TrackResult result;       // pixels and floor positions
  // The tracks as `crashlab fit` reads them back from tracks.csv (the same
  // numbers, to the file's decimals), so a fit of the file and of these agree.
  core::TracksFile tracks;
  std::string mode;                // the mode used
  std::string mode_reason;         // why (auto mode)
  std::vector<std::string> notes;  // what was adjusted on the way (a resized clip)
  // What the tracker found doubtful (a size unlike the stated one, a poor
  // match, drift off the object's centre), each naming the vehicle.
  std::vector<std::string> warnings;
  // Per vehicle (the vehicles file's order): the mass of the project's track
  // of its name, in the project's own unit (none without a project, a track
  // or a mass), and in kg where --trk-mass-unit gave the unit.
  std::vector<std::optional<double>> trk_mass, trk_mass_kg;
  std::string trk_mass_unit;  // the unit the project's file names (Tracker writes kg by default)
};

// Validates everything, tracks, maps to the floor and stages tracks.csv (and
// overlay.mp4) in `out`. Throws core::InputError for bad input; a truncated
// video's tracks are staged with the summary saying so (the caller decides).
TrackOutput TrackClip(const TrackOptions& options, const core::VehiclesFile& vehicles,
                      core::OutputDir& out, const Progress& progress);

// TrackClip into options.out, committed. A truncated video throws
// core::InputError and writes nothing, unless options.keep_truncated.
TrackOutput Track(const TrackOptions& options, const Progress& progress);

}  // namespace crashlab::pipeline
