#include "video/render.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "core/random.h"
#include "core/units.h"

namespace crashlab::video {
namespace {

constexpr double kTileM = 0.30;         // floor tiles
constexpr double kGroutM = 0.004;       // dark lines between tiles
constexpr double kTexturePxPerM = 500;  // floor texture resolution (2 mm)
constexpr double kTagSideM = 0.072;     // ArUco tag, black border included (6 cells)
constexpr double kCapRadiusM = 0.035;   // coloured cap
constexpr double kWheelWidthM = 0.025;

// ------------------------------------------------------------------ camera

struct Projector {
  cv::Matx33d K;
  cv::Mat dist;
  cv::Vec3d rvec, tvec;
  cv::Matx33d R;
  cv::Vec3d t;
  cv::Vec3d centre;

  explicit Projector(const Camera& c) {
    K = cv::Matx33d(c.fx_px, 0, c.cx_px, 0, c.fy_px, c.cy_px, 0, 0, 1);
    if (!c.distortion.empty()) dist = cv::Mat(c.distortion, true).reshape(1, 1);
    const auto& r = c.rotation_camera_from_world;
    R = cv::Matx33d(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]);
    t = cv::Vec3d(c.translation_camera_from_world_m[0], c.translation_camera_from_world_m[1],
                  c.translation_camera_from_world_m[2]);
    cv::Rodrigues(cv::Mat(R), rvec);
    tvec = t;
    centre = -(R.t() * t);
  }

  std::vector<cv::Point2d> Project(const std::vector<cv::Point3d>& world) const {
    std::vector<cv::Point2d> image;
    if (world.empty()) return image;
    cv::projectPoints(world, rvec, tvec, K, dist, image);
    return image;
  }

  // Depth along the optical axis (> 0: in front of the camera).
  double Depth(const cv::Point3d& p) const {
    return R(2, 0) * p.x + R(2, 1) * p.y + R(2, 2) * p.z + t[2];
  }
};

// ------------------------------------------------------------------ the static scene

cv::Scalar MarkerColorBgr(const std::string& name) {
  if (name == "red") return {40, 40, 220};
  if (name == "blue") return {210, 90, 30};
  if (name == "green") return {60, 170, 40};
  if (name == "yellow") return {30, 210, 230};
  if (name == "orange") return {20, 130, 240};
  if (name == "purple") return {170, 50, 130};
  if (name == "magenta") return {200, 40, 210};
  if (name == "cyan") return {210, 200, 40};
  if (name == "pink") return {180, 105, 255};
  return {128, 128, 128};
}

// A tile floor in floor coordinates, `kTexturePxPerM` pixels per metre, its
// pixel (0, 0) at floor point `origin` and rows running north to south.
cv::Mat FloorTexture(double x0, double y1, int cols, int rows, unsigned long long seed) {
  cv::Mat tex(rows, cols, CV_32FC3);
  cv::RNG rng(seed ^ 0x5eedf1000ULL);
  cv::Mat speckle(rows, cols, CV_32F);
  rng.fill(speckle, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(speckle, speckle, cv::Size(0, 0), 1.5);
  const cv::Vec3f base(150, 175, 190);  // warm beige linoleum (BGR)
  for (int r = 0; r < rows; ++r) {
    const double y = y1 - (r + 0.5) / kTexturePxPerM;
    const double ty = y / kTileM;
    auto* row = tex.ptr<cv::Vec3f>(r);
    const float* sp = speckle.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      const double x = x0 + (c + 0.5) / kTexturePxPerM;
      const double tx = x / kTileM;
      const double fx = (tx - std::floor(tx)) * kTileM, fy = (ty - std::floor(ty)) * kTileM;
      const bool grout = fx < kGroutM || fy < kGroutM;
      // Each tile a little lighter or darker: a hash of its indices.
      const auto ix = static_cast<long long>(std::floor(tx)),
                 iy = static_cast<long long>(std::floor(ty));
      const unsigned long long h =
          (ix * 73856093LL) ^ (iy * 19349663LL) ^ static_cast<long long>(seed);
      const float shade = 0.9f + 0.2f * static_cast<float>((h >> 3) % 1000) / 1000.0f;
      cv::Vec3f v = grout ? cv::Vec3f(70, 75, 80) : base * shade;
      v += cv::Vec3f(1, 1, 1) * (10.0f * sp[c]);
      row[c] = v;
    }
  }
  return tex;
}

cv::Mat TagTexture(int id);

// A floor tag printed on paper (the white quiet zone one cell wide): each
// pixel it covers is the mean of 4 x 4 samples, each the tag's texel at that
// sample's floor point or the floor already drawn there, so that its edges
// are antialiased as a camera's are, through the lens distortion too.
void DrawFloorTag(const core::FloorTagSpec& tag, const Camera& camera, cv::Mat* bg) {
  const cv::Mat tex = TagTexture(tag.id);  // 8 cells across
  const double texel_per_cell = tex.cols / 8.0;
  const double cell = tag.side_m / 6.0;
  const double h = core::RadFromDeg(tag.heading_deg);
  const double ux = std::cos(h), uy = std::sin(h);  // the tag's up
  const double rx = uy, ry = -ux;                   // its right
  // The paper's image bounds, from points along its edges (a distorting
  // lens bends them).
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  for (int i = 0; i <= 8; ++i) {
    for (int j = 0; j <= 8; ++j) {
      const double a = (i - 4) * cell, b = (j - 4) * cell;
      const Point2 px =
          ImageFromFloor(camera, {tag.x_m + a * rx + b * ux, tag.y_m + a * ry + b * uy});
      umin = std::min(umin, px.x);
      umax = std::max(umax, px.x);
      vmin = std::min(vmin, px.y);
      vmax = std::max(vmax, px.y);
    }
  }
  const int u0 = std::max(0, static_cast<int>(std::floor(umin)) - 2);
  const int u1 = std::min(bg->cols - 1, static_cast<int>(std::ceil(umax)) + 2);
  const int v0 = std::max(0, static_cast<int>(std::floor(vmin)) - 2);
  const int v1 = std::min(bg->rows - 1, static_cast<int>(std::ceil(vmax)) + 2);
  constexpr int kSub = 4;
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      cv::Vec3f& pixel = bg->at<cv::Vec3f>(v, u);
      cv::Vec3f sum(0, 0, 0);
      int on_paper = 0;
      for (int i = 0; i < kSub; ++i) {
        for (int j = 0; j < kSub; ++j) {
          const auto p =
              FloorFromImage(camera, {u - 0.5 + (i + 0.5) / kSub, v - 0.5 + (j + 0.5) / kSub});
          if (!p) {
            sum += pixel;
            continue;
          }
          const double dx = p->x - tag.x_m, dy = p->y - tag.y_m;
          const double col = (((dx * rx + dy * ry) / cell) + 4.0) * texel_per_cell;
          const double row = (4.0 - (dx * ux + dy * uy) / cell) * texel_per_cell;
          if (col >= 0.0 && row >= 0.0 && col < tex.cols && row < tex.rows) {
            sum += tex.at<cv::Vec3f>(static_cast<int>(row), static_cast<int>(col));
            ++on_paper;
          } else {
            sum += pixel;
          }
        }
      }
      if (on_paper > 0) pixel = sum * (1.0f / (kSub * kSub));
    }
  }
}

// The image of the floor, its tags and the lamps, without vehicles (float BGR).
cv::Mat RenderBackground(const core::Scenario& sc, const Camera& camera, const Projector& proj) {
  const int w = camera.width_px, h = camera.height_px;
  // Floor points of every pixel (NaN above the horizon).
  cv::Mat map_x(h, w, CV_32F), map_y(h, w, CV_32F);
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  std::vector<cv::Point2d> floor(static_cast<std::size_t>(w) * h);
  std::vector<char> valid(floor.size(), 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const auto p = FloorFromImage(camera, {static_cast<double>(u), static_cast<double>(v)});
      if (!p) continue;
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      floor[i] = {p->x, p->y};
      valid[i] = 1;
      xmin = std::min(xmin, p->x);
      xmax = std::max(xmax, p->x);
      ymin = std::min(ymin, p->y);
      ymax = std::max(ymax, p->y);
    }
  }
  // Far floor of a tilted camera: keep the texture finite (12 m around the
  // scene); beyond it pixels show the far wall colour.
  const double cx = 0.5 * (xmin + xmax), cy = 0.5 * (ymin + ymax);
  xmin = std::max(xmin, cx - 6.0);
  xmax = std::min(xmax, cx + 6.0);
  ymin = std::max(ymin, cy - 6.0);
  ymax = std::min(ymax, cy + 6.0);
  const int cols = std::max(2, static_cast<int>(std::ceil((xmax - xmin) * kTexturePxPerM)) + 2);
  const int rows = std::max(2, static_cast<int>(std::ceil((ymax - ymin) * kTexturePxPerM)) + 2);
  const cv::Mat tex = FloorTexture(xmin, ymax, cols, rows, sc.seed);
  for (int v = 0; v < h; ++v) {
    float* mx = map_x.ptr<float>(v);
    float* my = map_y.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (!valid[i]) {
        mx[u] = my[u] = -1e6f;
        continue;
      }
      mx[u] = static_cast<float>((floor[i].x - xmin) * kTexturePxPerM - 0.5);
      my[u] = static_cast<float>((ymax - floor[i].y) * kTexturePxPerM - 0.5);
    }
  }
  cv::Mat bg;
  cv::remap(tex, bg, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(95, 100, 105));
  for (const core::FloorTagSpec& t : sc.floor_tags) DrawFloorTag(t, camera, &bg);
  // Lamps: a bright disc with a soft glow on the floor around it.
  for (const core::Light& l : sc.lights) {
    const double depth = proj.Depth({l.x_m, l.y_m, l.z_m});
    if (depth <= 0.0) continue;
    const auto px = proj.Project({{l.x_m, l.y_m, l.z_m}, {l.x_m + 0.02, l.y_m, l.z_m}});
    const double radius = std::max(2.0, cv::norm(px[1] - px[0]));
    cv::Mat glow = cv::Mat::zeros(bg.size(), CV_32F);
    cv::circle(glow, cv::Point(cvRound(px[0].x * 16), cvRound(px[0].y * 16)),
               cvRound(radius * 4 * 16), cv::Scalar(1.0), cv::FILLED, cv::LINE_AA, 4);
    cv::GaussianBlur(glow, glow, cv::Size(0, 0), radius * 2);
    std::vector<cv::Mat> ch;
    cv::split(bg, ch);
    for (auto& c : ch) c += glow * (60.0 * std::min(2.0, l.intensity));
    cv::merge(ch, bg);
    cv::circle(bg, cv::Point(cvRound(px[0].x * 16), cvRound(px[0].y * 16)), cvRound(radius * 16),
               cv::Scalar(235, 250, 255), cv::FILLED, cv::LINE_AA, 4);
  }
  return bg;
}

// The ArUco tag with its white quiet zone (one cell each side), 8 cells wide.
cv::Mat TagTexture(int id) {
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  constexpr int kCellPx = 24;
  cv::Mat tag;
  cv::aruco::drawMarker(dictionary, id, 6 * kCellPx, tag, 1);
  cv::Mat with_zone(8 * kCellPx, 8 * kCellPx, CV_8U, cv::Scalar(255));
  tag.copyTo(with_zone(cv::Rect(kCellPx, kCellPx, 6 * kCellPx, 6 * kCellPx)));
  cv::Mat bgr;
  cv::cvtColor(with_zone, bgr, cv::COLOR_GRAY2BGR);
  cv::Mat out;
  bgr.convertTo(out, CV_32FC3, 0.92);  // printed paper is not pure white
  return out;
}

// ------------------------------------------------------------------ vehicles

using core::Pose;
using core::PoseAt;

cv::Point3d Local(const Pose& p, double lx, double ly, double z) {
  const double c = std::cos(p.heading), s = std::sin(p.heading);
  return {p.x + c * lx - s * ly, p.y + s * lx + c * ly, z};
}

void FillPoly(cv::Mat& img, const std::vector<cv::Point2d>& pts, const cv::Scalar& color,
              cv::Point2d offset) {
  std::vector<cv::Point> fixed;
  fixed.reserve(pts.size());
  for (const auto& p : pts) {
    fixed.emplace_back(cvRound((p.x - offset.x) * 16), cvRound((p.y - offset.y) * 16));
  }
  cv::fillConvexPoly(img, fixed, color, cv::LINE_AA, 4);
}

// Draws a box (local footprint centre (cx, cy), half sizes, from z0 to z1): the
// faces that look toward the camera, shaded.
void DrawBox(cv::Mat& img, const Projector& proj, const Pose& pose, double cx, double cy, double hx,
             double hy, double z0, double z1, const cv::Scalar& top, const cv::Scalar& side,
             cv::Point2d offset) {
  const double lx[4] = {cx + hx, cx - hx, cx - hx, cx + hx};
  const double ly[4] = {cy + hy, cy + hy, cy - hy, cy - hy};
  std::vector<cv::Point3d> pts;
  for (int k = 0; k < 4; ++k) pts.push_back(Local(pose, lx[k], ly[k], z0));
  for (int k = 0; k < 4; ++k) pts.push_back(Local(pose, lx[k], ly[k], z1));
  const auto px = proj.Project(pts);
  for (int k = 0; k < 4; ++k) {
    const int k2 = (k + 1) % 4;
    // Outward normal of the side face k..k2 and whether it faces the camera.
    const cv::Point3d mid = 0.5 * (pts[k] + pts[k2]);
    const cv::Point3d centre = Local(pose, cx, cy, z0);
    const cv::Vec3d normal(mid.x - centre.x, mid.y - centre.y, 0.0);
    const cv::Vec3d to_cam(proj.centre[0] - mid.x, proj.centre[1] - mid.y,
                           proj.centre[2] - 0.5 * (z0 + z1));
    if (normal.dot(to_cam) <= 0.0) continue;
    // Lit from above and the north-west a little.
    const double light = 0.75 + 0.2 * normal.dot(cv::Vec3d(-0.6, 0.8, 0)) / cv::norm(normal);
    FillPoly(img, {px[k], px[k2], px[k2 + 4], px[k + 4]}, side * light, offset);
  }
  FillPoly(img, {px[4], px[5], px[6], px[7]}, top, offset);
}

struct VehicleLook {
  const core::VehicleSpec* spec;
  cv::Mat tag;  // empty unless an ArUco marker
  // The tag area-sampled to `tag_side_px`, its last size in the image (it
  // changes little from one sub-frame to the next).
  cv::Mat tag_scaled;
  int tag_side_px = 0;
  cv::Scalar cap;
  bool has_cap = false;
};

// Draws one vehicle into `img`, whose pixel (0, 0) is image pixel `offset`.
void DrawVehicle(cv::Mat& img, const Projector& proj, VehicleLook& look, const Pose& pose,
                 cv::Point2d offset) {
  const core::VehicleSpec& v = *look.spec;
  const double r = v.wheels.radius_m;
  const cv::Scalar tyre(28, 28, 30);
  for (double side : {1.0, -1.0}) {
    DrawBox(img, proj, pose, v.wheels.axle_x_m, side * 0.5 * v.wheels.track_m, r,
            0.5 * kWheelWidthM, 0.0, 2.0 * r, tyre * 1.3, tyre, offset);
  }
  const double clearance = 0.01;  // the chassis box sits on its wheels and caster
  DrawBox(img, proj, pose, 0.0, 0.0, 0.5 * v.length_m, 0.5 * v.width_m, clearance, v.height_m,
          cv::Scalar(200, 200, 196), cv::Scalar(150, 150, 146), offset);
  // The marker lies on the top face, at height_m: the plane the tracker maps
  // it to (drawn after the face, so no depth offset is needed; half a
  // millimetre above it, as before, moved it 0.1-0.3 mm outward in the image
  // of a camera 1 m up, a bias the reconstruction of an impact could see).
  const double z = v.height_m;
  if (!look.tag.empty()) {
    // Tag "up" along the vehicle's forward axis: corners TL, TR, BR, BL of the
    // texture at front-left, front-right, rear-right, rear-left.
    const double a = 0.5 * kTagSideM * 8.0 / 6.0;
    const auto px = proj.Project({Local(pose, a, a, z), Local(pose, a, -a, z),
                                  Local(pose, -a, -a, z), Local(pose, -a, a, z)});
    // Area-sampled first to about the tag's size in the image: warping the
    // fine texture straight down with bilinear taps would alias, putting
    // every edge on the pixel grid (edges along the direction of travel, not
    // averaged by the motion blur, then stay there: a bias of 0.1-0.2 px
    // across the path, seen by every corner refinement).
    double side_px = 0.0;
    for (int k = 0; k < 4; ++k) side_px += 0.25 * cv::norm(px[(k + 1) % 4] - px[k]);
    const int m = std::min(look.tag.cols, std::max(8, static_cast<int>(std::ceil(side_px))));
    if (m != look.tag_side_px) {
      if (m < look.tag.cols) {
        cv::resize(look.tag, look.tag_scaled, cv::Size(m, m), 0, 0, cv::INTER_AREA);
      } else {
        look.tag_scaled = look.tag;
      }
      look.tag_side_px = m;
    }
    const cv::Mat& texture = look.tag_scaled;
    const float n = static_cast<float>(texture.cols);
    const cv::Point2f src[4] = {
        {-0.5f, -0.5f}, {n - 0.5f, -0.5f}, {n - 0.5f, n - 0.5f}, {-0.5f, n - 0.5f}};
    cv::Point2f dst[4];
    for (int k = 0; k < 4; ++k) {
      dst[k] = cv::Point2f(static_cast<float>(px[k].x - offset.x),
                           static_cast<float>(px[k].y - offset.y));
    }
    const cv::Mat H = cv::getPerspectiveTransform(src, dst);
    cv::warpPerspective(texture, img, H, img.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  } else if (look.has_cap) {
    std::vector<cv::Point3d> rim;
    for (int k = 0; k < 48; ++k) {
      const double phi = 2.0 * M_PI * k / 48;
      rim.push_back(Local(pose, kCapRadiusM * std::cos(phi), kCapRadiusM * std::sin(phi), z));
    }
    FillPoly(img, proj.Project(rim), look.cap, offset);
  }
}

// Image bounding box of a vehicle (with its wheels) at a pose, padded.
cv::Rect VehicleBox(const Projector& proj, const core::VehicleSpec& v, const Pose& pose,
                    cv::Size image) {
  const double hx = 0.5 * v.length_m + 0.01, hy = 0.5 * v.wheels.track_m + kWheelWidthM;
  std::vector<cv::Point3d> pts;
  for (double z : {0.0, v.height_m + 0.001}) {
    for (double sx : {-1.0, 1.0}) {
      for (double sy : {-1.0, 1.0}) pts.push_back(Local(pose, sx * hx, sy * hy, z));
    }
  }
  const auto px = proj.Project(pts);
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  for (const auto& p : px) {
    u0 = std::min(u0, p.x);
    v0 = std::min(v0, p.y);
    u1 = std::max(u1, p.x);
    v1 = std::max(v1, p.y);
  }
  const cv::Rect box(
      cv::Point(static_cast<int>(std::floor(u0)) - 3, static_cast<int>(std::floor(v0)) - 3),
      cv::Point(static_cast<int>(std::ceil(u1)) + 4, static_cast<int>(std::ceil(v1)) + 4));
  return box & cv::Rect(cv::Point(0, 0), image);
}

}  // namespace

Camera CameraForScene(const core::CameraSpec& spec, const std::vector<core::VehicleSpec>& vehicles,
                      const std::vector<core::TrajectorySample>& trajectory) {
  // The region to frame: every path, padded by the largest vehicle.
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (const auto& s : trajectory) {
    xmin = std::min(xmin, s.x_m);
    xmax = std::max(xmax, s.x_m);
    ymin = std::min(ymin, s.y_m);
    ymax = std::max(ymax, s.y_m);
  }
  double pad = 0.05;
  for (const auto& v : vehicles)
    pad = std::max(pad, 0.5 * std::hypot(v.length_m, v.width_m) + 0.05);
  if (trajectory.empty()) xmin = xmax = ymin = ymax = 0.0;
  xmin -= pad;
  xmax += pad;
  ymin -= pad;
  ymax += pad;
  const double look_x = spec.look_at_m ? (*spec.look_at_m)[0] : 0.5 * (xmin + xmax);
  const double look_y = spec.look_at_m ? (*spec.look_at_m)[1] : 0.5 * (ymin + ymax);

  Camera cam;
  cam.width_px = spec.width_px;
  cam.height_px = spec.height_px;
  cam.fx_px = cam.fy_px = 0.5 * spec.width_px / std::tan(0.5 * core::RadFromDeg(spec.fov_deg));
  cam.cx_px = 0.5 * (spec.width_px - 1);
  cam.cy_px = 0.5 * (spec.height_px - 1);
  cam.distortion = spec.distortion;
  const double tilt = core::RadFromDeg(spec.tilt_deg);
  auto place = [&](double height) {
    // Centre south of the look-at point; optical axis through it.
    const cv::Vec3d c(look_x, look_y - height * std::tan(tilt), height);
    const cv::Vec3d z = cv::normalize(cv::Vec3d(look_x, look_y, 0.0) - c);
    const cv::Vec3d x(1, 0, 0);
    const cv::Vec3d y = z.cross(x);
    const cv::Matx33d R(x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]);
    const cv::Vec3d t = -(R * c);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) cam.rotation_camera_from_world[3 * i + j] = R(i, j);
      cam.translation_camera_from_world_m[i] = t[i];
    }
  };
  if (spec.height_m > 0.0) {
    place(spec.height_m);
  } else {
    // Raise the camera until the padded region's corners (at chassis height)
    // fall inside the image with a 3 % border.
    double height = 0.3;
    for (int iter = 0; iter < 200; ++iter, height *= 1.05) {
      place(height);
      const Projector proj(cam);
      bool inside = true;
      for (double x : {xmin, xmax}) {
        for (double y : {ymin, ymax}) {
          for (double z : {0.0, 0.1}) {
            const cv::Point3d p(x, y, z);
            if (proj.Depth(p) <= 0.0) {
              inside = false;
              continue;
            }
            const auto px = proj.Project({p})[0];
            inside = inside && px.x > 0.03 * cam.width_px && px.x < 0.97 * cam.width_px &&
                     px.y > 0.03 * cam.height_px && px.y < 0.97 * cam.height_px;
          }
        }
      }
      if (inside) break;
    }
  }
  cam.Check();
  return cam;
}

void RenderOptions::Check() const {
  auto fail = [](const char* field, const std::string& what) {
    throw core::InputError("", 0, std::string("--") + field, what);
  };
  if (!(fps > 0.0 && fps <= 1000.0)) fail("fps", "expected 0 < fps <= 1000");
  // (A part in 1e9 over: "8.333 ms" at 120 fps is the whole interval, not
  // more, whatever the rounding of milliseconds to seconds.)
  if (!(exposure_s >= 0.0 && exposure_s <= (1.0 + 1e-9) / fps)) {
    fail("exposure", "expected 0 <= exposure <= one frame interval");
  }
  if (subframes < 1 || subframes > 64) fail("subframes", "expected 1..64");
  if (!(noise_sigma >= 0.0 && noise_sigma <= 50.0)) fail("noise", "expected 0..50 grey levels");
  if (!(vignetting >= 0.0 && vignetting <= 1.0)) fail("vignetting", "expected 0..1");
  if (jpeg_quality < 0 || jpeg_quality > 100) fail("jpeg-quality", "expected 0 (off) or 1..100");
}

std::string RenderSummary::BriefReport() const {
  char text[128];
  std::snprintf(text, sizeof(text), "rendered %d frames in %.1f s (%.1f frames/s)", frames, wall_s,
                wall_s > 0 ? frames / wall_s : 0.0);
  return text;
}

RenderResult RenderFootage(const core::Scenario& sc,
                           const std::vector<core::TrajectorySample>& traj, const Camera& camera,
                           const RenderOptions& options, const std::filesystem::path& video_path,
                           const RenderProgress& progress) {
  options.Check();
  camera.Check();
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(sc.vehicles.size());
  CRASHLAB_CHECK(n > 0 && !traj.empty() && traj.size() % n == 0,
                 "trajectory does not fit the scenario");
  const double dt = 1.0 / sc.physics_rate_hz;
  const double duration = static_cast<double>(traj.size() / n - 1) * dt;
  const Projector proj(camera);
  const cv::Size size(camera.width_px, camera.height_px);

  const cv::Mat background = RenderBackground(sc, camera, proj);
  std::vector<VehicleLook> looks(n);
  for (int i = 0; i < n; ++i) {
    looks[i].spec = &sc.vehicles[i];
    if (sc.vehicles[i].marker.aruco_id >= 0)
      looks[i].tag = TagTexture(sc.vehicles[i].marker.aruco_id);
    if (!sc.vehicles[i].marker.color.empty()) {
      looks[i].cap = MarkerColorBgr(sc.vehicles[i].marker.color);
      looks[i].has_cap = true;
    }
  }
  // Vignetting: cos^4-like fall-off to (1 - vignetting) at the corners.
  cv::Mat vignette(size, CV_32F);
  const double rmax = std::hypot(camera.cx_px, camera.cy_px);
  for (int v = 0; v < size.height; ++v) {
    float* row = vignette.ptr<float>(v);
    for (int u = 0; u < size.width; ++u) {
      const double r2 =
          (std::pow(u - camera.cx_px, 2) + std::pow(v - camera.cy_px, 2)) / (rmax * rmax);
      row[u] = static_cast<float>(1.0 - options.vignetting * r2 * r2);
    }
  }
  cv::Mat vignette3;
  cv::merge(std::vector<cv::Mat>{vignette, vignette, vignette}, vignette3);

  const std::filesystem::path tmp =
      video_path.parent_path() / (video_path.stem().string() + ".tmp." +
                                  std::to_string(::getpid()) + video_path.extension().string());
  cv::VideoWriter writer(tmp.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                         options.fps, size, true);
  if (!writer.isOpened()) {
    throw core::InputError(video_path.string(), 0, "",
                           "cannot open an H.264 video writer (FFmpeg)");
  }

  RenderResult result;
  const int frames = static_cast<int>(std::floor(duration * options.fps + 1e-9)) + 1;
  core::Rng frame_seeds(options.seed, core::RandomStream::kRenderNoise);
  cv::Mat acc, tmp_roi, frame8;
  std::vector<int> order(n);
  for (int k = 0; k < frames; ++k) {
    const double t_k = k / options.fps;
    acc = background * static_cast<double>(options.subframes);
    const int subs = options.exposure_s > 0.0 ? options.subframes : 1;
    for (int s = 0; s < subs; ++s) {
      const double ts =
          options.exposure_s > 0.0 ? t_k + options.exposure_s * ((s + 0.5) / subs - 0.5) : t_k;
      std::vector<Pose> poses(n);
      cv::Rect roi;
      for (int i = 0; i < n; ++i) {
        poses[i] = PoseAt(traj, n, i, dt, ts);
        const cv::Rect b = VehicleBox(proj, sc.vehicles[i], poses[i], size);
        roi = roi.area() == 0 ? b : (roi | b);
      }
      if (roi.area() == 0) continue;
      // Far vehicles first (painter's algorithm).
      for (int i = 0; i < n; ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](int a, int b) {
        return proj.Depth({poses[a].x, poses[a].y, 0}) > proj.Depth({poses[b].x, poses[b].y, 0});
      });
      tmp_roi = background(roi).clone();
      for (int i : order) {
        DrawVehicle(tmp_roi, proj, looks[i], poses[i], cv::Point2d(roi.x, roi.y));
      }
      // acc += (tmp - background) * (subframes / subs)
      cv::Mat acc_roi = acc(roi);
      acc_roi += (tmp_roi - background(roi)) * (static_cast<double>(options.subframes) / subs);
    }
    cv::Mat img = acc / static_cast<double>(options.subframes);
    cv::multiply(img, vignette3, img);
    if (options.noise_sigma > 0.0) {
      cv::Mat noise(size, CV_32FC3);
      cv::RNG rng(frame_seeds.NextU64());
      rng.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
      img += noise;
    }
    img.convertTo(frame8, CV_8UC3);
    if (options.jpeg_quality > 0) {
      std::vector<unsigned char> jpeg;
      cv::imencode(".jpg", frame8, jpeg, {cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality});
      frame8 = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    }
    writer.write(frame8);

    for (int i = 0; i < n; ++i) {
      const Pose p = PoseAt(traj, n, i, dt, std::min(t_k, duration));
      const auto px = proj.Project({{p.x, p.y, sc.vehicles[i].height_m}})[0];
      result.truth.push_back({t_k, k, i, p.x, p.y, p.heading, px.x, px.y});
    }
    if (progress) progress(k + 1, frames);
  }
  writer.release();
  std::error_code ec;
  std::filesystem::rename(tmp, video_path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw core::InputError(video_path.string(), 0, "", "cannot move the video into place");
  }
  result.summary.frames = frames;
  result.summary.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::string TruthCsv(const std::vector<std::string>& names, const std::vector<TruthSample>& truth) {
  std::string out = "t_s,frame,vehicle,x_m,y_m,heading_deg,u_px,v_px\n";
  char line[256];
  for (const auto& s : truth) {
    const int len = std::snprintf(line, sizeof(line), "%.6f,%d,%s,%.7f,%.7f,%.6f,%.4f,%.4f\n",
                                  s.t_s, s.frame, names.at(s.vehicle).c_str(), s.x_m, s.y_m,
                                  core::DegFromRad(s.heading_rad), s.u_px, s.v_px);
    out.append(line, len);
  }
  return out;
}

}  // namespace crashlab::video
