// Pixels to floor metres (video/floor_mapping.h): a camera or a Tracker
// calibration behind one type; then headings.
#include "video/floor_mapping.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/units.h"
#include "video/tracker.h"
#include "video/tracker_internal.h"
#include "video/trk.h"

namespace crashlab::video {
namespace {

void Headings(double min_speed, TrackResult& result) {
  std::map<int, std::vector<Detection*>> by_vehicle;
  for (Detection& p : result.points) {
    if (p.found() && p.floor_m) by_vehicle[p.vehicle].push_back(&p);
  }
  for (auto& [v, pts] : by_vehicle) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (pts[i]->heading_rad) continue;  // a tag's own axis
      const Detection* a = pts[i];
      const Detection* b = pts[i];
      if (i > 0 && pts[i]->frame - pts[i - 1]->frame <= 2) a = pts[i - 1];
      if (i + 1 < pts.size() && pts[i + 1]->frame - pts[i]->frame <= 2) b = pts[i + 1];
      const double dt = b->t_s - a->t_s;
      if (a == b || !(dt > 0)) continue;
      const double vx = (b->floor_m->x - a->floor_m->x) / dt;
      const double vy = (b->floor_m->y - a->floor_m->y) / dt;
      if (std::hypot(vx, vy) >= min_speed && std::hypot(vx, vy) > 0) {
        pts[i]->heading_rad = std::atan2(vy, vx);
        pts[i]->heading_from_travel = true;
      }
    }
  }
}

// Positions through `plane_from_image` (pixel, vehicle) -> plane point; a
// tag's centre and axis from its corners mapped to its plane (the crossing of
// the mapped diagonals is the tag's centre exactly; the axis points from the
// rear edge's midpoint to the front edge's).
void MapPoints(
    const std::function<std::optional<Point2>(const Detection&, Point2)>& plane_from_image,
    double min_speed, TrackResult& result) {
  for (Detection& p : result.points) {
    p.floor_m.reset();
    p.heading_rad.reset();
    p.heading_from_travel = false;
    if (!p.found()) continue;
    if (!p.marker_corners_px) {
      p.floor_m = plane_from_image(p, {p.u_px, p.v_px});
      continue;
    }
    cv::Point2d c[4];
    bool ok = true;
    for (int i = 0; i < 4; ++i) {
      const auto q = plane_from_image(p, (*p.marker_corners_px)[static_cast<std::size_t>(i)]);
      ok = ok && q.has_value();
      if (q) c[i] = {q->x, q->y};
    }
    if (!ok) continue;
    const cv::Point2d centre = DiagonalsCross(c);
    const cv::Point2d forward = c[0] + c[1] - c[2] - c[3];
    p.floor_m = Point2{centre.x, centre.y};
    p.heading_rad = std::atan2(forward.y, forward.x);
  }
  Headings(min_speed, result);
}

}  // namespace

// ---------------------------------------------------------------- the two
class FloorMapping::Impl {
 public:
  virtual ~Impl() = default;
  virtual std::optional<Point2> PlaneFromImage(int frame, Point2 px, double height_m) const = 0;
  virtual std::optional<Point2> ImageFromFloor(Point2 floor_m) const = 0;
  virtual double AxesAngleRad() const = 0;
  virtual std::vector<std::string> Notes(const std::string& source) const = 0;
};

namespace {

class CameraMapping final : public FloorMapping::Impl {
 public:
  explicit CameraMapping(const Camera& camera) : camera_(camera) {}
  std::optional<Point2> PlaneFromImage(int, Point2 px, double height_m) const override {
    return video::PlaneFromImage(camera_, px, height_m);
  }
  std::optional<Point2> ImageFromFloor(Point2 floor_m) const override {
    return video::ImageFromFloor(camera_, floor_m);
  }
  double AxesAngleRad() const override { return 0.0; }
  std::vector<std::string> Notes(const std::string&) const override { return {}; }

 private:
  Camera camera_;
};

class TrkMapping final : public FloorMapping::Impl {
 public:
  TrkMapping(const TrkProject& project, int width_px, int height_px)
      : project_(project),
        width_px_(width_px),
        height_px_(height_px),
        scale_(project.ScaleToVideo(width_px, height_px)) {}
  std::optional<Point2> PlaneFromImage(int frame, Point2 px, double) const override {
    return project_.FloorFromImage(frame, {(px.x + kTrackerPixelOffsetPx) / scale_.x,
                                           (px.y + kTrackerPixelOffsetPx) / scale_.y});
  }
  std::optional<Point2> ImageFromFloor(Point2 floor_m) const override {
    const Point2 q = project_.ImageFromFloor(0, floor_m);
    return Point2{scale_.x * q.x - kTrackerPixelOffsetPx, scale_.y * q.y - kTrackerPixelOffsetPx};
  }
  double AxesAngleRad() const override { return project_.CoordsAt(0).angle_rad; }
  std::vector<std::string> Notes(const std::string& source) const override {
    std::vector<std::string> notes;
    if (scale_.x != 1.0 || scale_.y != 1.0) {
      char note[400];
      std::snprintf(note, sizeof note,
                    "%s was calibrated and marked on %.0fx%.0f frames, the video is %dx%d: its "
                    "coordinates are scaled to the video (x %.4f, y %.4f), as for a resized clip "
                    "(a cropped one needs a new calibration)",
                    source.c_str(), project_.width_px, project_.height_px, width_px_, height_px_,
                    scale_.x, scale_.y);
      notes.push_back(note);
    }
    const double angle_deg = core::DegFromRad(AxesAngleRad());
    if (std::fabs(angle_deg) > 0.05) {
      char note[300];
      std::snprintf(note, sizeof note,
                    "the floor frame is the Tracker project's, its x axis turned %.1f deg "
                    "counter-clockwise from the image's: every position and heading is in that "
                    "frame",
                    angle_deg);
      notes.push_back(note);
    }
    return notes;
  }

 private:
  TrkProject project_;
  int width_px_, height_px_;
  Point2 scale_;
};

}  // namespace

FloorMapping::FloorMapping(const Camera& camera)
    : impl_(std::make_shared<CameraMapping>(camera)),
      width_px_(camera.width_px),
      height_px_(camera.height_px) {}

FloorMapping::FloorMapping(const TrkProject& project, int video_width_px, int video_height_px)
    : impl_(std::make_shared<TrkMapping>(project, video_width_px, video_height_px)),
      width_px_(video_width_px),
      height_px_(video_height_px) {}

std::optional<Point2> FloorMapping::PlaneFromImage(int frame, Point2 image_px,
                                                   double height_m) const {
  return impl_->PlaneFromImage(frame, image_px, height_m);
}

std::optional<Point2> FloorMapping::ImageFromFloor(Point2 floor_m) const {
  return impl_->ImageFromFloor(floor_m);
}

double FloorMapping::SizeInImage(double side_m) const {
  const Point2 centre{0.5 * width_px_, 0.5 * height_px_};
  const std::optional<Point2> c = PlaneFromImage(0, centre);
  if (!c) return 0.0;
  const std::optional<Point2> e = ImageFromFloor({c->x + side_m, c->y});
  return e ? std::hypot(e->x - centre.x, e->y - centre.y) : 0.0;
}

double FloorMapping::AxesAngleRad() const { return impl_->AxesAngleRad(); }

std::vector<std::string> FloorMapping::Notes(const std::string& source) const {
  return impl_->Notes(source);
}

void MapTracksToFloor(const FloorMapping& mapping, double min_speed_for_heading_mps,
                      TrackResult& result, const std::vector<double>& plane_heights_m) {
  for (const Detection& p : result.points) {
    CRASHLAB_CHECK(plane_heights_m.empty() ||
                       (p.vehicle >= 0 && p.vehicle < static_cast<int>(plane_heights_m.size())),
                   "one plane height per vehicle");
  }
  MapPoints(
      [&](const Detection& p, Point2 px) {
        const double z = plane_heights_m.empty() ? 0.0 : plane_heights_m[p.vehicle];
        return mapping.PlaneFromImage(p.frame, px, z);
      },
      min_speed_for_heading_mps, result);
}

}  // namespace crashlab::video
