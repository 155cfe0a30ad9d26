// How a clip's pixels lie on the floor: one type, two implementations.
//
// A FloorMapping is either a calibrated camera (camera.yaml: a pinhole with
// distortion, any tilt; a pixel's ray meets the horizontal plane of the
// height asked for) or a Tracker project's calibration (a 2D similarity of
// its own plane, frame by frame, its coordinates scaled to the video where
// Tracker marked frames of another size: TrkProject::ScaleToVideo). Every
// caller that maps pixels to metres, draws the floor on the footage or sizes
// a vehicle in the picture goes through it, so none asks which it is.
//
// Pixels are OpenCV's (integer values at pixel centres) on both sides;
// the Tracker implementation converts (kTrackerPixelOffsetPx).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "video/camera.h"
#include "video/geometry.h"
#include "video/trk.h"

namespace crashlab::video {

struct TrackResult;

class FloorMapping {
 public:
  // Through a calibrated camera, onto horizontal planes z = height.
  FloorMapping(const Camera& camera);  // NOLINT(google-explicit-constructor): a camera is one
  // Through a Tracker project's calibration in force at each frame, for a
  // video of `video_width_px` x `video_height_px`.
  FloorMapping(const TrkProject& project, int video_width_px, int video_height_px);

  // Image pixel at `frame` -> point (x, y) [m] of the plane z = height_m:
  // for a camera, the pixel's ray met at that height (nullopt where it misses
  // the plane in front of the camera); a Tracker calibration is its own plane
  // and ignores the height.
  std::optional<Point2> PlaneFromImage(int frame, Point2 image_px, double height_m = 0.0) const;
  // Floor point [m] -> image pixel, in the first frame's calibration;
  // nullopt where it does not show.
  std::optional<Point2> ImageFromFloor(Point2 floor_m) const;
  // A length `side_m` on the floor at the image's centre, in pixels (a
  // vehicle's size in the picture); 0 where the centre's ray misses the floor.
  double SizeInImage(double side_m) const;
  // The floor frame's x axis, turned counter-clockwise from the image's
  // [rad]: 0 for a camera (its floor frame is the world's); a Tracker
  // project's own axis angle.
  double AxesAngleRad() const;
  // What a person should know of the mapping (a project's coordinates scaled
  // to the video; its axes turned), each a sentence naming `source`.
  std::vector<std::string> Notes(const std::string& source) const;

  class Impl;

 private:
  std::shared_ptr<const Impl> impl_;
  int width_px_ = 0, height_px_ = 0;
};

// Floor positions through `mapping`, then heading: a tag's axis where the row
// has corners (ArUco), else the direction of travel (central differences over
// the neighbouring found rows; empty below `min_speed_for_heading_mps`).
//
// Each vehicle's pixels are mapped to the horizontal plane of its marker,
// z = plane_heights_m[vehicle] (a vehicle's height_m: the top its marker sits
// on), so x, y are the marker centre's, straight above the vehicle's centre;
// empty: the floor, z = 0. From a tilted camera the two differ by
// centimetres; a Tracker calibration has one plane.
void MapTracksToFloor(const FloorMapping& mapping, double min_speed_for_heading_mps,
                      TrackResult& result, const std::vector<double>& plane_heights_m = {});

}  // namespace crashlab::video
