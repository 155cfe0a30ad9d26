// The second real clip, datasets/real/two_carts: not a collision,
// but a fan cart accelerating on one rail while a second cart rolls at
// constant speed on another, filmed side on at 5 fps, with Tracker's hand
// marks (on each cart's yellow dot) and calibration (a 1 m stick). crashlab's
// motion-mode tracker follows the unmarked carts with the project's
// calibration; the motion fit must pick constant acceleration for the fan
// cart and constant velocity for the other, on the tracks and on the hand
// marks alike, and the two must agree.
//
// The project was marked on 642x480 frames and the clip is 656x480: without
// scaling Tracker's coordinates to the video (TrkProject::ScaleToVideo) every
// speed from the tracks came out 2.2 % high.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "estimation/motion_fit.h"
#include "tests/video/video_test_util.h"
#include "video/tracker.h"
#include "video/trk.h"

namespace crashlab {
namespace {

using video::testing::kCartsTrk;
const std::filesystem::path kCartsVideo =
    video::testing::kRealDir / "two_carts" / "videos" / "two-carts_two-carts.mp4";

struct CartFits {
  estimation::MotionFitResult tracked, marked;
  double offset_x_m = 0.0, scatter_m = 0.0;  // tracks minus marks: mean, and rms about it
  int compared = 0;
};

double Speed(const estimation::MotionFit& f) { return std::hypot(f.state[2], f.state[3]); }
double Along(const estimation::MotionFit& f) {  // acceleration along the motion
  return (f.state[2] * f.state[4] + f.state[3] * f.state[5]) / Speed(f);
}
double SigmaOf(const estimation::MotionFit& f, int i) { return std::sqrt(f.covariance[7 * i]); }

TEST(RealCarts, TrackerAndHandMarksAgreeOnWhichCartAccelerates) {
  const video::TrkProject project = video::LoadTrk(kCartsTrk.string());
  const char* names[2] = {"cart 1", "cart 2"};
  video::TrackerOptions options;
  options.mode = video::TrackMode::kMotion;
  // Unmarked objects are numbered left to right at the first clean frame:
  // cart 1 (the fan cart, x ~ 96 px) before cart 2 (x ~ 118 px).
  video::TrackResult result =
      video::TrackVideo(kCartsVideo.string(), {{names[0], {}}, {names[1], {}}}, options);
  ASSERT_EQ(result.summary.width_px, 656);
  video::MapTracksToFloor({project, result.summary.width_px, result.summary.height_px},
                          options.min_speed_for_heading_mps, result);

  CartFits carts[2];
  for (int v = 0; v < 2; ++v) {
    const video::TrkTrack* marks = project.FindTrack(names[v]);
    ASSERT_NE(marks, nullptr) << names[v];
    std::vector<estimation::TrackPoint> tracked, marked;
    double sum = 0.0, sum2 = 0.0;
    for (const video::Detection& p : result.points) {
      if (p.vehicle != v || !p.floor_m) continue;
      tracked.push_back({p.t_s, p.floor_m->x, p.floor_m->y});
      for (const video::TrkPoint& m : marks->points) {
        if (m.frame != p.frame) continue;
        const double dx = p.floor_m->x - project.FloorFromImage(m.frame, {m.x_px, m.y_px}).x;
        sum += dx;
        sum2 += dx * dx;
        ++carts[v].compared;
      }
    }
    for (const video::TrkPoint& m : marks->points) {
      const video::Point2 f = project.FloorFromImage(m.frame, {m.x_px, m.y_px});
      marked.push_back({project.start_time_s + m.frame * project.delta_t_s, f.x, f.y});
    }
    ASSERT_GE(tracked.size(), 13u) << names[v];
    const int n = std::max(1, carts[v].compared);
    carts[v].offset_x_m = sum / n;
    carts[v].scatter_m =
        std::sqrt(std::max(0.0, sum2 / n - carts[v].offset_x_m * carts[v].offset_x_m));
    carts[v].tracked = estimation::FitMotion(tracked, "tracks of " + std::string(names[v]));
    carts[v].marked = estimation::FitMotion(marked, "hand marks of " + std::string(names[v]));
  }

  for (int v = 0; v < 2; ++v) {
    const CartFits& c = carts[v];
    std::printf(
        "[ two carts ] %s: tracks minus hand marks along the rail %.1f mm (rms about it %.1f mm, "
        "%d frames); selected %s (tracks) and %s (hand marks)\n",
        names[v], 1e3 * c.offset_x_m, 1e3 * c.scatter_m, c.compared,
        estimation::MotionModelName(c.tracked.selected),
        estimation::MotionModelName(c.marked.selected));
    for (const auto* which : {&c.tracked, &c.marked}) {
      const estimation::MotionFit& ca = which->constant_acceleration;
      const estimation::MotionFit& cv = which->constant_velocity;
      std::printf(
          "[ two carts ]   %-10s CV: speed %.4f +- %.4f m/s, rms %.2f mm, BIC %.1f; CA: speed "
          "%.4f m/s, acceleration %.4f +- %.4f m/s^2 at t = %.2f s, rms %.2f mm, BIC %.1f\n",
          which == &c.tracked ? "tracks" : "hand marks", Speed(cv), SigmaOf(cv, 2),
          1e3 * cv.rms_residual_m, cv.bic, Speed(ca), Along(ca), SigmaOf(ca, 4), ca.t_ref_s,
          1e3 * ca.rms_residual_m, ca.bic);
    }
  }
  // The fan cart accelerates, the other does not: on both sources.
  EXPECT_EQ(carts[0].tracked.selected, estimation::MotionModel::kConstantAcceleration);
  EXPECT_EQ(carts[0].marked.selected, estimation::MotionModel::kConstantAcceleration);
  EXPECT_EQ(carts[1].tracked.selected, estimation::MotionModel::kConstantVelocity);
  EXPECT_EQ(carts[1].marked.selected, estimation::MotionModel::kConstantVelocity);
  // Tracks and hand marks agree. Not to their sigmas: the silhouette's
  // centroid is not the yellow dot Tracker's user clicked, and lies a little
  // farther from the camera (side on, the top of a cart is seen too), so it
  // moves slower in the image than the dot on the near face, by up to ~1.5 %
  // (measured: speed 0.83 %, acceleration 1.2 %). Unscaled to the video, the
  // tracks would be 2.2 % faster, and faster than the marks.
  const double cv_tracked = Speed(carts[1].tracked.constant_velocity);
  const double cv_marked = Speed(carts[1].marked.constant_velocity);
  EXPECT_LT(cv_tracked, cv_marked);
  EXPECT_GT(cv_tracked, 0.985 * cv_marked);
  const double a_tracked = Along(carts[0].tracked.constant_acceleration);
  const double a_marked = Along(carts[0].marked.constant_acceleration);
  EXPECT_GT(a_marked, 0.1);
  EXPECT_LT(a_tracked, a_marked);
  EXPECT_GT(a_tracked, 0.985 * a_marked);
  for (const CartFits& c : carts) EXPECT_LT(c.scatter_m, 0.004);

  // The same pixels through the project's coordinates taken as the video's:
  // every speed along the rail 656 / 642 times as high.
  video::TrkProject unscaled = project;
  unscaled.width_px = unscaled.height_px = 0.0;  // "no size recorded"
  video::MapTracksToFloor({unscaled, result.summary.width_px, result.summary.height_px},
                          options.min_speed_for_heading_mps, result);
  std::vector<estimation::TrackPoint> raw;
  for (const video::Detection& p : result.points) {
    if (p.vehicle == 1 && p.floor_m) raw.push_back({p.t_s, p.floor_m->x, p.floor_m->y});
  }
  const double cv_raw = Speed(estimation::FitMotion(raw, "unscaled").constant_velocity);
  std::printf("[ two carts ] cart 2 unscaled: %.4f m/s, %.4f times the scaled\n", cv_raw,
              cv_raw / cv_tracked);
  EXPECT_NEAR(cv_raw / cv_tracked, 656.0 / 642.0, 1e-4);
}

}  // namespace
}  // namespace crashlab
