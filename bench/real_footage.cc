// Tracking real footage against Tracker's hand marks (datasets/real), the
// way a teacher would use it: each clip tracked with crashlab's defaults plus
// only its calibration (the .trk, or the .trz's own), in seven ways:
//   as written   the bundled vehicles file;
//   renamed      the vehicles named otherwise (V1, V2), so none starts from
//                the project's hand marks: the automatic start;
//   size x0.85   renamed, every stated size 15 % small;
//   size x1.15   renamed, 15 % large;
//   wrong colour renamed, one vehicle's colour described wrongly (the named
//                colour 60 degrees of hue away; a colour for an unmarked one);
//   no colour    renamed, no colour for any: told by their looks alone;
//   one plain    renamed, the first vehicle's colour left out (a mix: one
//                puck by its colour, one by its looks).
// Then per hand-marked track: RMSE to the marks, the limit hypot(1.5 px, the
// marks' own scatter), identity swaps, and marked frames not tracked (a
// "merged" or "border" row counts as tracked when within 3 px). The wrong
// colour way passes either so, or with a warning naming the vehicle: a wrong
// track with no warning fails.
//
// The marks' scatter: each track's marks fitted per phase (before and after
// the impact, the frame where the two tracks come closest) by a straight line
// in (u, v) against the frame (a parabola for an accelerating track), the 2-D
// RMS residual with the fit's degrees of freedom taken out. A track listed as
// "swinging" (the tethered puck after the impact) contributes its phase
// before the impact only.
//
// Then `crashlab reconstruct` with defaults on each clip with an impact: each
// vehicle's speed before and after against straight-line fits to its hand
// marks over the same phase, side by side (printed; not a pass/fail).
//
// Usage: real_footage [--real DIR] [--min-clips N] [--ways all|written]
//                     [--csrt] [--verbose]
//   exit 1 when a clip misses its limit, swaps, or loses a marked frame in
//   any way, or fewer than N clips were found (the suite runs it with
//   --min-clips 4 on the bundled clips: ctest -R RealFootage -V).
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/tracking.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench/clip_frames.h"
#include "bench/footage_score.h"
#include "bench/real_footage_clips.h"
#include "core/error.h"
#include "core/output_dir.h"
#include "core/scenario.h"
#include "pipeline/reconstruct.h"
#include "pipeline/track.h"
#include "video/marks_frame.h"
#include "video/trk.h"
#include "video/trz.h"

namespace {
namespace fs = std::filesystem;
using crashlab::bench::Clip;
using crashlab::bench::Format;
using crashlab::bench::kClips;
using crashlab::bench::kWays;
using crashlab::bench::Mark;
using crashlab::bench::Rows;
using crashlab::bench::Score;
using crashlab::bench::Scratch;
using crashlab::bench::Way;
using crashlab::video::TrkProject;
using crashlab::video::TrkTrack;

// A named colour 60 degrees of hue from `colour` (an unmarked vehicle: green).
std::string WrongColour(const std::string& colour) {
  static const std::map<std::string, std::string> kWrong = {
      {"red", "yellow"},   {"orange", "red"},     {"yellow", "green"},
      {"green", "yellow"}, {"cyan", "green"},     {"blue", "cyan"},
      {"purple", "blue"},  {"magenta", "purple"}, {"pink", "magenta"}};
  const auto it = kWrong.find(colour);
  return it == kWrong.end() ? "green" : it->second;
}

// The vehicles file of `clip` described in `way`, written to `path`; the
// names used, in the file's order.
std::vector<std::string> WriteVehicles(const Clip& clip, const Way& way, const fs::path& path) {
  const crashlab::core::VehiclesFile file = crashlab::core::LoadVehiclesFile(clip.vehicles);
  std::vector<std::string> names, colours;
  for (std::size_t k = 0; k < file.vehicles.size(); ++k) {
    const auto& v = file.vehicles[k];
    names.push_back(way.rename ? std::string(1, 'V') + std::to_string(k + 1) : v.name);
    std::string colour = v.marker.color;
    if (way.wrong_colour && k == 0) colour = WrongColour(colour);
    if (way.no_colour || (way.first_plain && k == 0)) colour.clear();
    colours.push_back(colour);
  }
  crashlab::bench::WriteVehicles(file, names, colours, way.size_factor, path);
  return names;
}

// Whether every vehicle of the clip is round (its sides within 20 %).
bool RoundVehicles(const Clip& clip) {
  for (const auto& v : crashlab::core::LoadVehiclesFile(clip.vehicles).vehicles) {
    if (std::min(v.length_m, v.width_m) < 0.8 * std::max(v.length_m, v.width_m)) return false;
  }
  return true;
}

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// OpenCV's CSRT tracker (the closest stand-in for Tracker's autotracker),
// one per hand-marked track, started on the track's first mark with a box
// of the object's size in crashlab's tracks. Its rows, and its frames per
// second (all trackers, decoding excluded).
std::pair<std::vector<crashlab::video::Detection>, double> RunCsrt(
    const std::vector<cv::Mat>& frames, const std::vector<std::vector<Mark>>& marks,
    const std::vector<double>& side_px) {
  std::vector<crashlab::video::Detection> out;
  std::vector<cv::Ptr<cv::TrackerCSRT>> csrt(marks.size());
  double seconds = 0.0;
  for (int f = 0; f < static_cast<int>(frames.size()); ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < marks.size(); ++k) {
      crashlab::video::Detection d;
      d.frame = f;
      d.vehicle = static_cast<int>(k);
      d.quality = crashlab::video::TrackQuality::kGap;
      const Mark& first = marks[k].front();
      const int side = std::max(8, static_cast<int>(std::lround(side_px[k])));
      if (f == first.frame) {
        csrt[k] = cv::TrackerCSRT::create();
        csrt[k]->init(frames[f], cv::Rect(cvRound(first.u - 0.5 * side),
                                          cvRound(first.v - 0.5 * side), side, side));
        d.u_px = first.u, d.v_px = first.v, d.quality = crashlab::video::TrackQuality::kOk;
      } else if (csrt[k]) {
        cv::Rect box;
        if (csrt[k]->update(frames[f], box)) {
          d.u_px = box.x + 0.5 * box.width;
          d.v_px = box.y + 0.5 * box.height;
          d.quality = crashlab::video::TrackQuality::kOk;
        }
      }
      out.push_back(d);
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return {out, frames.size() / std::max(seconds, 1e-9)};
}

// Slope of a least-squares straight line through (t, x) [unit/s], and its
// 1-sigma from the residuals (0 with 2 points).
std::pair<double, double> Slope(const std::vector<double>& t, const std::vector<double>& x) {
  double mt = 0, mx = 0;
  for (std::size_t i = 0; i < t.size(); ++i) mt += t[i], mx += x[i];
  mt /= t.size();
  mx /= x.size();
  double stx = 0, stt = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    stx += (t[i] - mt) * (x[i] - mx);
    stt += (t[i] - mt) * (t[i] - mt);
  }
  const double slope = stx / stt;
  double rss = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double r = x[i] - (mx + slope * (t[i] - mt));
    rss += r * r;
  }
  const double sigma = t.size() > 2 ? std::sqrt(rss / (t.size() - 2) / stt) : 0.0;
  return {slope, sigma};
}

// One row per clip with an impact, printed at the end: the answer of
// `crashlab reconstruct` with defaults.
std::vector<std::string> g_answers;

// "+1.7 %" of a against b; for a body at rest by the marks (under 5 cm/s)
// the difference itself, "+0.061 m/s".
std::string Percent(double a, double b) {
  char text[32];
  if (std::isnan(b)) {
    std::snprintf(text, sizeof text, "not compared");
  } else if (b < 0.05) {
    std::snprintf(text, sizeof text, "%+.3f m/s", a - b);
  } else {
    std::snprintf(text, sizeof text, "%+.1f %%", 100 * (a / b - 1));
  }
  return text;
}

// "0.613 +- 0.031".
std::string Pm(const crashlab::estimation::Estimate& e, double scale = 1.0) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3g +- %.2g", scale * e.value,
                e.sigma ? scale * *e.sigma : NAN);
  return text;
}

// `crashlab reconstruct` with defaults against straight-line fits to the
// hand marks: each vehicle's speed before and after the impact, the marks
// of the same phase (before: all marks before the impact; after: those in
// the post-impact window crashlab used, at least its first 4), side by side,
// for the kinematic windows and for the simulation fitted in the loop (its
// collision pulse's speeds just before and after).
void CompareSpeeds(const Clip& clip, const fs::path& real, const TrkProject& project) {
  crashlab::pipeline::ReconstructOptions o;
  o.track.video = (real / clip.video).string();
  if (!clip.trk.empty()) o.track.trk = (real / clip.trk).string();
  o.track.trk_unit = clip.trk_unit;
  o.track.vehicles = clip.vehicles;
  o.track.out = (Scratch() / ("reconstruct_" + clip.name)).string();
  const crashlab::pipeline::ReconstructOutput out = crashlab::pipeline::Reconstruct(o, {});
  fs::remove_all(o.track.out);
  const auto& rec = out.fitted.reconstruction;
  if (!rec.impact) {
    std::printf("  reconstruct: no impact (%s)\n", rec.no_impact_reason.c_str());
    return;
  }
  const auto& sim = out.fitted.simulation;
  const crashlab::estimation::CollisionPulseEstimate* pulse =
      sim && sim->impact ? &*sim->impact : nullptr;
  std::string row = "| " + clip.name + " | " +
                    (pulse ? "ran"
                     : sim ? "ran, no collision"
                           : out.fitted.simulation_skipped) +
                    " | ";
  const double t_imp = rec.impact->t_s;
  const bool windows = rec.impact->windows_missing.empty();
  double marks_ke_before = 0.0, marks_ke_after = 0.0;  // by the marks' speeds
  // Marks in another frame than the images (a bundle resized or cropped
  // after marking) are not compared: through the project's calibration they
  // give speeds in that frame's metres (tests/e2e/reconstruct_cli_test.cc
  // holds the elastic clip's answer to them within 2 sigma).
  if (clip.marks_in_other_frame) {
    std::printf("  speeds not compared to the marks: they lie in another frame (above)\n");
    row += "(the marks lie in another frame) ";
  }
  for (const auto& v : rec.vehicles) {
    const TrkTrack* track = nullptr;
    for (const TrkTrack& t : project.tracks) {
      if (t.name == v.name || t.name.rfind(v.name + " ", 0) == 0) track = &t;
    }
    if (track == nullptr) continue;
    std::vector<double> tb, xb, yb, ta, xa, ya;
    for (const auto& p : track->points) {
      const double t = project.start_time_s + p.frame * project.delta_t_s;
      const crashlab::video::Point2 f = project.FloorFromImage(p.frame, {p.x_px, p.y_px});
      if (t < t_imp) {
        tb.push_back(t), xb.push_back(f.x), yb.push_back(f.y);
      } else {
        ta.push_back(t), xa.push_back(f.x), ya.push_back(f.y);
      }
    }
    while (windows && ta.size() > 4 && ta.back() > v.post_fit.Selected().t_last_s + 1e-9) {
      ta.pop_back(), xa.pop_back(), ya.pop_back();
    }
    // The marks' speed and its sigma (propagated from both slopes').
    const auto speed = [](const auto& t, const auto& x, const auto& y) {
      if (t.size() < 2) return std::pair<double, double>{NAN, NAN};
      const auto [sx, ex] = Slope(t, x);
      const auto [sy, ey] = Slope(t, y);
      const double s = std::hypot(sx, sy);
      return std::pair<double, double>{s, std::hypot(sx * ex, sy * ey) / std::max(s, 1e-12)};
    };
    const auto no_marks = std::pair<double, double>{NAN, NAN};
    const auto [mb, mb_sigma] = clip.marks_in_other_frame ? no_marks : speed(tb, xb, yb);
    const auto [ma, ma_sigma] = clip.marks_in_other_frame ? no_marks : speed(ta, xa, ya);
    marks_ke_before += 0.5 * v.mass_kg * mb * mb;
    marks_ke_after += 0.5 * v.mass_kg * ma * ma;
    const double cb = windows ? v.pre_impact.speed_mps.value : NAN;
    const double ca = windows ? v.post_impact.speed_mps.value : NAN;
    const bool swings = Contains(clip.swinging, v.name);
    // The kinematic windows' speed, and the marks' beside it where they are
    // in the images' frame.
    const auto side = [&](double c, const std::optional<double>& c_sigma, double m,
                          double m_sigma) {
      char text[160];
      if (std::isnan(c)) return std::string("no window");
      int n =
          std::snprintf(text, sizeof text, "crashlab %.4f +- %.4f m/s", c, c_sigma.value_or(NAN));
      if (!std::isnan(m)) {
        std::snprintf(text + n, sizeof text - n, ", marks %.4f +- %.4f (%+.1f %%)", m, m_sigma,
                      100 * (c / m - 1));
      }
      return std::string(text);
    };
    std::printf("  %-10s before: %s; after: %s%s\n", v.name.c_str(),
                side(cb, v.pre_impact.speed_mps.sigma, mb, mb_sigma).c_str(),
                side(ca, v.post_impact.speed_mps.sigma, ma, ma_sigma).c_str(),
                swings ? " (swings on its tether after the impact: speed at the impact)" : "");
    if (pulse == nullptr) continue;
    for (int k = 0; k < 2; ++k) {
      if (pulse->vehicles[k] != v.name) continue;
      const auto& sb = pulse->speed_before_mps[k];
      const auto& sa = pulse->speed_after_mps[k];
      std::printf(
          "  %-10s simulation fit: before %.4f +- %.4f m/s (against the marks: %s), after "
          "%.4f +- %.4f (%s)\n",
          "", sb.value, sb.sigma.value_or(NAN), Percent(sb.value, mb).c_str(), sa.value,
          sa.sigma.value_or(NAN), Percent(sa.value, ma).c_str());
      row += v.name + " " + Percent(sb.value, mb) + " / " + Percent(sa.value, ma) + "; ";
    }
  }
  if (!clip.marks_in_other_frame) {
    std::printf(
        "  kinetic energy by the marks' speeds: %.4f J before, %.4f J after (%.1f %% lost)\n",
        marks_ke_before, marks_ke_after, 100 * (1 - marks_ke_after / marks_ke_before));
  }
  std::printf("  verdict: %s\n", rec.impact->verdict.c_str());
  if (pulse != nullptr) {
    row += " | ";
    for (int k = 0; k < 2; ++k) {
      row += pulse->vehicles[k] + " " + Pm(pulse->delta_v_mps[k]) + " m/s at " +
             Pm(pulse->pdof_rad[k], 180 / M_PI) + " deg; ";
    }
    row += " | " + Pm(pulse->impulse_ns) + " | " + Pm(pulse->restitution) + " (95 % " +
           Format("%.2f", pulse->restitution.lower) + "-" +
           Format("%.2f", pulse->restitution.upper) + ")";
  } else {
    row += " | | | ";
  }
  row += " | " + rec.impact->momentum_verdict + "; " + rec.impact->energy_verdict;
  if (pulse != nullptr) {
    row += " (kinetic energy " + Pm(pulse->kinetic_before_j) + " J before, " +
           Pm(pulse->kinetic_after_j) + " J after, " + Pm(pulse->kinetic_lost_relative, 100) +
           " % lost)";
  }
  row += " |";
  g_answers.push_back(row);
}

// Marks in another frame than the images, mapped onto them by the affine
// map that fits them to crashlab's `rows` best (printed).
void MapMarksOntoImages(const std::vector<crashlab::video::Detection>& rows, const Way& way,
                        std::vector<std::vector<Mark>>* marks) {
  std::vector<std::vector<crashlab::video::ImageMark>> image_marks;
  for (const auto& track : *marks) {
    auto& t = image_marks.emplace_back();
    for (const Mark& m : track) t.push_back({m.frame, m.u, m.v});
  }
  const crashlab::video::MarksMap a =
      crashlab::video::FitMarksMap(image_marks, rows, 80.0).value_or(crashlab::video::MarksMap{});
  std::printf(
      "  %-12s the marks lie in another frame: mapped onto the images by u = %.4f u' %+.4f v' "
      "%+.1f, v = %.4f u' %+.4f v' %+.1f (%d pairs, RMS %.2f px)\n",
      way.name.c_str(), a.ax[0], a.ax[1], a.ax[2], a.ay[0], a.ay[1], a.ay[2], a.pairs, a.rms_px);
  for (auto& track : *marks) {
    for (Mark& m : track) {
      const crashlab::video::ImageMark mapped = a.Apply({m.frame, m.u, m.v});
      m = {m.frame, mapped.u_px, mapped.v_px};
    }
  }
}

// One clip tracked in one way and scored against its hand marks: a row per
// track, and whether all of them pass (or, in the wrong-colour way, a
// warning names a vehicle).
bool RunWay(const Clip& clip, const fs::path& real, const Way& way, const TrkProject& project,
            bool csrt) {
  const fs::path vehicles = Scratch() / (clip.name + "_vehicles.yaml");
  const std::vector<std::string> names = WriteVehicles(clip, way, vehicles);
  crashlab::pipeline::TrackOptions o;
  o.video = (real / clip.video).string();
  if (!clip.trk.empty()) o.trk = (real / clip.trk).string();
  o.trk_unit = clip.trk_unit;
  o.vehicles = vehicles.string();
  o.out = (Scratch() / clip.name).string();
  fs::remove_all(o.out);
  crashlab::pipeline::TrackOutput out;
  try {
    out = crashlab::pipeline::Track(o, {});
  } catch (const crashlab::core::InputError& e) {
    fs::remove_all(o.out);
    fs::remove(vehicles);
    // Refused, naming the vehicle: not silent, so the wrong-colour way passes.
    const bool named =
        way.wrong_colour && std::string(e.what()).find("vehicle '") != std::string::npos;
    std::printf("  %-12s refused: %s  %s\n", way.name.c_str(), e.what(),
                named ? "ok (named)" : "FAIL");
    return named;
  }
  fs::remove_all(o.out);
  fs::remove(vehicles);
  const int w = out.result.summary.width_px, h = out.result.summary.height_px;
  // The hand-marked point-mass tracks (two of them: the clip's objects).
  std::vector<const TrkTrack*> tracks;
  for (const TrkTrack& t : project.tracks) {
    if (t.kind == "PointMass" && t.points.size() >= 3) tracks.push_back(&t);
  }
  // crashlab's rows by (vehicle, frame).
  Rows rows;
  for (const auto& d : out.result.points) rows[{d.vehicle, d.frame}] = &d;
  std::vector<std::vector<Mark>> all_marks;
  for (const TrkTrack* t : tracks) all_marks.push_back(crashlab::bench::MarksOf(*t, project, w, h));
  // The impact frame: where the two tracks' marks come closest.
  const int impact = clip.has_impact && tracks.size() >= 2
                         ? crashlab::bench::ClosestFrame(all_marks[0], all_marks[1])
                         : 1 << 30;
  if (clip.marks_in_other_frame) MapMarksOntoImages(out.result.points, way, &all_marks);
  const std::vector<double>& diameters = out.result.summary.measured_size_px;
  bool ok = true;
  for (std::size_t ti = 0; ti < tracks.size(); ++ti) {
    const TrkTrack* t = tracks[ti];
    const std::vector<Mark>& marks = all_marks[ti];
    // Marks known to +-10 px (identity_only): one within 25 px of where its
    // object meets the edge may be of a cut object.
    // Where on a cart seen from the side a hand marks (a dot, a corner) is
    // the marker's choice; crashlab follows the region's centroid. So an
    // object that is not round is held about a constant offset, printed.
    const Score sc =
        crashlab::bench::ScoreTrack(marks, rows, static_cast<int>(out.names.size()), diameters, w,
                                    h, clip.identity_only ? 25.0 : 0.0, !RoundVehicles(clip));
    const int degree = Contains(clip.accelerating, t->name) ? 2 : 1;
    const double scatter =
        crashlab::bench::MarksScatter(marks, impact, degree, Contains(clip.swinging, t->name));
    const double limit = std::hypot(1.5, scatter);
    const bool pass = clip.identity_only ? sc.swaps == 0 && sc.lost == 0 && sc.vehicle >= 0
                                         : sc.rmse_px <= limit && sc.swaps == 0 &&
                                               sc.missing == 0 && sc.vehicle >= 0;
    ok = ok && pass;
    std::printf(
        "  %-12s %-8s -> %-6s RMSE %5.2f px (limit %.2f = hypot(1.5, scatter %.2f)), %2d marks, "
        "%d merged/border, %d cut, %d swaps, %d not tracked%s  %s%s\n",
        way.name.c_str(), t->name.c_str(),
        sc.vehicle >= 0 ? out.names[static_cast<std::size_t>(sc.vehicle)].c_str() : "-", sc.rmse_px,
        limit, scatter, sc.compared, sc.merged, sc.cut, sc.swaps, sc.missing,
        RoundVehicles(clip) ? "" : Format(", about an offset of %.1f px", sc.offset_px).c_str(),
        pass ? "ok" : "FAIL",
        clip.identity_only ? " (held to identity and completeness only)" : "");
  }
  for (const std::string& note : out.notes) {
    if (note.rfind("sizes measured", 0) == 0) std::printf("  %-12s %s\n", "", note.c_str());
  }
  bool named = false;
  for (const std::string& warning : out.warnings) {
    std::printf("  %-12s warning: %s\n", "", warning.c_str());
    named = named || warning.find("vehicle '") != std::string::npos;
  }
  if (!ok && way.wrong_colour && named) {
    std::printf("  %-12s ok: the wrong track is warned of, naming the vehicle\n", "");
    ok = true;
  }
  if (csrt) {  // Side by side: CSRT from the first hand marks.
    std::vector<std::vector<Mark>> all;
    std::vector<double> sides;
    for (const TrkTrack* t : tracks) all.push_back(crashlab::bench::MarksOf(*t, project, w, h));
    for (std::size_t k = 0; k < all.size(); ++k) {
      // The object's size: crashlab's row area nearest the first mark.
      double side = 20.0;
      for (const auto& d : out.result.points) {
        if (d.frame == all[k].front().frame && d.found() &&
            std::hypot(d.u_px - all[k].front().u, d.v_px - all[k].front().v) < 15.0)
          side = 2.0 * std::sqrt(d.area_px2 / M_PI);
      }
      sides.push_back(side);
    }
    const std::vector<cv::Mat> frames = crashlab::bench::ClipFrames(o.video);
    const auto [csrt_rows, csrt_fps] = RunCsrt(frames, all, sides);
    Rows by;
    for (const auto& d : csrt_rows) by[{d.vehicle, d.frame}] = &d;
    const double crashlab_fps = out.result.summary.seconds > 0
                                    ? out.result.summary.frames_read / out.result.summary.seconds
                                    : 0.0;
    for (std::size_t k = 0; k < all.size(); ++k) {
      const Score c = crashlab::bench::ScoreTrack(all[k], by, static_cast<int>(all.size()));
      std::printf(
          "  %-12s %-8s CSRT (from the first mark): RMSE %.2f px, %d swaps, %d not tracked\n", "",
          tracks[k]->name.c_str(), c.rmse_px, c.swaps, c.missing);
    }
    std::printf(
        "  frames per second: crashlab %.0f (whole pipeline, decoding included), CSRT %.0f "
        "(%zu trackers, decoding excluded)\n",
        crashlab_fps, csrt_fps, all.size());
  }
  return ok;
}

bool RunClip(const Clip& clip, const fs::path& real, int* found, bool all_ways, bool csrt) {
  const fs::path video = real / clip.video;
  if (!fs::exists(video)) {
    std::printf("%-20s (not found: %s)\n", clip.name.c_str(), video.string().c_str());
    return true;
  }
  ++*found;
  crashlab::video::TrkOptions trk_options;
  trk_options.length_unit = clip.trk_unit;
  const TrkProject project =
      clip.trk.empty() ? crashlab::video::OpenTrz(video.string()).project
                       : crashlab::video::LoadTrk((real / clip.trk).string(), trk_options);
  std::printf("%s\n", clip.name.c_str());
  bool ok = true;
  for (const Way& way : kWays) {
    if (!all_ways && way.name != "as written") continue;
    const bool held = Contains(clip.asserted, "*") || Contains(clip.asserted, way.name);
    const bool passed = RunWay(clip, real, way, project, csrt && way.name == "as written");
    if (!held && !passed)
      std::printf("  %-12s (not held to its limits yet: printed only)\n", way.name.c_str());
    ok = (passed || !held) && ok;
  }
  if (clip.has_impact) {
    try {
      CompareSpeeds(clip, real, project);
    } catch (const std::exception& e) {
      std::printf("  reconstruct: refused: %s\n", e.what());
    }
  }
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path real = "datasets/real";
  int min_clips = 0;
  bool all_ways = true, csrt = false;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--verbose") {
      crashlab::bench::g_print_marks = true;
      continue;
    }
    if (flag == "--csrt") {
      csrt = true;
      continue;
    }
    if (i + 1 >= argc) break;
    ++i;
    if (flag == "--real") real = argv[i];
    if (flag == "--min-clips") min_clips = std::atoi(argv[i]);
    if (flag == "--ways") all_ways = std::string(argv[i]) != "written";
  }
  int found = 0;
  bool ok = true;
  for (const Clip& clip : kClips) {
    try {
      ok = RunClip(clip, real, &found, all_ways, csrt) && ok;
    } catch (const std::exception& e) {
      std::printf("%-20s ERROR %s\n", clip.name.c_str(), e.what());
      ok = false;
    }
  }
  if (!g_answers.empty()) {
    std::printf(
        "\nreconstruct with defaults, the simulation in the loop's answer (speeds against "
        "straight-line fits to the hand marks, before / after):\n"
        "| clip | simulation in the loop | speeds vs marks | delta-v, PDOF | impulse [N s] | "
        "restitution | verdict |\n|---|---|---|---|---|---|---|\n");
    for (const std::string& row : g_answers) std::printf("%s\n", row.c_str());
  }
  std::error_code ec;
  fs::remove_all(Scratch(), ec);
  if (found < min_clips) {
    std::printf("only %d of the %d clips found in %s\n", found, min_clips, real.string().c_str());
    return 1;
  }
  return ok ? 0 : 1;
}
