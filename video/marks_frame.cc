// video/marks_frame.h.
#include "video/marks_frame.h"

#include <algorithm>
#include <cmath>

namespace crashlab::video {

ImageMark MarksMap::Apply(const ImageMark& m) const {
  return {m.frame, ax[0] * m.u_px + ax[1] * m.v_px + ax[2],
          ay[0] * m.u_px + ay[1] * m.v_px + ay[2]};
}

std::vector<std::vector<ImageMark>> MarksInVideo(const TrkProject& project, int width, int height) {
  const Point2 s = project.ScaleToVideo(width, height);
  std::vector<std::vector<ImageMark>> marks;
  for (const TrkTrack& t : project.tracks) {
    if (t.kind != "PointMass") continue;
    std::vector<ImageMark>& track = marks.emplace_back();
    for (const TrkPoint& p : t.points) {
      track.push_back(
          {p.frame, s.x * p.x_px - kTrackerPixelOffsetPx, s.y * p.y_px - kTrackerPixelOffsetPx});
    }
  }
  return marks;
}

std::optional<MarksMap> FitMarksMap(const std::vector<std::vector<ImageMark>>& marks,
                                    const std::vector<Detection>& rows, double reach_px) {
  std::vector<std::array<double, 4>> pairs;  // mark u, v; ours u, v
  std::vector<double> offsets;
  for (const auto& track : marks) {
    for (const ImageMark& m : track) {
      double best = reach_px;
      const Detection* nearest = nullptr;
      for (const Detection& d : rows) {
        if (d.frame != m.frame || d.quality != TrackQuality::kOk) continue;
        const double dist = std::hypot(d.u_px - m.u_px, d.v_px - m.v_px);
        if (dist < best) best = dist, nearest = &d;
      }
      if (nearest) {
        pairs.push_back({m.u_px, m.v_px, nearest->u_px, nearest->v_px});
        offsets.push_back(best);
      }
    }
  }
  if (pairs.size() < 6) return std::nullopt;
  MarksMap a;
  for (int axis = 0; axis < 2; ++axis) {
    double n[3][3] = {}, r[3] = {};
    for (const auto& p : pairs) {
      const double x[3] = {p[0], p[1], 1.0};
      for (int i = 0; i < 3; ++i) {
        r[i] += x[i] * p[2 + axis];
        for (int j = 0; j < 3; ++j) n[i][j] += x[i] * x[j];
      }
    }
    for (int c = 0; c < 3; ++c) {  // Gaussian elimination
      if (!(std::abs(n[c][c]) > 1e-12)) return std::nullopt;
      for (int i = c + 1; i < 3; ++i) {
        const double f = n[i][c] / n[c][c];
        for (int j = c; j < 3; ++j) n[i][j] -= f * n[c][j];
        r[i] -= f * r[c];
      }
    }
    std::array<double, 3>& out = axis == 0 ? a.ax : a.ay;
    for (int i = 2; i >= 0; --i) {
      double s = r[i];
      for (int j = i + 1; j < 3; ++j) s -= n[i][j] * out[j];
      out[i] = s / n[i][i];
    }
  }
  double ss = 0.0;
  for (const auto& p : pairs) {
    const ImageMark m = a.Apply({0, p[0], p[1]});
    ss += (m.u_px - p[2]) * (m.u_px - p[2]) + (m.v_px - p[3]) * (m.v_px - p[3]);
  }
  a.rms_px = std::sqrt(ss / pairs.size());
  a.pairs = static_cast<int>(pairs.size());
  std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
  a.median_offset_px = offsets[offsets.size() / 2];
  return a;
}

}  // namespace crashlab::video
