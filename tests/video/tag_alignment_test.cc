// TagAligner on synthetic images of a tag with known corners: a tag drawn 8x
// finer, warped by a known homography (rotated, foreshortened), area-sampled
// to the image, blurred, dimmed and given sensor noise; the alignment starts
// from corners up to 0.8 px off (the detector's are within about 0.4 px).
#include "video/tag_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

namespace crashlab::video {
namespace {

struct Scene {
  cv::Mat gray;
  std::array<cv::Point2d, 4> corners;  // the black square's, image pixels
};

// Tag `id` (printed on white) with its black square's corners at `corners`.
Scene Render(int id, const std::array<cv::Point2d, 4>& corners, double blur_px, double noise,
             cv::RNG& rng) {
  constexpr int kFine = 8, kSize = 96;
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  cv::Mat tag;
  cv::aruco::drawMarker(dictionary, id, 600, tag, 1);  // 100 px a cell
  cv::Mat paper(800, 800, CV_8U, cv::Scalar(255));
  tag.copyTo(paper(cv::Rect(100, 100, 600, 600)));
  // Pixel centres at integers: the square spans pixel centres 99.5-699.5 on
  // the paper, and fine pixel (c + 0.5) * kFine - 0.5 for image coordinate c.
  cv::Point2f from[4] = {{99.5f, 99.5f}, {699.5f, 99.5f}, {699.5f, 699.5f}, {99.5f, 699.5f}};
  cv::Point2f to[4];
  for (int i = 0; i < 4; ++i) {
    to[i] = cv::Point2f(static_cast<float>((corners[i].x + 0.5) * kFine - 0.5),
                        static_cast<float>((corners[i].y + 0.5) * kFine - 0.5));
  }
  cv::Mat fine;
  cv::warpPerspective(paper, fine, cv::getPerspectiveTransform(from, to),
                      cv::Size(kSize * kFine, kSize * kFine), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                      cv::Scalar(140));  // a grey chassis around the paper
  cv::Mat image;
  cv::resize(fine, image, cv::Size(kSize, kSize), 0, 0, cv::INTER_AREA);
  image.convertTo(image, CV_32F, 0.8, 20.0);  // dimmer print, some ambient light
  if (blur_px > 0) cv::GaussianBlur(image, image, cv::Size(0, 0), blur_px);
  cv::Mat n(image.size(), CV_32F);
  rng.fill(n, cv::RNG::NORMAL, 0.0, noise);
  image += n;
  Scene s;
  image.convertTo(s.gray, CV_8U);
  s.corners = corners;
  return s;
}

std::array<cv::Point2d, 4> TrueCorners(double cx, double cy, double side, double angle_rad,
                                       double tilt) {
  std::array<cv::Point2d, 4> c;
  const double h = 0.5 * side;
  const cv::Point2d local[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (int i = 0; i < 4; ++i) {
    // Foreshortened in y and narrower at the top: a tilted camera's view.
    const double x = local[i].x * (1.0 + tilt * local[i].y / side), y = local[i].y * (1.0 - tilt);
    c[static_cast<std::size_t>(i)] = {cx + std::cos(angle_rad) * x - std::sin(angle_rad) * y,
                                      cy + std::sin(angle_rad) * x + std::cos(angle_rad) * y};
  }
  return c;
}

TEST(TagAligner, FindsTheCentreToAHundredthOfAPixelAnywhere) {
  cv::RNG rng(7);
  const TagAligner aligner(3);
  double worst = 0.0, sum2 = 0.0, worst_start = 0.0, worst_centre = 0.0, centre2 = 0.0;
  constexpr int kTrials = 40;
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  const auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  double detector2 = 0.0;
  int detected = 0;
  int count = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const double cx = 47.0 + rng.uniform(0.0, 1.0), cy = 48.0 + rng.uniform(0.0, 1.0);
    const auto truth =
        TrueCorners(cx, cy, rng.uniform(28.0, 44.0), rng.uniform(-M_PI, M_PI), trial % 2 ? 0.2 : 0);
    const Scene s = Render(3, truth, 0.8, 2.0, rng);
    std::array<cv::Point2d, 4> start = truth;
    for (auto& p : start) {
      p += cv::Point2d(rng.uniform(-0.55, 0.55), rng.uniform(-0.55, 0.55));
      worst_start = std::max(worst_start, cv::norm(p - truth[&p - start.data()]));
    }
    // OpenCV's detector with its corner refinement, for comparison.
    {
      std::vector<std::vector<cv::Point2f>> found, rejected;
      std::vector<int> ids;
      cv::aruco::detectMarkers(s.gray, dictionary, found, ids, params, rejected);
      if (ids.size() == 1 && ids[0] == 3) {
        cv::Point2d e(0, 0);
        for (std::size_t i = 0; i < 4; ++i) {
          e += 0.25 * (cv::Point2d(found[0][i].x, found[0][i].y) - truth[i]);
        }
        detector2 += e.dot(e);
        ++detected;
      }
    }
    const std::optional<TagAlignment> a = aligner.Align(s.gray, start);
    ASSERT_TRUE(a.has_value()) << "trial " << trial;
    EXPECT_GT(a->correlation, 0.95) << "trial " << trial;
    // The centre (what the tracker reports) and each corner.
    cv::Point2d centre_error(0, 0);
    for (std::size_t i = 0; i < 4; ++i) centre_error += 0.25 * (a->corners[i] - truth[i]);
    worst_centre = std::max(worst_centre, cv::norm(centre_error));
    centre2 += centre_error.dot(centre_error);
    for (std::size_t i = 0; i < 4; ++i) {
      const double e = cv::norm(a->corners[i] - truth[i]);
      worst = std::max(worst, e);
      sum2 += e * e;
      ++count;
    }
  }
  std::printf(
      "tag alignment: centre RMSE %.4f px, worst %.4f px; corner RMSE %.4f px, worst %.4f px "
      "(starts up to %.2f px off); OpenCV's detector: centre RMSE %.4f px (%d of %d found)\n",
      std::sqrt(centre2 / kTrials), worst_centre, std::sqrt(sum2 / count), worst, worst_start,
      std::sqrt(detector2 / std::max(1, detected)), detected, kTrials);
  EXPECT_GT(detected, kTrials / 2);
  EXPECT_LT(std::sqrt(centre2 / kTrials), 0.5 * std::sqrt(detector2 / std::max(1, detected)));
  // The centre to a hundredth of a pixel (a corner alone is less certain:
  // the perspective terms of a small tag's homography trade with it).
  EXPECT_LT(std::sqrt(centre2 / kTrials), 0.01);
  EXPECT_LT(worst_centre, 0.03);
  EXPECT_LT(std::sqrt(sum2 / count), 0.06);
  EXPECT_LT(worst, 0.15);
}

TEST(TagAligner, AnotherTagsPatternCorrelatesPoorly) {
  cv::RNG rng(3);
  const auto truth = TrueCorners(48.0, 48.0, 36.0, 0.3, 0.0);
  const Scene s = Render(3, truth, 0.8, 2.0, rng);
  double own = 0.0, best_other = -1.0;
  if (const auto a = TagAligner(3).Align(s.gray, truth)) own = a->correlation;
  for (int id = 0; id < 50; ++id) {
    if (id == 3) continue;
    // Every quarter turn of the start: a tag is symmetric in no other way.
    for (int turn = 0; turn < 4; ++turn) {
      std::array<cv::Point2d, 4> start;
      for (std::size_t i = 0; i < 4; ++i) start[i] = truth[(i + turn) % 4];
      if (const auto a = TagAligner(id).Align(s.gray, start)) {
        best_other = std::max(best_other, a->correlation);
      }
    }
  }
  std::printf("tag alignment: own pattern correlates %.3f, best other tag or turn %.3f\n", own,
              best_other);
  EXPECT_GT(own, 0.97);
  // The tracker follows a tag from frame to frame only above 0.9.
  EXPECT_LT(best_other, 0.9);
}

TEST(TagAligner, FailsCleanlyOffTheImageAndOnBlankPaper) {
  cv::RNG rng(5);
  const auto truth = TrueCorners(48.0, 48.0, 36.0, 0.0, 0.0);
  const Scene s = Render(3, truth, 0.8, 2.0, rng);
  const TagAligner aligner(3);
  std::array<cv::Point2d, 4> off = truth;
  for (auto& p : off) p.x += 40.0;  // half outside the image
  EXPECT_FALSE(aligner.Align(s.gray, off).has_value());
  const cv::Mat blank(96, 96, CV_8U, cv::Scalar(200));
  EXPECT_FALSE(aligner.Align(blank, truth).has_value());
}

}  // namespace
}  // namespace crashlab::video
