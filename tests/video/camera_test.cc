#include "video/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core/persistence.hpp>

#include "core/error.h"
#include "tests/video/video_test_util.h"
#include "video/trk.h"

namespace crashlab::video {
namespace {

// A phone-like camera 1.5 m up at (0.2, -0.8), tilted 30 degrees from vertical towards +y,
// turned 10 degrees about the vertical, with barrel distortion.
Camera TiltedCamera() {
  Camera c;
  c.width_px = 1280;
  c.height_px = 720;
  c.fx_px = 1000.0;
  c.fy_px = 1002.0;
  c.cx_px = 641.3;
  c.cy_px = 358.9;
  c.distortion = {-0.12, 0.03, 0.0005, -0.0003, -0.004};
  const double tilt = -30.0 * M_PI / 180.0;  // the top of the image looks north
  const double yaw = 10.0 * M_PI / 180.0;
  // Looking down: camera_from_world = Rx(tilt) * diag(1, -1, -1) * Rz(-yaw).
  const cv::Matx33d down(1, 0, 0, 0, -1, 0, 0, 0, -1);
  const cv::Matx33d rx(1, 0, 0, 0, std::cos(tilt), -std::sin(tilt), 0, std::sin(tilt),
                       std::cos(tilt));
  const cv::Matx33d rz(std::cos(-yaw), -std::sin(-yaw), 0, std::sin(-yaw), std::cos(-yaw), 0, 0, 0,
                       1);
  const cv::Matx33d r = rx * down * rz;
  for (int i = 0; i < 9; ++i) c.rotation_camera_from_world[i] = r(i / 3, i % 3);
  const cv::Vec3d centre(0.2, -0.8, 1.5);
  const cv::Vec3d t = -(r * centre);
  c.translation_camera_from_world_m = {t[0], t[1], t[2]};
  return c;
}

TEST(CameraTest, DefaultsPass) { EXPECT_NO_THROW(Camera{}.Check()); }

TEST(CameraTest, DefaultLooksStraightDown) {
  const Camera c;
  const auto centre = c.CentreInWorld();
  EXPECT_DOUBLE_EQ(centre[2], 1.0);
  // World +x is image right, world +y is image up.
  const Point2 o = ImageFromFloor(c, {0, 0});
  const Point2 east = ImageFromFloor(c, {0.1, 0});
  const Point2 north = ImageFromFloor(c, {0, 0.1});
  EXPECT_NEAR(o.x, c.cx_px, 1e-12);
  EXPECT_GT(east.x, o.x);
  EXPECT_LT(north.y, o.y);
  EXPECT_NEAR(east.x - o.x, 50.0, 1e-9);  // 500 px focal length, 1 m up: 500 px/m
}

TEST(CameraTest, CheckRejectsBadCameras) {
  Camera c;
  c.fx_px = 0;
  EXPECT_THROW(c.Check(), core::InputError);
  c = Camera{};
  c.distortion = {0.1, 0.2, 0.3};
  EXPECT_THROW(c.Check(), core::InputError);
  c = Camera{};
  c.rotation_camera_from_world = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  c.translation_camera_from_world_m = {0, 0, 1};  // looking up from 1 m below the floor
  EXPECT_THROW(c.Check(), core::InputError);
  c = Camera{};
  c.rotation_camera_from_world = {2, 0, 0, 0, -1, 0, 0, 0, -1};
  EXPECT_THROW(c.Check(), core::InputError);
}

TEST(CameraTest, FloorImageRoundTripWithDistortion) {
  const Camera c = TiltedCamera();
  ASSERT_NO_THROW(c.Check());
  // Every pixel of the image, corners included, to the floor and back.
  for (double u = 0; u <= c.width_px - 1; u += (c.width_px - 1) / 8.0) {
    for (double v = 0; v <= c.height_px - 1; v += (c.height_px - 1) / 6.0) {
      const auto floor = FloorFromImage(c, {u, v});
      ASSERT_TRUE(floor.has_value()) << u << "," << v;
      const Point2 back = ImageFromFloor(c, *floor);
      EXPECT_NEAR(back.x, u, 1e-6) << u << "," << v;
      EXPECT_NEAR(back.y, v, 1e-6) << u << "," << v;
    }
  }
  // The camera centre's foot point is below the principal point only when
  // looking straight down; here the image centre sees a point north of it.
  const auto centre_view = FloorFromImage(c, {c.cx_px, c.cy_px});
  ASSERT_TRUE(centre_view.has_value());
  EXPECT_NEAR(centre_view->y,
              -0.8 + 1.5 * std::tan(30.0 * M_PI / 180.0) * std::cos(10.0 * M_PI / 180.0), 1e-9);
}

TEST(CameraTest, HomographyIsTheMappingWithoutDistortion) {
  Camera c = TiltedCamera();
  c.distortion.clear();
  const auto h = ImageFromFloorHomography(c);
  for (const Point2 f : {Point2{0, 0}, Point2{0.3, 0.7}, Point2{-0.4, 1.1}}) {
    const double w = h[6] * f.x + h[7] * f.y + h[8];
    const Point2 px = ImageFromFloor(c, f);
    EXPECT_NEAR((h[0] * f.x + h[1] * f.y + h[2]) / w, px.x, 1e-9);
    EXPECT_NEAR((h[3] * f.x + h[4] * f.y + h[5]) / w, px.y, 1e-9);
  }
}

TEST(CameraTest, RayAboveTheHorizonMissesTheFloor) {
  const Camera c = TiltedCamera();
  // Tilted 30 degrees with a 72 degree vertical field: the top of the image
  // still sees the floor, but a point far above the image does not.
  EXPECT_TRUE(FloorFromImage(c, {640, 0}).has_value());
  Camera level = c;
  level.distortion.clear();
  EXPECT_FALSE(FloorFromImage(level, {640, -3000}).has_value());
}

// Marker plane, closed forms. Straight down from height H over (x0, y0) with
// focal f: pixel (u, v) meets z at x = x0 + (u - cx) (H - z) / f,
// y = y0 - (v - cy) (H - z) / f.
TEST(CameraTest, PlaneFromImageLookingDown) {
  Camera c;
  c.width_px = 1280;
  c.height_px = 720;
  c.fx_px = c.fy_px = 900.0;
  c.cx_px = 639.5;
  c.cy_px = 359.5;
  const double x0 = 0.2, y0 = -0.4, height = 1.6;
  c.translation_camera_from_world_m = {-x0, y0, height};  // t = -R C, R = diag(1, -1, -1)
  for (const double z : {0.0, 0.07, 0.5}) {
    for (const Point2 px : {Point2{0, 0}, Point2{1279, 719}, Point2{812.25, 133.5}}) {
      const auto p = PlaneFromImage(c, px, z);
      ASSERT_TRUE(p.has_value());
      EXPECT_NEAR(p->x, x0 + (px.x - c.cx_px) * (height - z) / c.fx_px, 1e-12);
      EXPECT_NEAR(p->y, y0 - (px.y - c.cy_px) * (height - z) / c.fy_px, 1e-12);
    }
  }
  EXPECT_FALSE(PlaneFromImage(c, {640, 360}, height + 0.1).has_value());  // above the camera
}

// Tilted by theta toward north, from height H south of the origin, looking at
// it: the principal ray meets the plane z at (0, -z tan(theta)); and a point
// (x, y, z) projected by the pinhole formula comes back from its pixel.
TEST(CameraTest, PlaneFromImageTilted) {
  const double tilt = 35.0 * M_PI / 180.0, height = 1.4;
  Camera c;
  c.width_px = 1280;
  c.height_px = 720;
  c.fx_px = c.fy_px = 914.0;
  c.cx_px = 639.5;
  c.cy_px = 359.5;
  // Camera axes in the world: x east; z toward the origin; y = z x x.
  const double centre[3] = {0.0, -height * std::tan(tilt), height};
  const double zc[3] = {0.0, std::sin(tilt), -std::cos(tilt)};
  const double xc[3] = {1.0, 0.0, 0.0};
  const double yc[3] = {0.0, -std::cos(tilt), -std::sin(tilt)};  // z x x
  for (int j = 0; j < 3; ++j) {
    c.rotation_camera_from_world[0 + j] = xc[j];
    c.rotation_camera_from_world[3 + j] = yc[j];
    c.rotation_camera_from_world[6 + j] = zc[j];
  }
  for (int i = 0; i < 3; ++i) {
    double rc = 0;
    for (int j = 0; j < 3; ++j) rc += c.rotation_camera_from_world[3 * i + j] * centre[j];
    c.translation_camera_from_world_m[i] = -rc;
  }
  ASSERT_NO_THROW(c.Check());
  for (const double z : {0.0, 0.07, 0.2}) {
    const auto p = PlaneFromImage(c, {c.cx_px, c.cy_px}, z);
    ASSERT_TRUE(p.has_value());
    EXPECT_NEAR(p->x, 0.0, 1e-12);
    EXPECT_NEAR(p->y, -z * std::tan(tilt), 1e-12);
    for (const Point2 w : {Point2{0.3, 0.2}, Point2{-0.5, 0.9}}) {
      double pc[3];
      for (int i = 0; i < 3; ++i) {
        pc[i] = c.translation_camera_from_world_m[i] + c.rotation_camera_from_world[3 * i] * w.x +
                c.rotation_camera_from_world[3 * i + 1] * w.y +
                c.rotation_camera_from_world[3 * i + 2] * z;
      }
      const Point2 px{c.fx_px * pc[0] / pc[2] + c.cx_px, c.fy_px * pc[1] / pc[2] + c.cy_px};
      const auto back = PlaneFromImage(c, px, z);
      ASSERT_TRUE(back.has_value());
      EXPECT_NEAR(back->x, w.x, 1e-9);
      EXPECT_NEAR(back->y, w.y, 1e-9);
      // The floor point of the same pixel is farther from the camera: a
      // marker 7 cm up, mapped to the floor instead, is off by centimetres.
      if (z == 0.07) {
        const auto floor = FloorFromImage(c, px);
        ASSERT_TRUE(floor.has_value());
        EXPECT_GT(std::hypot(floor->x - w.x, floor->y - w.y), 0.02);
      }
    }
  }
}

TEST(CameraTest, YamlRoundTripIsExactAndOpenCvReadsIt) {
  const Camera c = TiltedCamera();
  const std::string yaml = CameraToYaml(c);
  EXPECT_EQ(yaml.rfind("%YAML:1.0", 0), 0u) << yaml;
  EXPECT_EQ(ParseCamera(yaml, "camera.yaml"), c);
  EXPECT_EQ(CameraToYaml(ParseCamera(yaml, "camera.yaml")), yaml);  // byte-identical
  // OpenCV's own reader, the way its calibration tools read camera files.
  cv::FileStorage fs(yaml, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  cv::Mat k, d;
  fs["camera_matrix"] >> k;
  fs["distortion_coefficients"] >> d;
  EXPECT_DOUBLE_EQ(k.at<double>(0, 0), 1000.0);
  EXPECT_EQ(d.total(), 5u);
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 1280);
  // No distortion round-trips too.
  const Camera plain;
  EXPECT_EQ(ParseCamera(CameraToYaml(plain), "camera.yaml"), plain);
}

TEST(CameraTest, SaveAndLoad) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("crashlab_camera_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const Camera c = TiltedCamera();
  SaveCamera(dir / "camera.yaml", c);
  EXPECT_EQ(LoadCamera(dir / "camera.yaml"), c);
  std::filesystem::remove_all(dir);
}

TEST(CameraTest, BadFilesAreInputErrors) {
  EXPECT_THROW(LoadCamera("/nonexistent/camera.yaml"), core::InputError);
  EXPECT_THROW(ParseCamera("", "c.yaml"), core::InputError);
  EXPECT_THROW(ParseCamera("this is : not [ opencv", "c.yaml"), core::InputError);
  std::string yaml = CameraToYaml(Camera{});
  try {
    const auto pos = yaml.find("camera_matrix");
    ParseCamera(yaml.substr(0, pos) + "camera_matrixx" + yaml.substr(pos + 13), "c.yaml");
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "camera_matrix");
  }
  const auto pos = yaml.find("rows: 3\n   cols: 1");
  ASSERT_NE(pos, std::string::npos) << yaml;
  try {
    ParseCamera(yaml.substr(0, pos) + "rows: 1\n   cols: 3" + yaml.substr(pos + 18), "c.yaml");
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "camera_from_world_translation_m");
  }
  // OpenCV's FileStorage never returned on these quoted scalars (found by
  // fuzz/camera_fuzzer, in fuzz/corpus/camera); yaml-cpp reads the file now.
  EXPECT_THROW(ParseCamera("%YAML:1.0\n---%Yn;      :0\n-'0\n-''''13630102, 0.,\n"
                           " %     2.2\n# crashlab cam85 e3",
                           "c.yaml"),
               core::InputError);
  EXPECT_THROW(ParseCamera("%YAML:1.0\n---\nimage_width: '640'\n", "c.yaml"), core::InputError);
}

// A camera file as OpenCV's calibration sample writes it, with fields of its
// own beside the camera's: those are left alone; a bad number is named with
// its line.
TEST(CameraTest, OpenCvSampleFieldsAreLeftAloneAndABadNumberIsNamed) {
  std::string yaml = CameraToYaml(TiltedCamera());
  const auto at = yaml.find("image_width");
  yaml.insert(at,
              "calibration_time: \"Fri Dec 25 2026\"\nnframes: 12\navg_reprojection_error: 0.31\n");
  EXPECT_EQ(ParseCamera(yaml, "camera.yaml"), TiltedCamera());
  const auto k = yaml.find("data: [ ", yaml.find("camera_matrix")) + 8;
  const auto comma = yaml.find(',', k);
  try {
    ParseCamera(yaml.substr(0, k) + "fx" + yaml.substr(comma), "camera.yaml");
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "camera_matrix.data") << e.what();
    EXPECT_GT(e.line(), 5);
  }
}

// A Tracker calibration is a similarity: the camera built from it must map
// every pixel to the same floor point as Tracker's own formula (after the
// half-pixel shift between Tracker's and OpenCV's pixel conventions).
TEST(CameraTest, CameraFromTrkReproducesTrackerCalibration) {
  TrkOptions o;
  o.length_unit = "cm";
  const TrkProject p = LoadTrk(testing::kPucksTrk.string(), o);
  const Camera c = CameraFromTrk(p, 3, 320, 240);
  EXPECT_NO_THROW(c.Check());
  for (const Point2 tracker_px :
       {Point2{0, 0}, Point2{131.46, 170.9}, Point2{319, 239}, Point2{70.32, 119.67}}) {
    const Point2 expected = p.FloorFromImage(3, tracker_px);
    const auto got = FloorFromImage(
        c, {tracker_px.x - kTrackerPixelOffsetPx, tracker_px.y - kTrackerPixelOffsetPx});
    ASSERT_TRUE(got.has_value());
    EXPECT_NEAR(got->x, expected.x, 1e-12);
    EXPECT_NEAR(got->y, expected.y, 1e-12);
  }
  // And it survives camera.yaml.
  EXPECT_EQ(ParseCamera(CameraToYaml(c), "camera.yaml"), c);
  // The carts project: angle 0, scale in metres, marked on 642x480 frames
  // of a clip that reached us re-encoded at 656x480 (its 1 m stick spans
  // 613.5 of the project's pixels and 626.5 of the video's): a pixel of the
  // video is the project's scaled by 656 / 642 across.
  const TrkProject carts = LoadTrk(testing::kCartsTrk.string());
  EXPECT_DOUBLE_EQ(carts.width_px, 642.0);
  const Point2 scale = carts.ScaleToVideo(656, 480);
  EXPECT_DOUBLE_EQ(scale.x, 656.0 / 642.0);
  EXPECT_DOUBLE_EQ(scale.y, 1.0);
  const Camera cc = CameraFromTrk(carts, 0, 656, 480);
  const Point2 e = carts.FloorFromImage(0, {552.5, 139.0});
  const auto g = FloorFromImage(cc, {552.5 * scale.x - 0.5, 138.5});
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->x, e.x, 1e-12);
  EXPECT_NEAR(g->y, e.y, 1e-12);
  // The stick's ends, in the video, are 1 m apart on the floor (to the
  // half-pixel an end can be read to, 0.8 mm).
  const auto left = FloorFromImage(cc, {12.0, 195.0}), right = FloorFromImage(cc, {638.5, 195.0});
  ASSERT_TRUE(left && right);
  EXPECT_NEAR(right->x - left->x, 1.0, 0.002);
  // Same-size projects are unscaled.
  EXPECT_EQ(p.ScaleToVideo(320, 240).x, 1.0);
  EXPECT_EQ(p.ScaleToVideo(320, 240).y, 1.0);
}

TEST(CameraTest, CameraFromTrkUnequalScales) {
  TrkProject p;
  p.metres_per_unit = 1.0;
  p.coords.push_back({0, 100, 50, 0.0, 200, 100, 1});
  const Camera c = CameraFromTrk(p, 0, 320, 240);
  const Point2 want = p.FloorFromImage(0, {150.5, 80.5});
  const auto got = FloorFromImage(c, {150, 80});
  EXPECT_NEAR(got->x, want.x, 1e-12);
  EXPECT_NEAR(got->y, want.y, 1e-12);
  p.coords[0].angle_rad = M_PI / 2;
  const Camera turned = CameraFromTrk(p, 0, 320, 240);
  const Point2 want2 = p.FloorFromImage(0, {150.5, 80.5});
  const auto got2 = FloorFromImage(turned, {150, 80});
  EXPECT_NEAR(got2->x, want2.x, 1e-9);
  EXPECT_NEAR(got2->y, want2.y, 1e-9);
  p.coords[0].angle_rad = 0.3;
  EXPECT_THROW(CameraFromTrk(p, 0, 320, 240), core::InputError);
}

// A project marked on 642x480 frames, its clip resized to 656x480: a video
// pixel is the project's scaled across, at any angle of Tracker's axes (the
// resize acts on the image, after the rotation).
TEST(CameraTest, CameraFromTrkOnAResizedClip) {
  TrkProject p;
  p.metres_per_unit = 1.0;
  p.width_px = 642;
  p.height_px = 480;
  const double sx = 656.0 / 642.0;
  struct Case {
    double angle_rad, xscale, yscale;
  };
  for (const Case c : {Case{0.0, 600, 600}, Case{0.5, 600, 600}, Case{M_PI / 2, 600, 550},
                       Case{-M_PI / 2, 580, 600}}) {
    p.coords = {{0, 300, 200, c.angle_rad, c.xscale, c.yscale, 1}};
    const Camera cam = CameraFromTrk(p, 0, 656, 480);
    for (const Point2 video_px : {Point2{10, 20}, Point2{600, 400}, Point2{327.5, 239.5}}) {
      const Point2 want =
          p.FloorFromImage(0, {(video_px.x + kTrackerPixelOffsetPx) / sx, video_px.y + 0.5});
      const auto got = FloorFromImage(cam, video_px);
      ASSERT_TRUE(got.has_value());
      EXPECT_NEAR(got->x, want.x, 1e-9) << c.angle_rad;
      EXPECT_NEAR(got->y, want.y, 1e-9) << c.angle_rad;
    }
  }
}

}  // namespace
}  // namespace crashlab::video
