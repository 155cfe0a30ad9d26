#include "video/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/units.h"
#include "video/clip.h"

namespace crashlab::video {
namespace {

// A small CSV table: header names to column indices, rows with line numbers.
struct Csv {
  std::map<std::string, int> columns;
  std::vector<std::pair<int, std::vector<std::string>>> rows;
};

Csv ParseCsv(const std::string& text, const std::string& path,
             const std::vector<std::string>& required) {
  std::vector<core::CsvRow> rows =
      core::ParseCsv(text, path, {.trim = true, .comments = true, .max_rows = 100000});
  if (rows.empty()) throw core::InputError(path, 0, "", "empty file (no header)");
  Csv csv;
  for (std::size_t i = 0; i < rows[0].fields.size(); ++i) {
    csv.columns[rows[0].fields[i]] = static_cast<int>(i);
  }
  for (const std::string& r : required) {
    if (csv.columns.count(r) == 0) {
      throw core::InputError(path, rows[0].line, r, "missing column (the header needs " + r + ")");
    }
  }
  for (std::size_t i = 1; i < rows.size(); ++i) {
    csv.rows.emplace_back(rows[i].line, std::move(rows[i].fields));
  }
  return csv;
}

double Field(const Csv& csv, const std::pair<int, std::vector<std::string>>& row,
             const std::string& column, const std::string& path,
             std::optional<double> fallback = {}) {
  const auto it = csv.columns.find(column);
  if (it == csv.columns.end() || it->second >= static_cast<int>(row.second.size()) ||
      row.second[it->second].empty()) {
    if (fallback) return *fallback;
    throw core::InputError(path, row.first, column, "missing value");
  }
  const std::string& text = row.second[it->second];
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) {
    throw core::InputError(path, row.first, column, "expected a number, got '" + text + "'");
  }
  return v;
}

cv::Matx33d IntrinsicMatrix(const Camera& c) {
  return cv::Matx33d(c.fx_px, 0, c.cx_px, 0, c.fy_px, c.cy_px, 0, 0, 1);
}

cv::Mat Distortion(const Camera& c) {
  return c.distortion.empty() ? cv::Mat::zeros(1, 5, CV_64F)
                              : cv::Mat(c.distortion, true).reshape(1, 1);
}

void SetPose(Camera& c, const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) c.rotation_camera_from_world[3 * i + j] = R.at<double>(i, j);
    c.translation_camera_from_world_m[i] = tvec.at<double>(i);
  }
}

// Reprojection statistics of `camera` on the correspondences.
void Reproject(const Camera& camera, const std::vector<cv::Point3d>& world,
               const std::vector<cv::Point2d>& image, CalibrationSummary* s) {
  cv::Mat R(3, 3, CV_64F), rvec;
  for (int i = 0; i < 9; ++i) R.at<double>(i / 3, i % 3) = camera.rotation_camera_from_world[i];
  cv::Rodrigues(R, rvec);
  const cv::Mat tvec =
      (cv::Mat_<double>(3, 1) << camera.translation_camera_from_world_m[0],
       camera.translation_camera_from_world_m[1], camera.translation_camera_from_world_m[2]);
  std::vector<cv::Point2d> projected;
  cv::projectPoints(world, rvec, tvec, IntrinsicMatrix(camera), Distortion(camera), projected);
  double sum2 = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < image.size(); ++i) {
    const double e = cv::norm(projected[i] - image[i]);
    sum2 += e * e;
    worst = std::max(worst, e);
  }
  s->points = static_cast<int>(image.size());
  s->rms_px = std::sqrt(sum2 / std::max<std::size_t>(1, image.size()));
  s->max_px = worst;
}

// An image file decoded, or empty when it is none: a FIFO or a device is
// refused before it is opened (it would block or never end), a PNG or JPEG
// declaring an absurd size before it is decoded (OpenCV would fail an
// assertion or allocate gigabytes).
cv::Mat ReadStill(const std::string& path) {
  core::RequireRegularFile(path, "image or video");
  std::string header(256 << 10, '\0');
  {
    std::ifstream in(path, std::ios::binary);
    in.read(header.data(), static_cast<std::streamsize>(header.size()));
    header.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  }
  CheckImageHeader(header, path);
  try {
    return cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw core::InputError(path, 0, "", "cannot decode the image: " + e.msg);
  }
}

cv::Mat FirstFrame(const std::string& path) {
  cv::Mat img = ReadStill(path);
  if (!img.empty()) return img;
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  if (cap.isOpened()) cap.read(img);
  return img;
}

}  // namespace

std::string CalibrationSummary::BriefReport() const {
  char text[160];
  std::snprintf(text, sizeof(text), "%d points, reprojection error %.3f px RMS (%.3f px max)%s",
                points, rms_px, max_px, ok ? "" : ": TOO LARGE");
  return text;
}

void FloorPoseOptions::Check() const {
  if (!(max_rms_px > 0.0)) throw core::InputError("", 0, "max_rms_px", "expected > 0 px");
}

void CheckerboardOptions::Check() const {
  auto bad = [](const char* field, const std::string& what) {
    throw core::InputError("", 0, field, what);
  };
  if (inner_cols < 2)
    bad("inner_cols", "expected >= 2 (the board needs at least 2x2 inner corners)");
  if (inner_rows < 2)
    bad("inner_rows", "expected >= 2 (the board needs at least 2x2 inner corners)");
  if (!(square_m > 0.0)) bad("square_m", "expected > 0 m");
  if (max_frames < 3) bad("max_frames", "expected >= 3");
}

std::vector<FloorCorrespondence> LoadFloorPoints(const std::string& path) {
  return ParseFloorPoints(core::ReadInputFile(path, "floor points file"), path);
}

std::vector<FloorCorrespondence> ParseFloorPoints(const std::string& text,
                                                  const std::string& path) {
  const Csv csv = ParseCsv(text, path, {"u_px", "v_px", "x_m", "y_m"});
  std::vector<FloorCorrespondence> points;
  for (const auto& row : csv.rows) {
    FloorCorrespondence p;
    p.image_px = {Field(csv, row, "u_px", path), Field(csv, row, "v_px", path)};
    p.floor_m = {Field(csv, row, "x_m", path), Field(csv, row, "y_m", path)};
    p.line = row.first;
    points.push_back(p);
  }
  if (points.size() < 4) {
    throw core::InputError(path, 0, "",
                           "need at least 4 floor points, got " + std::to_string(points.size()));
  }
  return points;
}

CalibrationResult CalibrateFloorPose(const Camera& camera,
                                     const std::vector<FloorCorrespondence>& points,
                                     const FloorPoseOptions& options, const std::string& source) {
  options.Check();
  if (points.size() < 4) {
    throw core::InputError(source, 0, "",
                           "need at least 4 floor points, got " + std::to_string(points.size()));
  }
  std::vector<cv::Point3d> world;
  std::vector<cv::Point2d> image;
  for (const auto& p : points) {
    world.emplace_back(p.floor_m.x, p.floor_m.y, 0.0);
    image.emplace_back(p.image_px.x, p.image_px.y);
  }
  // Points all on one line (or one point) fix no plane.
  {
    cv::Mat m(static_cast<int>(world.size()), 2, CV_64F);
    for (int i = 0; i < m.rows; ++i) {
      m.at<double>(i, 0) = world[i].x;
      m.at<double>(i, 1) = world[i].y;
    }
    cv::Mat mean;
    cv::reduce(m, mean, 0, cv::REDUCE_AVG);
    m -= cv::repeat(mean, m.rows, 1);
    cv::SVD svd(m);
    if (svd.w.at<double>(1) < 1e-3 * svd.w.at<double>(0)) {
      throw core::InputError(source, 0, "", "the floor points lie on one line: they fix no plane");
    }
  }

  CalibrationResult result;
  result.camera = camera;
  Camera& cam = result.camera;
  cv::Mat rvec, tvec;
  if (options.intrinsics_known) {
    cv::solvePnP(world, image, IntrinsicMatrix(cam), Distortion(cam), rvec, tvec, false,
                 cv::SOLVEPNP_IPPE);
    cv::solvePnPRefineLM(world, image, IntrinsicMatrix(cam), Distortion(cam), rvec, tvec);
  } else {
    // One planar view: the focal length, with the principal point fixed at
    // the centre, square pixels and no distortion.
    std::vector<std::vector<cv::Point3f>> obj(1);
    std::vector<std::vector<cv::Point2f>> img(1);
    for (std::size_t i = 0; i < world.size(); ++i) {
      obj[0].emplace_back(static_cast<float>(world[i].x), static_cast<float>(world[i].y), 0.0f);
      img[0].emplace_back(static_cast<float>(image[i].x), static_cast<float>(image[i].y));
    }
    cv::Mat K = cv::Mat(IntrinsicMatrix(cam)).clone(), dist = cv::Mat::zeros(1, 5, CV_64F);
    std::vector<cv::Mat> rvecs, tvecs;
    const int flags = cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_PRINCIPAL_POINT |
                      cv::CALIB_FIX_ASPECT_RATIO | cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K1 |
                      cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3;
    cv::calibrateCamera(obj, img, cv::Size(cam.width_px, cam.height_px), K, dist, rvecs, tvecs,
                        flags);
    cam.fx_px = K.at<double>(0, 0);
    cam.fy_px = K.at<double>(1, 1);
    cam.distortion.clear();
    rvec = rvecs[0];
    tvec = tvecs[0];
  }
  SetPose(cam, rvec, tvec);
  if (!(cam.CentreInWorld()[2] > 0.0)) {
    throw core::InputError(source, 0, "",
                           "the solution puts the camera below the floor: check that u/v and "
                           "x/y are not swapped and that y points north (away from the camera)");
  }
  Reproject(cam, world, image, &result.summary);
  result.summary.ok = result.summary.rms_px <= options.max_rms_px;
  if (!options.intrinsics_known) {
    // The optical axis's angle from straight down: below ~10 degrees the
    // focal length trades against the height and is not determined.
    const double axis_z = -cam.rotation_camera_from_world[8];
    const double tilt_deg = core::DegFromRad(std::acos(std::clamp(axis_z, -1.0, 1.0)));
    if (tilt_deg < 10.0) {
      result.summary.warnings.push_back(
          "the camera looks nearly straight down (" + std::to_string(tilt_deg) +
          " deg): the focal length is not determined by floor points; give the intrinsics "
          "(--intrinsics or --checkerboard)");
    }
  }
  if (points.size() < 6) {
    result.summary.warnings.push_back(
        "only " + std::to_string(points.size()) +
        " points: the reprojection error says little about the calibration's accuracy; use 6 or "
        "more, spread over the floor");
  }
  return result;
}

void ImageSize(const std::string& path, int* width_px, int* height_px) {
  const cv::Mat img = FirstFrame(path);
  if (img.empty()) throw core::InputError(path, 0, "", "cannot read an image or video");
  *width_px = img.cols;
  *height_px = img.rows;
}

std::vector<FloorTag> LoadFloorTags(const std::string& path) {
  return ParseFloorTags(core::ReadInputFile(path, "floor tags file"), path);
}

std::vector<FloorTag> ParseFloorTags(const std::string& text, const std::string& path) {
  const Csv csv = ParseCsv(text, path, {"id", "x_m", "y_m", "side_m"});
  std::vector<FloorTag> tags;
  for (const auto& row : csv.rows) {
    FloorTag t;
    const double id = Field(csv, row, "id", path);
    if (id < 0 || id > 49 || id != std::floor(id)) {
      throw core::InputError(path, row.first, "id", "expected a 4x4_50 tag id, 0..49");
    }
    t.id = static_cast<int>(id);
    t.x_m = Field(csv, row, "x_m", path);
    t.y_m = Field(csv, row, "y_m", path);
    t.side_m = Field(csv, row, "side_m", path);
    if (!(t.side_m > 0.0)) throw core::InputError(path, row.first, "side_m", "expected > 0");
    t.heading_deg = Field(csv, row, "heading_deg", path, 90.0);
    t.line = row.first;
    for (const auto& other : tags) {
      if (other.id == t.id) {
        throw core::InputError(path, row.first, "id", "tag id " + std::to_string(t.id) + " twice");
      }
    }
    tags.push_back(t);
  }
  if (tags.empty()) throw core::InputError(path, 0, "", "no tags listed");
  return tags;
}

std::vector<FloorCorrespondence> DetectFloorTags(const std::string& image_path,
                                                 const std::vector<FloorTag>& tags, int* width_px,
                                                 int* height_px) {
  const cv::Mat img = FirstFrame(image_path);
  if (img.empty()) throw core::InputError(image_path, 0, "", "cannot read an image or video");
  *width_px = img.cols;
  *height_px = img.rows;
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(img, dictionary, corners, ids, params);
  std::vector<FloorCorrespondence> out;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const auto tag =
        std::find_if(tags.begin(), tags.end(), [&](const FloorTag& t) { return t.id == ids[k]; });
    if (tag == tags.end()) continue;
    const double h = core::RadFromDeg(tag->heading_deg), a = 0.5 * tag->side_m;
    const double ux = std::cos(h), uy = std::sin(h);  // the tag's "up"
    const double rx = uy, ry = -ux;                   // its right
    // OpenCV's corner order: top-left, top-right, bottom-right, bottom-left.
    const double sx[4] = {-1, 1, 1, -1}, sy[4] = {1, 1, -1, -1};
    for (int c = 0; c < 4; ++c) {
      FloorCorrespondence p;
      p.image_px = {corners[k][c].x, corners[k][c].y};
      p.floor_m = {tag->x_m + a * (sx[c] * rx + sy[c] * ux),
                   tag->y_m + a * (sx[c] * ry + sy[c] * uy)};
      p.line = tag->line;
      out.push_back(p);
    }
  }
  if (out.empty()) {
    throw core::InputError(image_path, 0, "",
                           "none of the listed floor tags was found in the image");
  }
  return out;
}

CalibrationResult CalibrateIntrinsics(const std::vector<std::string>& paths,
                                      const CheckerboardOptions& options) {
  options.Check();
  const cv::Size pattern(options.inner_cols, options.inner_rows);
  std::vector<cv::Point3f> board;
  for (int r = 0; r < options.inner_rows; ++r) {
    for (int c = 0; c < options.inner_cols; ++c) {
      board.emplace_back(static_cast<float>(c * options.square_m),
                         static_cast<float>(r * options.square_m), 0.0f);
    }
  }
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  cv::Size size;
  auto use_view = [&](const cv::Mat& bgr, const std::string& path) {
    if (size.area() == 0) size = bgr.size();
    if (bgr.size() != size) {
      throw core::InputError(path, 0, "", "the calibration images differ in size");
    }
    cv::Mat grey;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCorners(grey, pattern, corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
      return;
    }
    cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
    obj.push_back(board);
    img.push_back(corners);
  };
  int views = 0;
  for (const std::string& path : paths) {
    cv::Mat still = ReadStill(path);
    if (!still.empty()) {
      ++views;
      use_view(still, path);
      continue;
    }
    cv::VideoCapture cap(path, cv::CAP_FFMPEG);
    if (!cap.isOpened()) throw core::InputError(path, 0, "", "cannot read an image or video");
    const int frames = std::max(1, static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)));
    const int stride = std::max(1, frames / options.max_frames);
    cv::Mat frame;
    for (int i = 0; cap.read(frame); ++i) {
      if (i % stride != 0) continue;
      ++views;
      use_view(frame, path);
    }
  }
  if (obj.size() < 3) {
    throw core::InputError(paths.empty() ? std::string() : paths.front(), 0, "",
                           "the whole checkerboard (" + std::to_string(options.inner_cols) + "x" +
                               std::to_string(options.inner_rows) +
                               " inner corners) was found in " + std::to_string(obj.size()) +
                               " of " + std::to_string(views) + " views; at least 3 are needed");
  }
  cv::Mat K, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  const double rms = cv::calibrateCamera(obj, img, size, K, dist, rvecs, tvecs);
  CalibrationResult result;
  Camera& cam = result.camera;
  cam.width_px = size.width;
  cam.height_px = size.height;
  cam.fx_px = K.at<double>(0, 0);
  cam.fy_px = K.at<double>(1, 1);
  cam.cx_px = K.at<double>(0, 2);
  cam.cy_px = K.at<double>(1, 2);
  cam.distortion.assign(dist.begin<double>(), dist.end<double>());
  result.summary.points = static_cast<int>(obj.size() * board.size());
  result.summary.rms_px = rms;
  for (std::size_t v = 0; v < obj.size(); ++v) {
    std::vector<cv::Point2f> projected;
    cv::projectPoints(obj[v], rvecs[v], tvecs[v], K, dist, projected);
    for (std::size_t i = 0; i < projected.size(); ++i) {
      result.summary.max_px =
          std::max(result.summary.max_px, static_cast<double>(cv::norm(projected[i] - img[v][i])));
    }
  }
  result.summary.ok = rms < 1.0;
  if (obj.size() < 10) {
    result.summary.warnings.push_back("only " + std::to_string(obj.size()) +
                                      " views of the board: 10-20, tilted every way, calibrate "
                                      "the distortion well");
  }
  return result;
}

}  // namespace crashlab::video
