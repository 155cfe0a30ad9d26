#include "video/tag_alignment.h"

#include <algorithm>
#include <cmath>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

namespace crashlab::video {
namespace {

cv::Matx33d HomographyFrom(const cv::Point2d (&from)[4], const std::array<cv::Point2d, 4>& to) {
  cv::Point2f f[4], t[4];
  for (int i = 0; i < 4; ++i) {
    f[i] = cv::Point2f(static_cast<float>(from[i].x), static_cast<float>(from[i].y));
    t[i] = cv::Point2f(static_cast<float>(to[static_cast<std::size_t>(i)].x),
                       static_cast<float>(to[static_cast<std::size_t>(i)].y));
  }
  cv::Matx33d h;
  cv::getPerspectiveTransform(f, t).convertTo(h, CV_64F);
  return h;
}

bool Apply(const cv::Matx33d& h, cv::Point2d p, cv::Point2d& out) {
  const double w = h(2, 0) * p.x + h(2, 1) * p.y + h(2, 2);
  if (!(w > 1e-9)) return false;
  out = {(h(0, 0) * p.x + h(0, 1) * p.y + h(0, 2)) / w,
         (h(1, 0) * p.x + h(1, 1) * p.y + h(1, 2)) / w};
  return true;
}

}  // namespace

TagAligner::TagAligner(int id) {
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  cv::Mat tag;
  cv::aruco::drawMarker(dictionary, id, 6 * kCellPx, tag, 1);
  cv::Mat pattern(kSidePx, kSidePx, CV_8U, cv::Scalar(255));
  tag.copyTo(pattern(cv::Rect(kCellPx / 2, kCellPx / 2, 6 * kCellPx, 6 * kCellPx)));
  // Blurred about as much as a camera blurs: Gauss-Newton needs gradients
  // that reach a pixel or two from each edge.
  cv::Mat smooth;
  pattern.convertTo(smooth, CV_64F, 1.0 / 255.0);
  cv::GaussianBlur(smooth, smooth, cv::Size(7, 7), 1.0, 1.0, cv::BORDER_REPLICATE);

  cv::Matx<double, 8, 8> hessian = cv::Matx<double, 8, 8>::zeros();
  for (int y = 1; y + 1 < kSidePx; ++y) {
    for (int x = 1; x + 1 < kSidePx; ++x) {
      const double xn = (x - 0.5 * (kSidePx - 1)) / kHalf, yn = (y - 0.5 * (kSidePx - 1)) / kHalf;
      // Gradient in normalised coordinates (central differences).
      const double gx = 0.5 * (smooth.at<double>(y, x + 1) - smooth.at<double>(y, x - 1)) * kHalf;
      const double gy = 0.5 * (smooth.at<double>(y + 1, x) - smooth.at<double>(y - 1, x)) * kHalf;
      const double radial = gx * xn + gy * yn;
      const cv::Vec<double, 8> sd(gx * xn, gx * yn, gx, gy * xn, gy * yn, gy, -xn * radial,
                                  -yn * radial);
      points_.emplace_back(xn, yn);
      values_.push_back(smooth.at<double>(y, x));
      steepest_.push_back(sd);
      hessian += sd * sd.t();
    }
  }
  hessian_inverse_ = hessian.inv(cv::DECOMP_CHOLESKY);

  for (double v : values_) mean_ += v;
  mean_ /= static_cast<double>(values_.size());
  for (double v : values_) variance_ += (v - mean_) * (v - mean_);
  variance_ /= static_cast<double>(values_.size());
}

std::optional<TagAlignment> TagAligner::Align(const cv::Mat& gray,
                                              const std::array<cv::Point2d, 4>& start,
                                              int max_iterations) const {
  CV_Assert(gray.type() == CV_8U);
  // The black square's corners in normalised template coordinates.
  const double c = (6.5 * kCellPx - 0.5 - 0.5 * (kSidePx - 1)) / kHalf;
  const cv::Point2d square[4] = {{-c, -c}, {c, -c}, {c, c}, {-c, c}};
  cv::Matx33d h = HomographyFrom(square, start);
  const std::size_t n = points_.size();
  std::vector<double> sampled(n);
  TagAlignment out;
  for (int it = 1; it <= max_iterations; ++it) {
    // The image at the warped template pixels (bilinear).
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      cv::Point2d q;
      if (!Apply(h, points_[i], q)) return std::nullopt;
      if (!(q.x >= 0.0 && q.y >= 0.0 && q.x < gray.cols - 1 && q.y < gray.rows - 1)) {
        return std::nullopt;
      }
      const int x0 = static_cast<int>(q.x), y0 = static_cast<int>(q.y);
      const double fx = q.x - x0, fy = q.y - y0;
      const uchar* r0 = gray.ptr<uchar>(y0) + x0;
      const uchar* r1 = gray.ptr<uchar>(y0 + 1) + x0;
      const double v =
          (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
      sampled[i] = v;
      sum += v;
    }
    // Gain and offset of the image against the pattern (least squares).
    const double mean = sum / static_cast<double>(n);
    double cov = 0.0, var = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      cov += (sampled[i] - mean) * (values_[i] - mean_);
      var += (sampled[i] - mean) * (sampled[i] - mean);
    }
    cov /= static_cast<double>(n);
    var /= static_cast<double>(n);
    const double gain = cov / variance_;
    if (!(gain > 5.0)) return std::nullopt;  // under 5 grey levels of contrast, or inverted
    out.correlation = cov / std::sqrt(var * variance_);
    const double offset = mean - gain * mean_;
    cv::Vec<double, 8> g = cv::Vec<double, 8>::all(0.0);
    for (std::size_t i = 0; i < n; ++i) {
      g += steepest_[i] * ((sampled[i] - offset) / gain - values_[i]);
    }
    const cv::Vec<double, 8> dp = hessian_inverse_ * g;
    const cv::Matx33d step(1 + dp[0], dp[1], dp[2], dp[3], 1 + dp[4], dp[5], dp[6], dp[7], 1);
    const cv::Matx33d next = h * step.inv();
    double moved = 0.0;
    for (int k = 0; k < 4; ++k) {
      cv::Point2d a, b;
      if (!Apply(h, square[k], a) || !Apply(next, square[k], b)) return std::nullopt;
      moved = std::max(moved, cv::norm(b - a));
      out.corners[static_cast<std::size_t>(k)] = b;
    }
    h = next;
    out.iterations = it;
    if (moved < 1e-3) return out;
    if (it == max_iterations && moved < 1e-2) return out;
  }
  return std::nullopt;
}

}  // namespace crashlab::video
