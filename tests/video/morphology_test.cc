// DiscMorphology is an exact replacement for OpenCV's ellipse morphology:
// every pixel equal, on random masks of every shape the tracker meets (empty,
// full, sparse, blobs, one pixel, thin strips), radii 0 to 7.
#include "video/morphology.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace crashlab::video {
namespace {

cv::Mat RandomMask(cv::RNG& rng, int rows, int cols) {
  cv::Mat m(rows, cols, CV_8U, cv::Scalar(0));
  switch (rng.uniform(0, 4)) {
    case 0: {  // sparse pixels
      cv::Mat u(rows, cols, CV_32F);
      rng.fill(u, cv::RNG::UNIFORM, 0.0, 1.0);
      m = (u < rng.uniform(0.01, 0.5));
      break;
    }
    case 1:  // blobs
      for (int i = rng.uniform(1, 5); i > 0; --i) {
        cv::circle(m, {rng.uniform(0, cols), rng.uniform(0, rows)}, rng.uniform(1, 20),
                   cv::Scalar(255), cv::FILLED);
      }
      break;
    case 2:  // full
      m.setTo(255);
      break;
    default:  // empty but for a pixel or two
      for (int i = rng.uniform(0, 3); i > 0; --i) {
        m.at<uchar>(rng.uniform(0, rows), rng.uniform(0, cols)) = 255;
      }
  }
  return m;
}

TEST(DiscMorphologyTest, EqualsOpenCvEllipseMorphology) {
  cv::RNG rng(12345);
  int cases = 0;
  for (int r = 0; r <= 7; ++r) {
    const DiscMorphology disc(r);
    const cv::Mat element = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1});
    ASSERT_EQ(cv::countNonZero(disc.element() != element), 0);
    for (int trial = 0; trial < 60; ++trial) {
      const int rows = trial < 4 ? 1 + trial : rng.uniform(1, 100);
      const int cols = trial < 4 ? 1 + 3 * trial : rng.uniform(1, 100);
      const cv::Mat m = RandomMask(rng, rows, cols);
      cv::Mat want, got;
      cv::dilate(m, want, element);
      disc.Dilate(m, got);
      ASSERT_EQ(cv::countNonZero(want != got), 0) << "dilate r=" << r << " " << rows << "x" << cols;
      cv::erode(m, want, element);
      disc.Erode(m, got);
      ASSERT_EQ(cv::countNonZero(want != got), 0) << "erode r=" << r << " " << rows << "x" << cols;
      cv::morphologyEx(m, want, cv::MORPH_CLOSE, element);
      got = m.clone();
      disc.Close(got, got);  // in place
      ASSERT_EQ(cv::countNonZero(want != got), 0) << "close r=" << r << " " << rows << "x" << cols;
      // A view into a bigger mask (not continuous) gives the same.
      cv::Mat big(rows + 4, cols + 6, CV_8U, cv::Scalar(255));
      m.copyTo(big(cv::Rect(3, 2, cols, rows)));
      disc.Dilate(big(cv::Rect(3, 2, cols, rows)), got);
      cv::dilate(m, want, element);
      ASSERT_EQ(cv::countNonZero(want != got), 0) << "view r=" << r;
      ++cases;
    }
  }
  std::printf("[ morphology ] %d masks x 4 operations: identical to OpenCV\n", cases);
}

}  // namespace
}  // namespace crashlab::video
