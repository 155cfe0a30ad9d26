// Binary morphology by a disc, fast on the small masks the colour tracker
// works on: the same result as cv::dilate / cv::erode with
// cv::getStructuringElement(MORPH_ELLIPSE, {2r+1, 2r+1}) and OpenCV's default
// borders (outside the image nothing for a dilation, everything for an
// erosion), from running row extrema: about 4r+1 byte operations a pixel
// where OpenCV's generic filter spends one per element of the disc and a
// filter set-up per call. Internal to the video module (OpenCV types).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace crashlab::video {

class DiscMorphology {
 public:
  explicit DiscMorphology(int radius_px);

  int radius_px() const { return radius_; }
  // The structuring element, as OpenCV builds it.
  const cv::Mat& element() const { return element_; }

  // `in` and `out`: CV_8U masks of 0 and 255; `out` may be `in`.
  void Dilate(const cv::Mat& in, cv::Mat& out) const { Apply(in, out, true); }
  void Erode(const cv::Mat& in, cv::Mat& out) const { Apply(in, out, false); }
  void Close(const cv::Mat& in, cv::Mat& out) const {
    Dilate(in, out);
    Erode(out, out);
  }

 private:
  void Apply(const cv::Mat& in, cv::Mat& out, bool dilate) const;

  int radius_;
  cv::Mat element_;
  std::vector<int> half_width_;  // of each of its 2r+1 rows; -1: empty row
  // Scratch: row extrema over +-w for w = 0..r, and the padded input.
  mutable std::vector<cv::Mat> runs_;
};

}  // namespace crashlab::video
