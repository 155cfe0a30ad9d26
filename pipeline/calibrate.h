// crashlab calibrate: camera.yaml from a checkerboard (intrinsics), floor
// points or floor tags (the pose above the floor), or a Tracker project.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "video/calibration.h"
#include "video/camera.h"

namespace crashlab::pipeline {

struct CalibrateOptions {
  std::string out;                   // camera.yaml to write
  std::string intrinsics;            // camera.yaml whose intrinsics to use
  std::string checkerboard;          // "COLSxROWS:SQUARE_M", inner corners
  std::vector<std::string> views;    // images or videos of the checkerboard
  std::string points;                // floor points CSV
  std::string floor_tags;            // floor tags CSV
  std::string image;                 // image or video the points / tags are seen in
  std::string image_size;            // "WxH" when no image is given
  std::optional<double> fov_deg;     // without intrinsics: the start of the focal length [deg]
  std::string trk, trk_unit, video;  // Tracker project and its video
  // Throws core::InputError naming the flag for a value out of range (the
  // field of view in (0, 180), a board of 2-100 inner corners a side).
  void Check() const;
};

struct CalibrateOutput {
  video::Camera camera;
  std::vector<std::string> report;  // what each step found, warnings included
};

// Calibrates and writes options.out (staged; never over anything but a
// regular file). Throws core::InputError for bad input, before writing.
CalibrateOutput Calibrate(const CalibrateOptions& options);

}  // namespace crashlab::pipeline
