// Whether a Tracker project's hand marks lie in the frame of the images
// they come with. A bundle whose images were resized or cropped after it was
// marked (collision_elastic_inelastic: u = 0.912 u' - 0.145 v' + 46.8) has
// marks tens of pixels off the objects, and its calibration, set in the same
// old frame, does not measure these images: every speed is off by the
// scale. Tracked centres beside the marks show it: the marks sit far from
// them, and an affine map brings them close.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "video/tracker.h"
#include "video/trk.h"

namespace crashlab::video {

struct ImageMark {
  int frame = 0;
  double u_px = 0.0, v_px = 0.0;  // OpenCV pixels of the tracked video
};

// ours = A mark + b, per axis: u = ax[0] u' + ax[1] v' + ax[2], v likewise.
struct MarksMap {
  std::array<double, 3> ax{1, 0, 0}, ay{0, 1, 0};
  int pairs = 0;
  double rms_px = 0.0;            // the pairs' residual after the map
  double median_offset_px = 0.0;  // the pairs' distance before it
  ImageMark Apply(const ImageMark& m) const;
};

// A project's point-mass tracks' marks, in the pixels of a `width` x
// `height` video (Tracker's pixel convention and frame size taken out).
std::vector<std::vector<ImageMark>> MarksInVideo(const TrkProject& project, int width, int height);

// Each mark paired with the nearest tracked row (quality ok) of its frame
// within `reach_px`; the least-squares affine map between them. None with
// fewer than 6 pairs.
std::optional<MarksMap> FitMarksMap(const std::vector<std::vector<ImageMark>>& marks,
                                    const std::vector<Detection>& rows, double reach_px);

}  // namespace crashlab::video
