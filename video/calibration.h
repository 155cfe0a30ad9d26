// Camera calibration: intrinsics from views of a checkerboard, and the
// camera's pose above the floor from floor points of known position (marked
// by hand, or ArUco tags lying on the floor, found automatically).
//
// Frames: the floor is z = 0 of the world (x east, y north); a pose is
// camera_from_world, as in camera.h. Every solve reports its reprojection
// error: the RMS distance in pixels between the observed points and the
// points projected through the calibrated camera.
#pragma once

#include <string>
#include <vector>

#include "video/camera.h"
#include "video/geometry.h"

namespace crashlab::video {

// A floor point seen in the image.
struct FloorCorrespondence {
  Point2 image_px;  // OpenCV pixel convention (integers at pixel centres)
  Point2 floor_m;   // world floor coordinates [m]
  int line = 0;     // line in the source file, for messages
};

// Reads a points file: CSV with header u_px,v_px,x_m,y_m (any order, other
// columns ignored), one floor point per row. Throws core::InputError naming
// the file, line and column for a missing column, a bad number, fewer than 4
// rows.
std::vector<FloorCorrespondence> LoadFloorPoints(const std::string& path);
// The same from the file's text; `source` names it in messages.
std::vector<FloorCorrespondence> ParseFloorPoints(const std::string& text,
                                                  const std::string& source);

struct FloorPoseOptions {
  // Also estimate the focal length (one value, square pixels, principal point
  // at the image centre, no distortion) when `intrinsics_known` is false. A
  // single view of a plane determines it only if the view is tilted: a camera
  // looking straight down cannot tell its focal length from its height.
  bool intrinsics_known = true;
  double max_rms_px = 5.0;  // above this the solve is reported as failed

  // Throws core::InputError (field named) for a value out of range.
  void Check() const;
};

struct CalibrationSummary {
  int points = 0;
  double rms_px = 0.0;  // reprojection error
  double max_px = 0.0;
  bool ok = false;  // rms within the options' bound
  std::vector<std::string> warnings;
  std::string BriefReport() const;
};

struct CalibrationResult {
  Camera camera;
  CalibrationSummary summary;
};

// The camera's pose (and optionally focal length) from at least four floor
// points. `camera` supplies the image size and, when known, the intrinsics
// and distortion. Throws core::InputError (naming `source`) for fewer than
// four points, or points all on one line, and as options.Check() does.
CalibrationResult CalibrateFloorPose(const Camera& camera,
                                     const std::vector<FloorCorrespondence>& points,
                                     const FloorPoseOptions& options, const std::string& source);

// An ArUco tag (4x4_50) lying flat on the floor: its centre and side, its
// top edge (the tag image's "up") pointing along `heading_deg` from +x.
struct FloorTag {
  int id = 0;
  double x_m = 0.0, y_m = 0.0;
  double side_m = 0.1;        // black border included
  double heading_deg = 90.0;  // default: tag "up" = north
  int line = 0;
};

// The size of an image, or of a video's first frame. Throws core::InputError
// naming the file when it is neither.
void ImageSize(const std::string& image_or_video_path, int* width_px, int* height_px);

// Reads a floor-tags file: CSV with header id,x_m,y_m,side_m[,heading_deg].
std::vector<FloorTag> LoadFloorTags(const std::string& path);
// The same from the file's text; `source` names it in messages.
std::vector<FloorTag> ParseFloorTags(const std::string& text, const std::string& source);

// Finds the floor tags in `image_path` (an image, or the first frame of a
// video) and returns their corners as floor correspondences (4 per tag found).
// Throws core::InputError naming the image for an unreadable file or fewer
// than one tag found.
std::vector<FloorCorrespondence> DetectFloorTags(const std::string& image_path,
                                                 const std::vector<FloorTag>& tags, int* width_px,
                                                 int* height_px);

struct CheckerboardOptions {
  int inner_cols = 9;       // inner corners per row
  int inner_rows = 6;       // inner corners per column
  double square_m = 0.025;  // side of one square
  int max_frames = 40;      // from a video: at most this many views, evenly spaced

  // Throws core::InputError (field named) for a value out of range.
  void Check() const;
};

// Intrinsics and distortion (k1, k2, p1, p2, k3) from images (files, or the
// frames of a video) showing a checkerboard. The pose of the returned camera
// is the default (straight down, 1 m). Throws core::InputError when fewer than
// three views show the whole board, or the images differ in size, and as
// options.Check() does.
CalibrationResult CalibrateIntrinsics(const std::vector<std::string>& image_or_video_paths,
                                      const CheckerboardOptions& options);

}  // namespace crashlab::video
