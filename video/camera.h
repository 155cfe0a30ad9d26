// Pinhole camera with OpenCV lens distortion, posed above the floor.
//
// Frames: world (floor plane z = 0, x east, y north, z up); camera (OpenCV's:
// x right, y down, z along the optical axis); image pixels (u right, v down,
// integer values at pixel centres, as in OpenCV). A floor point X maps to the
// image by x_c = camera_from_world * X, then the OpenCV distortion model and
// the intrinsics (fx, fy, cx, cy).
//
// On disk a camera is an OpenCV FileStorage YAML file (camera.yaml) that
// OpenCV's own tools read (cv::FileStorage): image_width, image_height,
// camera_matrix (3x3), distortion_coefficients (1xN, N in {0,4,5,8,12,14}),
// camera_from_world_rotation (3x3) and camera_from_world_translation_m (3x1).
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "video/geometry.h"

namespace crashlab::video {

struct TrkProject;

struct Camera {
  int width_px = 640;
  int height_px = 480;
  double fx_px = 500.0;  // focal length in pixels [px]
  double fy_px = 500.0;
  double cx_px = 319.5;  // principal point [px]
  double cy_px = 239.5;
  // OpenCV order: k1, k2, p1, p2[, k3[, k4, k5, k6[, s1, s2, s3, s4[, tau_x, tau_y]]]].
  // Empty: no distortion.
  std::vector<double> distortion;
  // camera_from_world: rotation (row-major 3x3) and translation [m]. The
  // default looks straight down from 1 m above the world origin, image u along
  // world +x and v along world -y.
  std::array<double, 9> rotation_camera_from_world{1, 0, 0, 0, -1, 0, 0, 0, -1};
  std::array<double, 3> translation_camera_from_world_m{0, 0, 1};

  // Throws core::InputError (file "camera", field named) unless the size and
  // focal lengths are positive, the distortion has a valid length, the
  // rotation is orthonormal with determinant +1, and the camera is above the
  // floor.
  void Check() const;

  // Camera centre in the world frame [m].
  std::array<double, 3> CentreInWorld() const;

  bool operator==(const Camera&) const = default;
};

// Floor point [m] -> distorted image pixel [px].
Point2 ImageFromFloor(const Camera& camera, Point2 floor_m);

// Distorted image pixel [px] -> floor point [m]: undistorts (iteratively, to
// 1e-12), casts the ray and intersects it with z = 0. nullopt when the ray
// does not meet the floor in front of the camera (above the horizon).
std::optional<Point2> FloorFromImage(const Camera& camera, Point2 image_px);

// Distorted image pixel [px] -> point (x, y) [m] of the horizontal plane
// z = plane_z_m: the same ray, met at that height (a marker on top of a
// vehicle lies on the plane of the vehicle's height, not on the floor; seen
// from a tilted camera the two differ by centimetres). nullopt when the ray
// does not meet the plane in front of the camera or the plane is not below
// the camera.
std::optional<Point2> PlaneFromImage(const Camera& camera, Point2 image_px, double plane_z_m);

// The homography (row-major 3x3) from floor (x, y, 1) [m] to *undistorted*
// pixels (u, v, 1): K [r1 r2 t]. With no distortion it is the whole mapping.
std::array<double, 9> ImageFromFloorHomography(const Camera& camera);

// A camera looking straight down, reproducing a Tracker calibration exactly:
// a similarity (scale, rotation, the y flip between screen and floor) is a
// pinhole camera whose height and focal length are fixed only in ratio
// (f / height = pixels per metre); `height_m` picks one (the default 1 m is a
// convention, not a measurement). Uses the calibration at `frame`, the image
// size of the video (the project's coordinates scaled to it where Tracker
// recorded another frame size: TrkProject::ScaleToVideo), and the project's
// convention for pixel positions (see kTrackerPixelOffsetPx in trk.h). Throws
// core::InputError for unequal x and y scales with a rotated axis (not a
// pinhole camera looking down).
Camera CameraFromTrk(const TrkProject& project, int frame, int width_px, int height_px,
                     double height_m = 1.0);

// OpenCV FileStorage YAML text for `camera` (deterministic).
std::string CameraToYaml(const Camera& camera);
// Writes camera.yaml atomically.
void SaveCamera(const std::filesystem::path& path, const Camera& camera);
// Reads camera.yaml. Throws core::InputError naming the file and the field
// for an unreadable file, text that is not FileStorage YAML, a missing field,
// a matrix of the wrong size or a camera that fails Check().
Camera LoadCamera(const std::filesystem::path& path);
Camera ParseCamera(const std::string& yaml_text, const std::string& source_name);

}  // namespace crashlab::video
