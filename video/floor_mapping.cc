// Pixels to floor metres (MapTracksToFloor): through a camera, onto the plane
// of each vehicle's marker, or through a Tracker calibration; then headings.
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "core/error.h"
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

void MapTracksToFloor(const Camera& camera, double min_speed_for_heading_mps, TrackResult& result,
                      const std::vector<double>& plane_heights_m) {
  for (const Detection& p : result.points) {
    CRASHLAB_CHECK(plane_heights_m.empty() ||
                       (p.vehicle >= 0 && p.vehicle < static_cast<int>(plane_heights_m.size())),
                   "one plane height per vehicle");
  }
  MapPoints(
      [&](const Detection& p, Point2 px) {
        const double z = plane_heights_m.empty() ? 0.0 : plane_heights_m[p.vehicle];
        return PlaneFromImage(camera, px, z);
      },
      min_speed_for_heading_mps, result);
}

void MapTracksToFloor(const TrkProject& project, double min_speed_for_heading_mps,
                      TrackResult& result) {
  const Point2 scale = project.ScaleToVideo(result.summary.width_px, result.summary.height_px);
  MapPoints(
      [&](const Detection& p, Point2 px) -> std::optional<Point2> {
        return project.FloorFromImage(p.frame, {(px.x + kTrackerPixelOffsetPx) / scale.x,
                                                (px.y + kTrackerPixelOffsetPx) / scale.y});
      },
      min_speed_for_heading_mps, result);
}

}  // namespace crashlab::video
