#include "video/morphology.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace crashlab::video {

DiscMorphology::DiscMorphology(int radius_px) : radius_(radius_px) {
  CRASHLAB_CHECK(radius_px >= 0, "disc radius must be >= 0");
  element_ = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * radius_px + 1, 2 * radius_px + 1});
  for (int y = 0; y < element_.rows; ++y) {
    int lo = -1, hi = -1;
    for (int x = 0; x < element_.cols; ++x) {
      if (element_.at<uchar>(y, x) == 0) continue;
      if (lo < 0) lo = x;
      hi = x;
    }
    // OpenCV's ellipse rows are centred runs.
    CRASHLAB_CHECK(lo < 0 || lo + hi == 2 * radius_px, "disc rows must be centred");
    half_width_.push_back(lo < 0 ? -1 : radius_px - lo);
  }
}

void DiscMorphology::Apply(const cv::Mat& in, cv::Mat& out, bool dilate) const {
  CRASHLAB_CHECK(in.type() == CV_8U, "binary masks are CV_8U");
  const int r = radius_, rows = in.rows, cols = in.cols;
  const uchar outside = dilate ? 0 : 255;
  // runs_[w](y, x + r) = extremum of in(y, x-w .. x+w); r columns of
  // `outside` either side so that the vertical pass needs no bounds.
  runs_.resize(static_cast<std::size_t>(r) + 1);
  for (cv::Mat& m : runs_) m.create(rows, cols + 2 * r, CV_8U);
  for (int y = 0; y < rows; ++y) {
    uchar* h0 = runs_[0].ptr<uchar>(y);
    std::fill(h0, h0 + r, outside);
    std::copy(in.ptr<uchar>(y), in.ptr<uchar>(y) + cols, h0 + r);
    std::fill(h0 + r + cols, h0 + 2 * r + cols, outside);
    for (int w = 1; w <= r; ++w) {
      const uchar* a = runs_[static_cast<std::size_t>(w - 1)].ptr<uchar>(y);
      uchar* b = runs_[static_cast<std::size_t>(w)].ptr<uchar>(y);
      // x-w .. x+w is x-w .. x+w-2, x-w+1 .. x+w-1 and x-w+2 .. x+w. Right
      // for the columns the vertical pass reads: runs_[w] is needed at
      // w .. 2r+cols-1-w, and that needs runs_[w-1] one column further out.
      b[0] = b[2 * r + cols - 1] = outside;
      const int end = 2 * r + cols - 1;
      if (dilate) {
        for (int x = 1; x < end; ++x) b[x] = std::max(std::max(a[x - 1], a[x]), a[x + 1]);
      } else {
        for (int x = 1; x < end; ++x) b[x] = std::min(std::min(a[x - 1], a[x]), a[x + 1]);
      }
    }
  }
  cv::Mat result(rows, cols, CV_8U);
  std::vector<uchar> acc(static_cast<std::size_t>(cols));
  for (int y = 0; y < rows; ++y) {
    std::fill(acc.begin(), acc.end(), outside);
    for (int dy = -r; dy <= r; ++dy) {
      const int w = half_width_[static_cast<std::size_t>(dy + r)];
      const int yy = y + dy;
      if (w < 0 || yy < 0 || yy >= rows) continue;  // outside rows change nothing
      const uchar* h = runs_[static_cast<std::size_t>(w)].ptr<uchar>(yy) + r;
      uchar* a = acc.data();
      if (dilate) {
        for (int x = 0; x < cols; ++x) a[x] = std::max(a[x], h[x]);
      } else {
        for (int x = 0; x < cols; ++x) a[x] = std::min(a[x], h[x]);
      }
    }
    std::copy(acc.begin(), acc.end(), result.ptr<uchar>(y));
  }
  out = result;
}

}  // namespace crashlab::video
