// video/marks_frame.h: the affine map from a project's hand marks to the
// tracked centres, recovered exactly from marks made in a resized and
// sheared frame (the map bench/real_footage finds on
// collision_elastic_inelastic), and marks in the images' own frame left
// within a pixel, so that only the first warns (pipeline/track.cc).
#include "video/marks_frame.h"

#include <gtest/gtest.h>

#include <cmath>

namespace crashlab::video {
namespace {

std::vector<Detection> Rows() {
  std::vector<Detection> rows;
  for (int f = 0; f < 10; ++f) {
    for (int k = 0; k < 2; ++k) {
      Detection d;
      d.frame = f;
      d.vehicle = k;
      d.u_px = k == 0 ? 100.0 + 30.0 * f : 500.0 - 25.0 * f;
      d.v_px = k == 0 ? 300.0 + 4.0 * f : 320.0 + 9.0 * f;
      rows.push_back(d);
    }
  }
  return rows;
}

TEST(MarksFrame, RecoversTheMapOfMarksMadeInAnotherFrame) {
  // ours = A mark + b: the marks are A^-1 (ours - b).
  const double a = 0.912, b = -0.145, c = 46.8, d = -0.0087, e = 1.023, g = -1.8;
  const double det = a * e - b * d;
  std::vector<std::vector<ImageMark>> marks(2);
  for (const Detection& r : Rows()) {
    const double u = r.u_px - c, v = r.v_px - g;
    marks[r.vehicle].push_back({r.frame, (e * u - b * v) / det, (-d * u + a * v) / det});
  }
  const auto map = FitMarksMap(marks, Rows(), 80.0);
  ASSERT_TRUE(map);
  EXPECT_EQ(map->pairs, 20);
  EXPECT_NEAR(map->ax[0], a, 1e-9);
  EXPECT_NEAR(map->ax[1], b, 1e-9);
  EXPECT_NEAR(map->ax[2], c, 1e-6);
  EXPECT_NEAR(map->ay[0], d, 1e-9);
  EXPECT_NEAR(map->ay[1], e, 1e-9);
  EXPECT_NEAR(map->ay[2], g, 1e-6);
  EXPECT_LT(map->rms_px, 1e-6);
  EXPECT_GT(map->median_offset_px, 8.0);
}

TEST(MarksFrame, MarksInTheImagesOwnFrameStayWithinAPixel) {
  std::vector<std::vector<ImageMark>> marks(2);
  int i = 0;
  for (const Detection& r : Rows()) {
    const double jitter = (i++ % 3 - 1) * 0.7;
    marks[r.vehicle].push_back({r.frame, r.u_px + jitter, r.v_px - jitter});
  }
  const auto map = FitMarksMap(marks, Rows(), 80.0);
  ASSERT_TRUE(map);
  EXPECT_LT(map->median_offset_px, 1.0);
  EXPECT_NEAR(map->ax[0], 1.0, 0.01);
  EXPECT_NEAR(map->ay[1], 1.0, 0.01);
  // Too few marks: no map.
  marks[0].resize(2);
  marks[1].resize(2);
  EXPECT_FALSE(FitMarksMap(marks, Rows(), 80.0));
}

}  // namespace
}  // namespace crashlab::video
