// bench/footage_score.h.
#include "bench/footage_score.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/output_dir.h"

namespace crashlab::bench {

namespace fs = std::filesystem;

std::string Format(const char* format, double value) {
  char buf[100];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

const fs::path& Scratch() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("crashlab_footage_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::optional<double> FitScatter(const std::vector<Mark>& marks, int degree) {
  const int n = static_cast<int>(marks.size()), p = degree + 1;
  if (n <= p) return std::nullopt;
  double ss = 0.0;
  for (int axis = 0; axis < 2; ++axis) {
    // Normal equations, small and well scaled (frames centred).
    double mean_f = 0.0;
    for (const Mark& m : marks) mean_f += m.frame;
    mean_f /= n;
    std::vector<double> a(p * p, 0.0), b(p, 0.0);
    for (const Mark& m : marks) {
      const double f = m.frame - mean_f, y = axis == 0 ? m.u : m.v;
      std::vector<double> pw(p, 1.0);
      for (int i = 1; i < p; ++i) pw[i] = pw[i - 1] * f;
      for (int i = 0; i < p; ++i) {
        b[i] += pw[i] * y;
        for (int j = 0; j < p; ++j) a[i * p + j] += pw[i] * pw[j];
      }
    }
    for (int c = 0; c < p; ++c) {  // Gaussian elimination
      for (int r = c + 1; r < p; ++r) {
        const double k = a[r * p + c] / a[c * p + c];
        for (int j = c; j < p; ++j) a[r * p + j] -= k * a[c * p + j];
        b[r] -= k * b[c];
      }
    }
    std::vector<double> x(p);
    for (int r = p - 1; r >= 0; --r) {
      double s = b[r];
      for (int j = r + 1; j < p; ++j) s -= a[r * p + j] * x[j];
      x[r] = s / a[r * p + r];
    }
    for (const Mark& m : marks) {
      const double f = m.frame - mean_f, y = axis == 0 ? m.u : m.v;
      double fit = 0.0, pw = 1.0;
      for (int i = 0; i < p; ++i, pw *= f) fit += x[i] * pw;
      ss += (y - fit) * (y - fit);
    }
  }
  // Per point, 2-D: both axes' residuals over the points' degrees of freedom.
  return std::sqrt(ss / (n - p));
}

double MarksScatter(const std::vector<Mark>& marks, int impact, int degree, bool before_only) {
  std::vector<Mark> before, after;
  for (const Mark& m : marks) (m.frame <= impact ? before : after).push_back(m);
  double ss = 0.0;
  int phases = 0;
  for (const auto* phase : {&before, &after}) {
    if (phase == &after && before_only) continue;
    if (const auto s = FitScatter(*phase, degree)) {
      ss += *s * *s;
      ++phases;
    }
  }
  return phases > 0 ? std::sqrt(ss / phases) : 0.0;
}

int ClosestFrame(const std::vector<Mark>& a, const std::vector<Mark>& b) {
  int frame = 1 << 30;
  double closest = 1e300;
  for (const Mark& p : a) {
    for (const Mark& q : b) {
      const double d = std::hypot(p.u - q.u, p.v - q.v);
      if (p.frame == q.frame && d < closest) {
        closest = d;
        frame = p.frame;
      }
    }
  }
  return frame;
}

std::vector<Mark> MarksOf(const video::TrkTrack& track, const video::TrkProject& project, int w,
                          int h) {
  const video::Point2 s = project.ScaleToVideo(w, h);
  std::vector<Mark> marks;
  for (const auto& p : track.points) {
    marks.push_back({p.frame, s.x * p.x_px - video::kTrackerPixelOffsetPx,
                     s.y * p.y_px - video::kTrackerPixelOffsetPx});
  }
  return marks;
}

bool Cut(const Mark& m, double diameter, int w, int h, double margin_px) {
  const double r = 0.5 * diameter + margin_px;
  return m.u < r || m.v < r || m.u > w - 1 - r || m.v > h - 1 - r;
}

Score ScoreTrack(const std::vector<Mark>& marks, const Rows& rows, int vehicles,
                 const std::vector<double>& diameters, int w, int h, double cut_margin_px,
                 bool free_offset) {
  Score s;
  double nearest = 1e300;
  for (int k = 0; k < vehicles; ++k) {
    std::vector<double> d;
    for (const Mark& m : marks) {
      const auto it = rows.find({k, m.frame});
      if (it == rows.end() || !it->second->found()) continue;
      d.push_back(std::hypot(it->second->u_px - m.u, it->second->v_px - m.v));
    }
    if (d.empty()) continue;
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    if (d[d.size() / 2] < nearest) nearest = d[d.size() / 2], s.vehicle = k;
  }
  double ss = 0.0, su = 0.0, sv = 0.0;
  for (const Mark& m : marks) {
    const auto it = rows.find({s.vehicle, m.frame});
    // An object cut by the picture's edge: a gap or a "border" row within
    // 3 px is right (crashlab does not guess where it is not whole).
    if (s.vehicle >= 0 && static_cast<std::size_t>(s.vehicle) < diameters.size() &&
        Cut(m, diameters[static_cast<std::size_t>(s.vehicle)], w, h, cut_margin_px)) {
      ++s.cut;
      if (it != rows.end() && it->second->found() &&
          std::hypot(it->second->u_px - m.u, it->second->v_px - m.v) > 3.0) {
        ++s.missing;
      }
      continue;
    }
    if (s.vehicle < 0 || it == rows.end() || !it->second->found()) {
      ++s.missing;
      ++s.lost;
      continue;
    }
    const double d = std::hypot(it->second->u_px - m.u, it->second->v_px - m.v);
    if (g_print_marks) {
      std::printf("    frame %3d mark %7.2f %7.2f ours %7.2f %7.2f %s off %.2f px\n", m.frame, m.u,
                  m.v, it->second->u_px, it->second->v_px,
                  video::TrackQualityName(it->second->quality), d);
    }
    for (int k = 0; k < vehicles; ++k) {
      const auto other = rows.find({k, m.frame});
      if (k == s.vehicle || other == rows.end() || !other->second->found()) continue;
      if (std::hypot(other->second->u_px - m.u, other->second->v_px - m.v) < d) ++s.swaps;
    }
    if (it->second->quality == video::TrackQuality::kMerged ||
        it->second->quality == video::TrackQuality::kBorder) {
      ++s.merged;
      if (d > 3.0) ++s.missing;
      continue;
    }
    ss += d * d;
    su += it->second->u_px - m.u;
    sv += it->second->v_px - m.v;
    ++s.compared;
  }
  const double n = std::max(1, s.compared);
  if (free_offset) {
    s.offset_px = std::hypot(su / n, sv / n);
    s.rmse_px = std::sqrt(std::max(0.0, ss / n - s.offset_px * s.offset_px));
  } else {
    s.rmse_px = std::sqrt(ss / n);
  }
  return s;
}

void WriteVehicles(const core::VehiclesFile& file, const std::vector<std::string>& names,
                   const std::vector<std::string>& colours, double size_factor,
                   const fs::path& path) {
  std::string yaml = "vehicles:\n";
  for (std::size_t k = 0; k < file.vehicles.size(); ++k) {
    const auto& v = file.vehicles[k];
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "  - {name: \"%s\", mass_kg: %.17g, length_m: %.17g, width_m: %.17g, "
                  "height_m: %.17g%s%s%s}\n",
                  names[k].c_str(), v.mass_kg, v.length_m * size_factor, v.width_m * size_factor,
                  v.height_m, colours[k].empty() ? "" : ", marker: {color: ", colours[k].c_str(),
                  colours[k].empty() ? "" : "}");
    yaml += buf;
  }
  core::WriteOutputFile(path, yaml, path.string());
}

}  // namespace crashlab::bench
