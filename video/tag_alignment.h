// Sub-pixel ArUco tag corners by aligning the tag's whole known pattern with
// the image.
//
// The detector's corners (OpenCV's corner refinement) look at a few pixels
// about each corner and lock onto the pixel grid: their errors wander as a
// moving tag crosses pixels (docs/tracking.md). Aligning the pattern (its
// cells and half a cell of white quiet zone) uses every edge of it. The
// method is inverse-compositional Gauss-Newton over a homography (Baker and
// Matthews, "Lucas-Kanade 20 years on"), with the image's gain and offset
// solved in closed form at each step, so lighting and print contrast do not
// matter; the template's gradients and Gauss-Newton matrix are computed once
// per tag id.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace crashlab::video {

struct TagAlignment {
  std::array<cv::Point2d, 4> corners;  // image pixels, OpenCV's order (clockwise from top left)
  double correlation = 0.0;            // of the aligned image with the pattern, -1..1
  int iterations = 0;
};

class TagAligner {
 public:
  // The pattern of DICT_4X4_50 tag `id`.
  explicit TagAligner(int id);

  // Aligns the pattern with `gray` (CV_8U) starting from `start` (the tag's
  // corners, OpenCV's order, in `gray`'s pixels). Empty if the pattern leaves
  // the image, the contrast vanishes or inverts, or Gauss-Newton does not
  // settle within max_iterations (on motion-blurred footage the perspective
  // terms converge slowly; the default's reason: docs/tracking.md).
  std::optional<TagAlignment> Align(const cv::Mat& gray, const std::array<cv::Point2d, 4>& start,
                                    int max_iterations = 20) const;

 private:
  static constexpr int kCellPx = 6;  // template pixels per cell
  // 6 cells of tag and half a cell of quiet zone each side.
  static constexpr int kSidePx = 7 * kCellPx;
  // Template pixels to normalised coordinates, centred and about -1..1
  // (keeps the homography's Gauss-Newton matrix well conditioned).
  static constexpr double kHalf = 0.5 * kSidePx;
  std::vector<cv::Point2d> points_;           // template pixels used, normalised coordinates
  std::vector<double> values_;                // the (blurred) pattern there
  std::vector<cv::Vec<double, 8>> steepest_;  // gradient times warp Jacobian
  cv::Matx<double, 8, 8> hessian_inverse_;
  double mean_ = 0.0, variance_ = 0.0;  // of values_
};

}  // namespace crashlab::video
