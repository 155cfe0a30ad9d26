// Calibration against synthetic views of a known camera: floor points, floor
// tags and checkerboards, and the bad-input paths.
#include "video/calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/random.h"
#include "video/render.h"

namespace crashlab::video {
namespace {

// A phone held 1.5 m up, tilted 35 degrees, looking at the origin.
Camera PhoneCamera(double tilt_deg = 35.0) {
  core::CameraSpec spec;
  spec.height_m = 1.5;
  spec.tilt_deg = tilt_deg;
  spec.fov_deg = 65.0;
  spec.look_at_m = std::array<double, 2>{0.0, 0.0};
  return CameraForScene(spec, {}, {});
}

std::vector<FloorCorrespondence> GridPoints(const Camera& cam, double noise_px) {
  core::Rng rng(5, core::RandomStream::kMonteCarlo);
  std::vector<FloorCorrespondence> pts;
  for (double x : {-0.6, 0.0, 0.6}) {
    for (double y : {-0.4, 0.0, 0.5}) {
      FloorCorrespondence p;
      p.floor_m = {x, y};
      const Point2 px = ImageFromFloor(cam, p.floor_m);
      p.image_px = {px.x + noise_px * rng.Normal(), px.y + noise_px * rng.Normal()};
      pts.push_back(p);
    }
  }
  return pts;
}

double RotationErrorDeg(const Camera& a, const Camera& b) {
  cv::Matx33d ra, rb;
  for (int i = 0; i < 9; ++i) {
    ra(i / 3, i % 3) = a.rotation_camera_from_world[i];
    rb(i / 3, i % 3) = b.rotation_camera_from_world[i];
  }
  cv::Vec3d rvec;
  cv::Rodrigues(cv::Mat(ra * rb.t()), rvec);
  return cv::norm(rvec) * 180.0 / M_PI;
}

double CentreErrorM(const Camera& a, const Camera& b) {
  const auto ca = a.CentreInWorld(), cb = b.CentreInWorld();
  return std::hypot(ca[0] - cb[0], ca[1] - cb[1], ca[2] - cb[2]);
}

TEST(Calibration, FloorPoseFromPointsWithKnownIntrinsics) {
  const Camera truth = PhoneCamera();
  Camera start = truth;
  start.rotation_camera_from_world = {1, 0, 0, 0, -1, 0, 0, 0, -1};  // forget the pose
  const auto r = CalibrateFloorPose(start, GridPoints(truth, 0.3), {}, "points.csv");
  std::printf("floor pose, 9 points, 0.3 px noise: %s; centre error %.2f mm, rotation %.3f deg\n",
              r.summary.BriefReport().c_str(), 1e3 * CentreErrorM(r.camera, truth),
              RotationErrorDeg(r.camera, truth));
  EXPECT_TRUE(r.summary.ok);
  EXPECT_LT(r.summary.rms_px, 0.5);
  EXPECT_LT(CentreErrorM(r.camera, truth), 0.005);
  EXPECT_LT(RotationErrorDeg(r.camera, truth), 0.1);
}

TEST(Calibration, FocalLengthFromATiltedView) {
  const Camera truth = PhoneCamera(35.0);
  Camera start = truth;
  start.fx_px = start.fy_px = truth.fx_px * 1.2;  // a 20 % wrong guess
  FloorPoseOptions options;
  options.intrinsics_known = false;
  const auto r = CalibrateFloorPose(start, GridPoints(truth, 0.3), options, "points.csv");
  std::printf("focal length from floor points: %.1f px (true %.1f)\n", r.camera.fx_px, truth.fx_px);
  EXPECT_NEAR(r.camera.fx_px, truth.fx_px, 0.02 * truth.fx_px);
  EXPECT_LT(CentreErrorM(r.camera, truth), 0.02);
  EXPECT_TRUE(r.summary.warnings.empty() ||
              r.summary.warnings[0].find("straight") == std::string::npos);
}

TEST(Calibration, StraightDownCannotTellFocalLengthAndSaysSo) {
  const Camera truth = PhoneCamera(0.0);
  FloorPoseOptions options;
  options.intrinsics_known = false;
  const auto r = CalibrateFloorPose(truth, GridPoints(truth, 0.3), options, "points.csv");
  bool warned = false;
  for (const auto& w : r.summary.warnings)
    warned = warned || w.find("straight down") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(Calibration, FloorTagsAreFoundAndFixThePose) {
  const Camera truth = PhoneCamera(30.0);
  // An image of four tags lying on a white floor, drawn through the camera.
  cv::Mat img(truth.height_px, truth.width_px, CV_8UC3, cv::Scalar(230, 230, 230));
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  std::vector<FloorTag> tags = {{3, -0.4, -0.3, 0.12, 90.0, 0},
                                {4, 0.4, -0.3, 0.12, 90.0, 0},
                                {5, -0.4, 0.4, 0.12, 0.0, 0},
                                {6, 0.4, 0.4, 0.12, 45.0, 0}};
  for (const FloorTag& t : tags) {
    cv::Mat tag;
    cv::aruco::drawMarker(dictionary, t.id, 240, tag, 1);
    cv::Mat bgr;
    cv::cvtColor(tag, bgr, cv::COLOR_GRAY2BGR);
    const double h = t.heading_deg * M_PI / 180, a = 0.5 * t.side_m;
    const double ux = std::cos(h), uy = std::sin(h), rx = uy, ry = -ux;
    const double sx[4] = {-1, 1, 1, -1}, sy[4] = {1, 1, -1, -1};
    cv::Point2f src[4] = {{-0.5f, -0.5f}, {239.5f, -0.5f}, {239.5f, 239.5f}, {-0.5f, 239.5f}};
    cv::Point2f dst[4];
    for (int c = 0; c < 4; ++c) {
      const Point2 px = ImageFromFloor(
          truth, {t.x_m + a * (sx[c] * rx + sy[c] * ux), t.y_m + a * (sx[c] * ry + sy[c] * uy)});
      dst[c] = cv::Point2f(static_cast<float>(px.x), static_cast<float>(px.y));
    }
    cv::warpPerspective(bgr, img, cv::getPerspectiveTransform(src, dst), img.size(),
                        cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  }
  const auto path = std::filesystem::path(::testing::TempDir()) / "floor_tags.png";
  cv::imwrite(path.string(), img);
  int w = 0, h = 0;
  const auto points = DetectFloorTags(path.string(), tags, &w, &h);
  EXPECT_EQ(points.size(), 16u);
  Camera start = truth;
  start.rotation_camera_from_world = {1, 0, 0, 0, -1, 0, 0, 0, -1};
  const auto r = CalibrateFloorPose(start, points, {}, "tags.csv");
  std::printf("floor tags: %s; centre error %.2f mm, rotation %.3f deg\n",
              r.summary.BriefReport().c_str(), 1e3 * CentreErrorM(r.camera, truth),
              RotationErrorDeg(r.camera, truth));
  EXPECT_LT(r.summary.rms_px, 0.5);
  EXPECT_LT(CentreErrorM(r.camera, truth), 0.01);
  EXPECT_LT(RotationErrorDeg(r.camera, truth), 0.2);
}

TEST(Calibration, IntrinsicsFromCheckerboardViews) {
  Camera truth = PhoneCamera(0.0);
  truth.fx_px = truth.fy_px = 1000.0;
  const cv::Matx33d K(truth.fx_px, 0, truth.cx_px, 0, truth.fy_px, truth.cy_px, 0, 0, 1);
  // A 10 x 7 board of 30 mm squares (9 x 6 inner corners), seen from 8 poses.
  const int cols = 10, rows = 7, px_per_square = 40;
  cv::Mat board(rows * px_per_square, cols * px_per_square, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if ((r + c) % 2 == 0) {
        board(cv::Rect(c * px_per_square, r * px_per_square, px_per_square, px_per_square))
            .setTo(cv::Scalar(0, 0, 0));
      }
    }
  }
  const double square = 0.03;
  std::vector<std::string> paths;
  core::Rng rng(11, core::RandomStream::kMonteCarlo);
  for (int view = 0; view < 8; ++view) {
    const cv::Vec3d rvec(0.4 * rng.Normal(), 0.4 * rng.Normal(), 0.2 * rng.Normal());
    const cv::Vec3d tvec(-0.15 + 0.05 * rng.Normal(), -0.1 + 0.05 * rng.Normal(), 0.7);
    // Board pixel (u, v) is the board-plane point (u, v) * square / px_per_square
    // shifted by the outer square; its image by the homography K [r1 r2 t].
    cv::Matx33d R;
    cv::Rodrigues(rvec, R);
    const double s = square / px_per_square;
    const cv::Matx33d board_from_px(s, 0, 0.5 * s - square, 0, s, 0.5 * s - square, 0, 0, 1);
    const cv::Matx33d H = K *
                          cv::Matx33d(R(0, 0), R(0, 1), tvec[0], R(1, 0), R(1, 1), tvec[1], R(2, 0),
                                      R(2, 1), tvec[2]) *
                          board_from_px;
    cv::Mat img(truth.height_px, truth.width_px, CV_8UC3, cv::Scalar(128, 128, 128));
    cv::warpPerspective(board, img, cv::Mat(H), img.size(), cv::INTER_LINEAR,
                        cv::BORDER_TRANSPARENT);
    const auto path =
        std::filesystem::path(::testing::TempDir()) / ("board_" + std::to_string(view) + ".png");
    cv::imwrite(path.string(), img);
    paths.push_back(path.string());
  }
  CheckerboardOptions options;
  options.inner_cols = 9;
  options.inner_rows = 6;
  options.square_m = square;
  const auto r = CalibrateIntrinsics(paths, options);
  std::printf(
      "checkerboard intrinsics: %s; fx %.1f fy %.1f (true 1000), cx %.1f cy %.1f (true "
      "%.1f %.1f)\n",
      r.summary.BriefReport().c_str(), r.camera.fx_px, r.camera.fy_px, r.camera.cx_px,
      r.camera.cy_px, truth.cx_px, truth.cy_px);
  EXPECT_NEAR(r.camera.fx_px, 1000.0, 10.0);
  EXPECT_NEAR(r.camera.fy_px, 1000.0, 10.0);
  EXPECT_NEAR(r.camera.cx_px, truth.cx_px, 10.0);
  EXPECT_LT(r.summary.rms_px, 0.5);
}

core::InputError ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return core::InputError("", 0, "", "");
}

TEST(Calibration, BadPointFilesNameLineAndColumn) {
  const auto dir = std::filesystem::path(::testing::TempDir());
  const auto bad = (dir / "bad_points.csv").string();
  std::ofstream(bad) << "u_px,v_px,x_m,y_m\n1,2,0,0\n3,4,1,0\n5,abc,0,1\n7,8,1,1\n";
  const auto e = ErrorOf([&] { LoadFloorPoints(bad); });
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.field(), "v_px");
  const auto few = (dir / "few_points.csv").string();
  std::ofstream(few) << "u_px,v_px,x_m,y_m\n1,2,0,0\n3,4,1,0\n";
  EXPECT_NE(std::string(ErrorOf([&] { LoadFloorPoints(few); }).what()).find("at least 4"),
            std::string::npos);
  const auto missing = (dir / "no_column.csv").string();
  std::ofstream(missing) << "u_px,v_px,x_m\n1,2,0\n";
  EXPECT_EQ(ErrorOf([&] { LoadFloorPoints(missing); }).field(), "y_m");
  // Collinear floor points fix no plane.
  std::vector<FloorCorrespondence> line;
  for (int i = 0; i < 5; ++i) line.push_back({{100.0 + 10 * i, 200.0}, {0.1 * i, 0.0}, 0});
  EXPECT_NE(
      std::string(ErrorOf([&] { CalibrateFloorPose(PhoneCamera(), line, {}, "l.csv"); }).what())
          .find("one line"),
      std::string::npos);
}

TEST(Calibration, DefaultOptionsPass) {
  EXPECT_NO_THROW(FloorPoseOptions{}.Check());
  EXPECT_NO_THROW(CheckerboardOptions{}.Check());
}

// Each bad value throws an InputError naming its field.
TEST(Calibration, BadOptionsNameTheField) {
  auto field_of = [](const auto& options) -> std::string {
    try {
      options.Check();
    } catch (const core::InputError& e) {
      return e.field();
    }
    return "(nothing thrown)";
  };
  FloorPoseOptions pose;
  pose.max_rms_px = 0.0;
  EXPECT_EQ(field_of(pose), "max_rms_px");
  pose.max_rms_px = std::nan("");
  EXPECT_EQ(field_of(pose), "max_rms_px");
  CheckerboardOptions board;
  board.inner_cols = 1;
  EXPECT_EQ(field_of(board), "inner_cols");
  board = {};
  board.inner_rows = 1;
  EXPECT_EQ(field_of(board), "inner_rows");
  board = {};
  board.square_m = 0.0;
  EXPECT_EQ(field_of(board), "square_m");
  board = {};
  board.max_frames = 2;
  EXPECT_EQ(field_of(board), "max_frames");
  // Bad options are bad input, checked before any work.
  FloorPoseOptions bad_pose;
  bad_pose.max_rms_px = -1.0;
  EXPECT_THROW(CalibrateFloorPose(PhoneCamera(), GridPoints(PhoneCamera(), 0.0), bad_pose, "p.csv"),
               core::InputError);
  CheckerboardOptions bad_board;
  bad_board.square_m = -0.025;
  EXPECT_THROW(CalibrateIntrinsics({}, bad_board), core::InputError);
}

}  // namespace
}  // namespace crashlab::video
