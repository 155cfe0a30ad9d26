#include "video/camera.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "core/output_dir.h"
#include "core/yaml_reader.h"
#include "video/trk.h"

namespace crashlab::video {
namespace {

cv::Matx33d Intrinsics(const Camera& c) {
  return {c.fx_px, 0.0, c.cx_px, 0.0, c.fy_px, c.cy_px, 0.0, 0.0, 1.0};
}

cv::Matx33d Rotation(const Camera& c) {
  const auto& r = c.rotation_camera_from_world;
  return {r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]};
}

cv::Vec3d Translation(const Camera& c) {
  const auto& t = c.translation_camera_from_world_m;
  return {t[0], t[1], t[2]};
}

cv::Mat Distortion(const Camera& c) {
  if (c.distortion.empty()) return cv::Mat();
  return cv::Mat(c.distortion, true).reshape(1, 1);
}

bool ValidDistortionSize(std::size_t n) {
  return n == 0 || n == 4 || n == 5 || n == 8 || n == 12 || n == 14;
}

[[noreturn]] void Bad(const std::string& source, const std::string& field,
                      const std::string& what) {
  throw core::InputError(source, 0, field, what);
}

void CheckAs(const Camera& c, const std::string& source) {
  if (c.width_px <= 0 || c.width_px > 16384) Bad(source, "image_width", "expected 1-16384");
  if (c.height_px <= 0 || c.height_px > 16384) Bad(source, "image_height", "expected 1-16384");
  const double k[] = {c.fx_px, c.fy_px, c.cx_px, c.cy_px};
  for (double v : k) {
    if (!std::isfinite(v) || std::fabs(v) > 1e6) {
      Bad(source, "camera_matrix", "expected finite numbers of magnitude at most 1e6 px");
    }
  }
  if (!(c.fx_px > 0.0) || !(c.fy_px > 0.0)) Bad(source, "camera_matrix", "expected fx, fy > 0");
  if (!ValidDistortionSize(c.distortion.size())) {
    Bad(source, "distortion_coefficients",
        "expected 0, 4, 5, 8, 12 or 14 coefficients, got " + std::to_string(c.distortion.size()));
  }
  for (double v : c.distortion) {
    if (!std::isfinite(v) || std::fabs(v) > 1e6)
      Bad(source, "distortion_coefficients", "expected finite numbers of magnitude at most 1e6");
  }
  const cv::Matx33d r = Rotation(c);
  const cv::Matx33d should_be_identity = r * r.t();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (!(std::fabs(should_be_identity(i, j) - (i == j ? 1.0 : 0.0)) < 1e-6)) {
        Bad(source, "camera_from_world_rotation", "expected an orthonormal matrix");
      }
    }
  }
  if (!(cv::determinant(r) > 0.0))
    Bad(source, "camera_from_world_rotation", "expected determinant +1");
  const cv::Vec3d t = Translation(c);
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(t[i]) || std::fabs(t[i]) > 1000.0)
      Bad(source, "camera_from_world_translation_m",
          "expected finite numbers of magnitude at most 1000 m");
  }
  if (!(c.CentreInWorld()[2] > 0.0)) {
    Bad(source, "camera_from_world_translation_m", "expected the camera above the floor (z > 0)");
  }
}

}  // namespace

void Camera::Check() const { CheckAs(*this, "camera"); }

std::array<double, 3> Camera::CentreInWorld() const {
  const cv::Vec3d c = -(Rotation(*this).t() * Translation(*this));
  return {c[0], c[1], c[2]};
}

Point2 ImageFromFloor(const Camera& camera, Point2 floor_m) {
  const cv::Vec3d pc =
      Rotation(camera) * cv::Vec3d(floor_m.x, floor_m.y, 0.0) + Translation(camera);
  if (camera.distortion.empty()) {
    return {camera.fx_px * pc[0] / pc[2] + camera.cx_px,
            camera.fy_px * pc[1] / pc[2] + camera.cy_px};
  }
  const std::vector<cv::Point3d> object{{pc[0], pc[1], pc[2]}};
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), Intrinsics(camera),
                    Distortion(camera), image);
  return {image[0].x, image[0].y};
}

std::optional<Point2> PlaneFromImage(const Camera& camera, Point2 image_px, double plane_z_m) {
  cv::Vec3d ray_camera;
  if (camera.distortion.empty()) {
    ray_camera = {(image_px.x - camera.cx_px) / camera.fx_px,
                  (image_px.y - camera.cy_px) / camera.fy_px, 1.0};
  } else {
    const std::vector<cv::Point2d> distorted{{image_px.x, image_px.y}};
    std::vector<cv::Point2d> normalized;
    cv::undistortPoints(
        distorted, normalized, Intrinsics(camera), Distortion(camera), cv::noArray(), cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
    ray_camera = {normalized[0].x, normalized[0].y, 1.0};
  }
  const cv::Matx33d world_from_camera = Rotation(camera).t();
  const cv::Vec3d ray = world_from_camera * ray_camera;
  const auto centre = camera.CentreInWorld();
  // The plane must lie below the camera and the ray must descend toward it.
  if (!(centre[2] > plane_z_m) || !(ray[2] < 0.0)) return std::nullopt;
  const double s = (plane_z_m - centre[2]) / ray[2];
  return Point2{centre[0] + s * ray[0], centre[1] + s * ray[1]};
}

std::optional<Point2> FloorFromImage(const Camera& camera, Point2 image_px) {
  return PlaneFromImage(camera, image_px, 0.0);
}

std::array<double, 9> ImageFromFloorHomography(const Camera& camera) {
  const cv::Matx33d r = Rotation(camera);
  const cv::Vec3d t = Translation(camera);
  const cv::Matx33d rt(r(0, 0), r(0, 1), t[0], r(1, 0), r(1, 1), t[1], r(2, 0), r(2, 1), t[2]);
  const cv::Matx33d h = Intrinsics(camera) * rt;
  return {h(0, 0), h(0, 1), h(0, 2), h(1, 0), h(1, 1), h(1, 2), h(2, 0), h(2, 1), h(2, 2)};
}

Camera CameraFromTrk(const TrkProject& project, int frame, int width_px, int height_px,
                     double height_m) {
  const TrkCoords& c = project.CoordsAt(frame);
  const double kx = c.xscale_px_per_unit / project.metres_per_unit;  // project px per m
  const double ky = c.yscale_px_per_unit / project.metres_per_unit;
  // The video's pixels are the project's scaled along the image axes (a
  // resized clip), which the pinhole's fx and fy take.
  const Point2 scale = project.ScaleToVideo(width_px, height_px);
  const double sn = std::sin(c.angle_rad);
  const double cs = std::cos(c.angle_rad);
  const bool rotated = std::fabs(sn * cs) > 1e-12;
  if (rotated && std::fabs(kx - ky) > 1e-9 * kx) {
    throw core::InputError(project.source, c.line, "coords.framedata.xscale",
                           "unequal x and y scales with a rotated axis are not a camera looking "
                           "straight down; crashlab cannot represent this calibration");
  }
  if (!(height_m > 0.0)) throw core::InputError("", 0, "height_m", "expected > 0");
  Camera cam;
  cam.width_px = width_px;
  cam.height_px = height_px;
  cam.cx_px = (width_px - 1) / 2.0;
  cam.cy_px = (height_px - 1) / 2.0;
  // image - origin = R(-angle) diag(kx, -ky) floor. Looking down, camera z is
  // world -z, and the 2x2 block M = R(-angle) diag(1, -1) (determinant -1)
  // turns floor (x, y) into camera (x, y); diag(fx, fy) / height scales it.
  // With unequal scales the angle is a multiple of 90 degrees, where the
  // scales commute with the rotation up to a swap.
  const bool swapped = std::fabs(sn) > std::fabs(cs);
  cam.fx_px = scale.x * (swapped ? ky : kx) * height_m;
  cam.fy_px = scale.y * (swapped ? kx : ky) * height_m;
  // R(-a) = [[cs, sn], [-sn, cs]]; times diag(1, -1):
  const double m00 = cs, m01 = -sn, m10 = -sn, m11 = -cs;
  cam.rotation_camera_from_world = {m00, m01, 0.0, m10, m11, 0.0, 0.0, 0.0, -1.0};
  // u = fx * x_c / h + cx must equal origin_opencv + ... at the floor origin.
  const double ou = scale.x * c.xorigin_px - kTrackerPixelOffsetPx;
  const double ov = scale.y * c.yorigin_px - kTrackerPixelOffsetPx;
  cam.translation_camera_from_world_m = {(ou - cam.cx_px) / cam.fx_px * height_m,
                                         (ov - cam.cy_px) / cam.fy_px * height_m, height_m};
  CheckAs(cam, project.source);
  return cam;
}

std::string CameraToYaml(const Camera& camera) {
  camera.Check();
  cv::FileStorage fs(
      ".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs.writeComment(
      "crashlab camera: pinhole + OpenCV distortion; pose camera_from_world (floor z = 0, x east, "
      "y north, z up; metres)");
  fs << "image_width" << camera.width_px;
  fs << "image_height" << camera.height_px;
  fs << "camera_matrix" << cv::Mat(Intrinsics(camera));
  // No distortion is written as five zeros, which every OpenCV tool reads.
  fs << "distortion_coefficients"
     << (camera.distortion.empty() ? cv::Mat(cv::Mat::zeros(1, 5, CV_64F)) : Distortion(camera));
  fs << "camera_from_world_rotation" << cv::Mat(Rotation(camera));
  fs << "camera_from_world_translation_m" << cv::Mat(Translation(camera));
  return fs.releaseAndGetString();
}

void SaveCamera(const std::filesystem::path& path, const Camera& camera) {
  core::WriteOutputFile(path, CameraToYaml(camera), path.string());
}

Camera LoadCamera(const std::filesystem::path& path) {
  return ParseCamera(core::ReadInputFile(path.string(), "camera file"), path.string());
}

namespace {

// A plain (unquoted, untagged-as-text) scalar: what OpenCV reads as a number.
bool Plain(const YAML::Node& n) { return n.IsScalar() && n.Tag() != "!"; }

// An opencv-matrix map (rows, cols, dt, data) of at most 16x16 numbers, read
// row by row; `rows` < 0 takes any size.
std::vector<double> ReadMatrix(const YAML::Node& root, const std::string& source, const char* key,
                               int rows, int cols, int* file_rows, int* file_cols) {
  const YAML::Node node = root[key];
  if (!node.IsDefined() || node.IsNull()) throw core::InputError(source, 0, key, "missing");
  if (!node.IsMap()) {
    throw core::InputError(source, core::NodeLine(node), key,
                           "expected an opencv-matrix (rows, cols, dt, data)");
  }
  core::MapReader m(node, source, key);
  const auto r = static_cast<int>(m.Integer("rows", std::nullopt, 0, 16));
  const auto c = static_cast<int>(m.Integer("cols", std::nullopt, 0, 16));
  m.Has("dt");  // OpenCV's element type; the numbers are read as they are
  const YAML::Node data = m.Child("data");
  m.Finish();
  if (!data.IsSequence() || static_cast<int>(data.size()) != r * c) {
    m.Fail("data", "expected a list of rows x cols = " + std::to_string(r * c) + " numbers");
  }
  if (rows >= 0 && (r != rows || c != cols)) {
    throw core::InputError(source, core::NodeLine(node), key,
                           "expected a " + std::to_string(rows) + "x" + std::to_string(cols) +
                               " matrix, got " + std::to_string(r) + "x" + std::to_string(c));
  }
  std::vector<double> values;
  for (const YAML::Node& e : data) {
    double v = 0.0;
    bool ok = Plain(e);
    try {
      if (ok) v = e.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
    if (!ok || !std::isfinite(v) || std::fabs(v) > core::kMaxNumberMagnitude) {
      throw core::InputError(source, core::NodeLine(e), std::string(key) + ".data",
                             "expected finite numbers of magnitude at most 1e6, got '" +
                                 (e.IsScalar() ? e.Scalar() : "a list or map") + "'");
    }
    values.push_back(v);
  }
  if (file_rows) *file_rows = r;
  if (file_cols) *file_cols = c;
  return values;
}

int ReadSize(core::MapReader& m, const char* key) {
  if (m.Has(key) && !Plain(m.Child(key))) m.Fail(key, "expected a whole number, not text");
  return static_cast<int>(m.Integer(key, std::nullopt, 1, 16384));
}

}  // namespace

Camera ParseCamera(const std::string& yaml_text, const std::string& source_name) {
  // Read by yaml-cpp, as every crashlab file is, not by OpenCV's FileStorage:
  // FileStorage aborts the process on some malformed text and never returns
  // on some other (found by fuzz/camera_fuzzer, over several sessions). Its
  // version line ("%YAML:1.0", which no other parser reads) is a comment here.
  if (yaml_text.find_first_not_of(" \t\r\n") == std::string::npos) {
    Bad(source_name, "", "empty file; expected an OpenCV FileStorage YAML camera");
  }
  std::string text = yaml_text;
  if (text.rfind("%YAML:", 0) == 0) text[0] = '#';
  const YAML::Node root = core::ParseYaml(text, source_name);
  if (!root.IsMap()) Bad(source_name, "", "expected a map of camera fields");
  // Other fields (OpenCV's calibration sample writes nframes, flags, ...) are
  // left alone: no Finish().
  core::MapReader fields(root, source_name, "");
  Camera c;
  c.width_px = ReadSize(fields, "image_width");
  c.height_px = ReadSize(fields, "image_height");
  const std::vector<double> k =
      ReadMatrix(root, source_name, "camera_matrix", 3, 3, nullptr, nullptr);
  if (k[1] != 0.0 || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
    Bad(source_name, "camera_matrix", "expected [fx 0 cx; 0 fy cy; 0 0 1] (no skew)");
  }
  c.fx_px = k[0];
  c.fy_px = k[4];
  c.cx_px = k[2];
  c.cy_px = k[5];
  c.distortion.clear();
  if (fields.Has("distortion_coefficients")) {
    int rows = 0, cols = 0;
    c.distortion = ReadMatrix(root, source_name, "distortion_coefficients", -1, -1, &rows, &cols);
    if (!c.distortion.empty() && rows != 1 && cols != 1) {
      Bad(source_name, "distortion_coefficients", "expected a row or column vector");
    }
    // All-zero coefficients are the same camera as none.
    bool all_zero = true;
    for (double v : c.distortion) all_zero = all_zero && v == 0.0;
    if (all_zero && ValidDistortionSize(c.distortion.size())) c.distortion.clear();
  }
  const std::vector<double> r =
      ReadMatrix(root, source_name, "camera_from_world_rotation", 3, 3, nullptr, nullptr);
  std::copy(r.begin(), r.end(), c.rotation_camera_from_world.begin());
  const std::vector<double> t =
      ReadMatrix(root, source_name, "camera_from_world_translation_m", 3, 1, nullptr, nullptr);
  std::copy(t.begin(), t.end(), c.translation_camera_from_world_m.begin());
  CheckAs(c, source_name);
  return c;
}

}  // namespace crashlab::video
