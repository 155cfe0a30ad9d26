// motion.csv: the fitted motion at every tracked time, for a spreadsheet.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/csv.h"
#include "estimation/reconstruction.h"

namespace crashlab::estimation {
namespace {

void Field(std::string* row, const Estimate& e, bool value) {
  char text[32];
  if (value) {
    std::snprintf(text, sizeof text, ",%.6f", e.value);
  } else if (e.sigma) {
    std::snprintf(text, sizeof text, ",%.6f", *e.sigma);
  } else {
    text[0] = ',';
    text[1] = '\0';
  }
  *row += text;
}

// Between the fit windows: the tracked position, the velocity by central
// differences of the tracked positions (one-sided at the ends), its sigma
// from the noise: sigma / (sqrt(2) dt) for a central difference; no sigmas
// where no fit estimated the noise (the kinematic windows not fitted).
std::string CentralDifference(const std::vector<core::TrackPoint>& points, std::size_t i,
                              double noise_m) {
  const std::size_t a = i > 0 ? i - 1 : i;
  const std::size_t b = i + 1 < points.size() ? i + 1 : i;
  const auto sigma = [noise_m](double s) {
    char text[24] = "";
    if (noise_m > 0.0) std::snprintf(text, sizeof text, "%.6f", s);
    return std::string(text);
  };
  const std::string noise = sigma(noise_m);
  char text[192];
  const double dt = points[b].t_s - points[a].t_s;
  if (a == b || !(dt > 0.0)) {
    std::snprintf(text, sizeof text, ",%.6f,%.6f,,,,%s,%s,,,,between windows,none", points[i].x_m,
                  points[i].y_m, noise.c_str(), noise.c_str());
    return text;
  }
  const double vx = (points[b].x_m - points[a].x_m) / dt;
  const double vy = (points[b].y_m - points[a].y_m) / dt;
  const std::string sv = sigma(std::sqrt(2.0) * noise_m / dt);
  std::snprintf(text, sizeof text,
                ",%.6f,%.6f,%.6f,%.6f,%.6f,%s,%s,%s,%s,%s,between windows,central difference",
                points[i].x_m, points[i].y_m, vx, vy, std::hypot(vx, vy), noise.c_str(),
                noise.c_str(), sv.c_str(), sv.c_str(), sv.c_str());
  return text;
}

}  // namespace

std::string MotionCsv(const Reconstruction& reconstruction, const core::TracksFile& tracks,
                      const ReconstructionOptions& options) {
  std::string csv =
      "t_s,vehicle,x_m,y_m,vx_mps,vy_mps,speed_mps,sigma_x_m,sigma_y_m,sigma_vx_mps,"
      "sigma_vy_mps,sigma_speed_mps,window,model,tracked_x_m,tracked_y_m\n";
  MotionFitOptions state_options = options.fit;
  state_options.extrapolation_warning_s = 0.0;
  for (const VehicleReconstruction& v : reconstruction.vehicles) {
    const core::VehicleTrack* track = nullptr;
    for (const core::VehicleTrack& t : tracks.vehicles) {
      if (t.name == v.name) track = &t;
    }
    if (track == nullptr) continue;
    const std::string name = core::CsvField(v.name);  // quoted, guarded against formulas
    // The tracking noise, for the central differences between windows: the
    // opening fit's (estimated from its residuals, or the tracks' sigma_m).
    const double noise_m = v.initial_fit.Selected().noise_sigma_m;
    // The windows a point may lie in; the impact's own first (they are the
    // short ones either side of it).
    const struct {
      const MotionFitResult* fit;
      const char* name;
    } windows[] = {{&v.pre_fit, "before impact"},
                   {&v.post_fit, "after impact"},
                   {&v.initial_fit, reconstruction.impact ? "opening" : "whole track"}};
    for (const core::TrackPoint& p : track->points) {
      char head[32];
      std::snprintf(head, sizeof head, "%.6f,", p.t_s);
      std::string row = head + name;
      const MotionFitResult* in = nullptr;
      const char* window = "";
      for (const auto& w : windows) {
        const MotionFit& f = w.fit->Selected();
        if (in == nullptr && f.fitted && p.t_s >= f.t_first_s && p.t_s <= f.t_last_s) {
          in = w.fit;
          window = w.name;
        }
      }
      if (in != nullptr) {
        const MotionState s = StateAt(in->Selected(), p.t_s, state_options);
        for (bool value : {true, false}) {
          for (const Estimate* e : {&s.x_m, &s.y_m, &s.vx_mps, &s.vy_mps, &s.speed_mps}) {
            Field(&row, *e, value);
          }
        }
        row += std::string(",") + window + "," + MotionModelName(in->selected);
      } else {
        row += CentralDifference(track->points, static_cast<std::size_t>(&p - &track->points[0]),
                                 noise_m);
      }
      char tracked[64];
      std::snprintf(tracked, sizeof tracked, ",%.6f,%.6f\n", p.x_m, p.y_m);
      csv += row + tracked;
    }
  }
  return csv;
}

}  // namespace crashlab::estimation
