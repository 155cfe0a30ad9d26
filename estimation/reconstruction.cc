#include "estimation/reconstruction.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/units.h"
#include "estimation/check.h"
#include "estimation/impact_json.h"
#include "estimation/verdict.h"

namespace crashlab::estimation {
namespace {

using core::InputError;

using core::kDegPerRad;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0,
                   double e = 0.0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d, e);
  return buf;
}

}  // namespace

void ReconstructionOptions::Check() const {
  try {
    fit.Check();
  } catch (const InputError& e) {
    throw InputError(e.file(), e.line(), "fit." + e.field(), e.message());
  }
  for (const auto& [name, v] : {std::pair{"initial_window_s", initial_window_s},
                                {"pre_window_s", pre_window_s},
                                {"post_window_s", post_window_s},
                                {"search_after_s", search_after_s},
                                {"detect_window_s", detect_window_s}}) {
    internal::CheckField(v > 0.0, name, v, "a time > 0 s");
  }
  internal::CheckField(exclude_s >= 0.0, "exclude_s", exclude_s, "a time >= 0 s");
  internal::CheckField(search_before_s >= 0.0, "search_before_s", search_before_s, "a time >= 0 s");
  internal::CheckField(min_points >= 3, "min_points", min_points, "at least 3");
  if (about_m) {
    for (double c : *about_m) {
      internal::CheckField(std::isfinite(c), "about_m", c, "a finite point (x, y) in metres");
    }
  }
}

namespace {

std::vector<TrackPoint> Window(const VehicleTrack& track, double from_s, double to_s,
                               bool include_from, bool include_to) {
  std::vector<TrackPoint> out;
  for (const auto& p : track.points) {
    const bool after_from = include_from ? p.t_s >= from_s : p.t_s > from_s;
    const bool before_to = include_to ? p.t_s <= to_s : p.t_s < to_s;
    if (after_from && before_to) out.push_back(p);
  }
  return out;
}

// Velocity of a plain least-squares straight-line fit (both axes); for the
// impact search only.
std::array<double, 2> LineVelocity(const std::vector<TrackPoint>& pts) {
  double mt = 0.0, mx = 0.0, my = 0.0;
  for (const auto& p : pts) {
    mt += p.t_s;
    mx += p.x_m;
    my += p.y_m;
  }
  const double n = static_cast<double>(pts.size());
  mt /= n;
  mx /= n;
  my /= n;
  double stt = 0.0, stx = 0.0, sty = 0.0;
  for (const auto& p : pts) {
    stt += (p.t_s - mt) * (p.t_s - mt);
    stx += (p.t_s - mt) * (p.x_m - mx);
    sty += (p.t_s - mt) * (p.y_m - my);
  }
  return {stx / stt, sty / stt};
}

double MedianSpacing(const VehicleTrack& track) {
  std::vector<double> dt;
  for (std::size_t i = 1; i < track.points.size(); ++i) {
    dt.push_back(track.points[i].t_s - track.points[i - 1].t_s);
  }
  if (dt.empty()) return 0.0;
  std::nth_element(dt.begin(), dt.begin() + static_cast<long>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

void AddWarnings(std::vector<std::string>& out, const std::string& prefix,
                 const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) out.push_back(prefix + w);
}

// Every tracked vehicle defined, exactly two, each with enough points: their
// specs, in the tracks' order.
std::vector<const core::VehicleSpec*> MatchVehicles(const TracksFile& tracks,
                                                    const std::vector<core::VehicleSpec>& vehicles,
                                                    const std::string& vehicles_source,
                                                    const ReconstructionOptions& options) {
  const std::string& source = tracks.source;
  std::vector<const core::VehicleSpec*> spec;
  for (const auto& track : tracks.vehicles) {
    const auto it = std::find_if(vehicles.begin(), vehicles.end(),
                                 [&](const core::VehicleSpec& v) { return v.name == track.name; });
    if (it == vehicles.end()) {
      std::string names;
      for (const auto& v : vehicles) names += (names.empty() ? "" : ", ") + v.name;
      throw InputError(source, track.points.empty() ? 0 : track.points.front().line, "vehicle",
                       "no vehicle named '" + track.name + "' in " + vehicles_source +
                           " (vehicles: " + names + ")");
    }
    spec.push_back(&*it);
  }
  if (tracks.vehicles.empty()) {
    throw InputError(source, 0, "vehicle", "no track points: the file has no data rows");
  }
  // Two vehicles: a window either side of the impact each, unless the
  // windows may be missing (simulation in the loop answers from the whole
  // tracks).
  const int needed = tracks.vehicles.size() == 2 && !options.impact_without_windows
                         ? 2 * options.min_points
                         : options.min_points;
  for (const VehicleTrack& track : tracks.vehicles) {
    if (static_cast<int>(track.points.size()) < needed) {
      throw InputError(source, track.points.empty() ? 0 : track.points.back().line, "vehicle",
                       "too few points for '" + track.name +
                           "': " + std::to_string(track.points.size()) + ", need at least " +
                           std::to_string(needed));
    }
  }
  return spec;
}

// The first possible contact: centres closer than the sum of half-diagonals.
struct Contact {
  double distance_m = 0.0;  // the sum of the half-diagonals
  double t_s = kNaN;        // the first tracked time within it; NaN: never
  double t_hi = 0.0;        // the end of the span that both vehicles are tracked
  std::string never;        // when they never come within it: the closest approach
};

Contact FirstPossibleContact(const VehicleTrack& a, const VehicleTrack& b,
                             const std::vector<const core::VehicleSpec*>& spec) {
  Contact contact;
  // No margin: the impact is searched around this time.
  contact.distance_m = core::ContactReachM(*spec[0], *spec[1], 0.0);
  const core::TrackApproach approach = core::ApproachOf(a, b, contact.distance_m);
  contact.t_hi = approach.span_end_s;
  contact.t_s = approach.first_within_s.value_or(kNaN);
  if (!approach.first_within_s) {
    contact.never = approach.closest_m < 1e299
                        ? Format(
                              "the vehicles never come within contact distance: closest %.3f m "
                              "at t = %.3f s, contact needs <= %.3f m (sum of half-diagonals)",
                              approach.closest_m, approach.closest_t_s, contact.distance_m)
                        : "the two vehicles are never tracked at the same time";
  }
  return contact;
}

// The impact: the split with the largest momentum change, sum of m |dv|,
// between short straight-line fits either side (away from the impact both see
// smooth motion; straddling it, a window sees less than the full jump).
struct ImpactTime {
  double t_s = kNaN;
  double score = -1.0;              // sum of m |dv| there [N s]
  double from_s = 0.0, to_s = 0.0;  // the span searched
  double window_s = 0.0;            // the straight-line fits either side
};

// The distance between the two tracks' centres at `t`, each linearly
// interpolated between its neighbouring points; NaN outside either track.
double CentreDistanceAt(const VehicleTrack& a, const VehicleTrack& b, double t) {
  const auto at = [t](const VehicleTrack& v) -> std::optional<std::array<double, 2>> {
    for (std::size_t k = 0; k + 1 < v.points.size(); ++k) {
      const TrackPoint &p = v.points[k], &q = v.points[k + 1];
      if (p.t_s <= t && t <= q.t_s) {
        const double f = q.t_s > p.t_s ? (t - p.t_s) / (q.t_s - p.t_s) : 0.0;
        return std::array<double, 2>{p.x_m + f * (q.x_m - p.x_m), p.y_m + f * (q.y_m - p.y_m)};
      }
    }
    return std::nullopt;
  };
  const auto pa = at(a), pb = at(b);
  if (!pa || !pb) return kNaN;
  return std::hypot((*pa)[0] - (*pb)[0], (*pa)[1] - (*pb)[1]);
}

ImpactTime FindImpact(const TracksFile& tracks, const std::vector<const core::VehicleSpec*>& spec,
                      const Contact& contact, const ReconstructionOptions& options) {
  const double t_contact = contact.t_s;
  ImpactTime impact;
  impact.from_s = t_contact - options.search_before_s;
  impact.to_s = t_contact + options.search_after_s;
  const VehicleTrack& a = tracks.vehicles[0];
  // At least three points a side, however low the frame rate.
  const double spacing =
      std::max(MedianSpacing(tracks.vehicles[0]), MedianSpacing(tracks.vehicles[1]));
  impact.window_s = std::max(options.detect_window_s, 3.0 * spacing);
  const auto split = [&](std::size_t k) { return 0.5 * (a.points[k].t_s + a.points[k + 1].t_s); };
  const auto gap = [&](double s) { return CentreDistanceAt(a, tracks.vehicles[1], s); };
  // Two discs touch only at the closest they come (the tracks', not the stated
  // sizes', which may be 30 % off): a split farther by a frame's travel, 4
  // sigmas of the gap's noise and 5 mm is no contact (slow pucks stay within
  // reach for a second, and noise can outscore their impact).
  double closest = std::numeric_limits<double>::infinity(), noise_m = 0.0;
  if (spec[0]->body == core::BodyKind::kPuck && spec[1]->body == core::BodyKind::kPuck) {
    for (std::size_t k = 0; k + 1 < a.points.size(); ++k) {
      const double s = split(k);
      if (s >= impact.from_s && s <= impact.to_s) closest = std::min(closest, gap(s));
      noise_m = std::max(noise_m, a.points[k].sigma_m);
    }
    for (const TrackPoint& p : tracks.vehicles[1].points) noise_m = std::max(noise_m, p.sigma_m);
  }
  for (std::size_t k = 0; k + 1 < a.points.size(); ++k) {
    const double s = split(k);
    if (s < impact.from_s || s > impact.to_s) continue;
    // A collision happens where the vehicles can touch: centres within the
    // contact distance (and a frame's travel for the timing).
    const double slack =
        std::hypot(a.points[k + 1].x_m - a.points[k].x_m, a.points[k + 1].y_m - a.points[k].y_m);
    const double g = gap(s);
    if (!(g <= contact.distance_m + slack)) continue;
    if (g > closest + slack + 4.0 * std::sqrt(2.0) * noise_m + 0.005) continue;
    double score = 0.0;
    bool feasible = true;
    for (std::size_t i = 0; i < 2 && feasible; ++i) {
      const VehicleTrack& track = tracks.vehicles[i];
      const auto pre = Window(track, s - impact.window_s, s, true, false);
      const auto post = Window(track, s, s + impact.window_s, false, true);
      if (pre.size() < 2 || post.size() < 2) {
        feasible = false;
        break;
      }
      const auto v0 = LineVelocity(pre), v1 = LineVelocity(post);
      score += spec[i]->mass_kg * std::hypot(v1[0] - v0[0], v1[1] - v0[1]);
    }
    if (feasible && score > impact.score) {
      impact.score = score;
      impact.t_s = s;
    }
  }
  if (std::isnan(impact.t_s)) {
    throw InputError(tracks.source, 0, "",
                     Format("too few points around the possible contact at t = %.3f s to find the "
                            "impact (need 2 within %.3f s on each side)",
                            t_contact, impact.window_s));
  }
  return impact;
}

// The fit windows, widened where a short clip or a low frame rate leaves
// fewer than min_points points in one (the puck clip has 3 frames in the
// 0.15 s after its impact): each grows away from the impact until every
// vehicle's holds min_points points, as far as the tracks go. Each widening
// is said in `notes`.
ReconstructionOptions AdaptWindows(const TracksFile& tracks, double t_impact,
                                   const ReconstructionOptions& options,
                                   std::vector<std::string>* notes) {
  ReconstructionOptions adapted = options;
  const std::size_t m = static_cast<std::size_t>(options.min_points);
  const double eps = 1e-9;
  for (const VehicleTrack& track : tracks.vehicles) {
    std::vector<double> before, after;
    for (const TrackPoint& p : track.points) {
      if (p.t_s < t_impact - options.exclude_s) before.push_back(p.t_s);
      if (p.t_s > t_impact + options.exclude_s) after.push_back(p.t_s);
    }
    if (before.size() >= m) {
      adapted.pre_window_s =
          std::max(adapted.pre_window_s, t_impact - before[before.size() - m] + eps);
      adapted.initial_window_s =
          std::max(adapted.initial_window_s, before[m - 1] - before.front() + eps);
    }
    if (after.size() >= m) {
      adapted.post_window_s = std::max(adapted.post_window_s, after[m - 1] - t_impact + eps);
    }
  }
  const auto say = [&](const char* what, double from, double to) {
    if (to > from + 1e-6) {
      char text[256];
      std::snprintf(text, sizeof text,
                    "the %s window is widened from %.4f s to %.4f s so that every vehicle's "
                    "holds %d points (a short clip or a low frame rate)",
                    what, from, to, options.min_points);
      notes->push_back(text);
    }
  };
  say("initial", options.initial_window_s, adapted.initial_window_s);
  say("pre-impact", options.pre_window_s, adapted.pre_window_s);
  say("post-impact", options.post_window_s, adapted.post_window_s);
  return adapted;
}

// The fit windows of one vehicle around the impact at `t_impact`: initial,
// pre-impact, post-impact.
struct FitWindow {
  const char* what;
  std::vector<TrackPoint> pts;
  double from, to;
};

std::array<FitWindow, 3> FitWindows(const VehicleTrack& track, double t_impact,
                                    const ReconstructionOptions& options) {
  const double t0 = track.points.front().t_s;
  const double pre_from = t_impact - options.pre_window_s;
  const double cut_before = t_impact - options.exclude_s;
  const double cut_after = t_impact + options.exclude_s;
  const double post_to = t_impact + options.post_window_s;
  const double initial_to = std::min(t0 + options.initial_window_s, cut_before);
  return {
      FitWindow{"initial", Window(track, t0, initial_to, true, false), t0, initial_to},
      FitWindow{"pre-impact", Window(track, pre_from, cut_before, true, false), pre_from,
                cut_before},
      FitWindow{"post-impact", Window(track, cut_after, post_to, false, true), cut_after, post_to}};
}

// The error of a fit window of `track` holding fewer than min_points points,
// naming the vehicle, the window and its line; none when every window holds
// enough.
std::optional<InputError> ShortWindow(const VehicleTrack& track, double t_impact,
                                      const ReconstructionOptions& options,
                                      const std::string& source) {
  for (const FitWindow& w : FitWindows(track, t_impact, options)) {
    if (static_cast<int>(w.pts.size()) < options.min_points) {
      const int line = w.pts.empty() ? track.points.front().line : w.pts.front().line;
      return InputError(source, line, "vehicle",
                        "'" + track.name + "': " + std::to_string(w.pts.size()) +
                            " points in the " + w.what +
                            Format(" window [%.3f, %.3f] s", w.from, w.to) + ", need at least " +
                            std::to_string(options.min_points));
    }
  }
  return std::nullopt;
}

// One vehicle's fits before and after the impact at `t_impact`, and its
// initial state; their warnings go to `warnings`.
VehicleReconstruction FitVehicle(const VehicleTrack& track, const core::VehicleSpec& spec,
                                 double t_impact, const ReconstructionOptions& options,
                                 const core::Scenario* world, const std::string& source,
                                 std::vector<std::string>* warnings) {
  VehicleReconstruction v;
  v.name = track.name;
  v.mass_kg = spec.mass_kg;
  MotionFitOptions state_options = options.fit;
  state_options.extrapolation_warning_s = options.exclude_s + 2.0 * MedianSpacing(track);
  const double t0 = track.points.front().t_s;
  if (const std::optional<InputError> short_window =
          ShortWindow(track, t_impact, options, source)) {
    throw *short_window;
  }
  const std::array<FitWindow, 3> pieces = FitWindows(track, t_impact, options);
  std::optional<BraitenbergRobot> robot;
  if (world != nullptr) robot = BraitenbergRobot{spec, world->lights, world->floor_friction};
  const BraitenbergRobot* driving = robot ? &*robot : nullptr;
  const std::string no_world =
      "the vehicles file is not a whole scenario, so the robot's lights and floor are unknown";
  v.initial_fit = FitMotion(pieces[0].pts, source, options.fit, driving, no_world);
  v.pre_fit = FitMotion(pieces[1].pts, source, options.fit, driving, no_world);
  v.post_fit = FitMotion(pieces[2].pts, source, options.fit, nullptr,
                         robot ? "after the impact the robots push and slide sideways, which "
                                 "the model's tyres do not"
                               : no_world);
  v.initial = StateAt(v.initial_fit.Selected(), t0, state_options);
  v.pre_impact = StateAt(v.pre_fit.Selected(), t_impact, state_options);
  v.post_impact = StateAt(v.post_fit.Selected(), t_impact, state_options);
  AddWarnings(*warnings, v.name + " initial fit: ", v.initial_fit.warnings);
  AddWarnings(*warnings, v.name + " pre-impact fit: ", v.pre_fit.warnings);
  AddWarnings(*warnings, v.name + " post-impact fit: ", v.post_fit.warnings);
  AddWarnings(*warnings, v.name + " initial: ", v.initial.warnings);
  AddWarnings(*warnings, v.name + " pre-impact: ", v.pre_impact.warnings);
  AddWarnings(*warnings, v.name + " post-impact: ", v.post_impact.warnings);
  // Heading at the impact: the last observed heading before it, else the
  // direction of travel (a pushed vehicle can slide sideways: less good).
  v.heading_at_impact_rad = v.pre_impact.heading_rad.value;
  bool from_column = false;
  for (std::size_t k = track.points.size(); k-- > 0;) {
    if (track.points[k].t_s < t_impact && !std::isnan(track.heading_rad[k])) {
      v.heading_at_impact_rad = core::WrapAngle(track.heading_rad[k]);
      from_column = true;
      break;
    }
    if (track.points[k].t_s < t_impact - options.pre_window_s) break;
  }
  if (!from_column) {
    warnings->push_back(v.name +
                        ": no heading_deg column near the impact; pdof uses the direction "
                        "of travel before the impact as the vehicle's heading");
  }
  return v;
}

// Without an impact: one motion fit over the vehicle's whole track, and its
// states at the first and last observation.
VehicleReconstruction FitWholeTrack(const VehicleTrack& track, const core::VehicleSpec& spec,
                                    const ReconstructionOptions& options,
                                    const core::Scenario* world, const std::string& source,
                                    std::vector<std::string>* warnings) {
  VehicleReconstruction v;
  v.name = track.name;
  v.mass_kg = spec.mass_kg;
  std::optional<BraitenbergRobot> robot;
  if (world != nullptr) robot = BraitenbergRobot{spec, world->lights, world->floor_friction};
  v.initial_fit = FitMotion(track.points, source, options.fit, robot ? &*robot : nullptr,
                            "the vehicles file is not a whole scenario, so the robot's lights "
                            "and floor are unknown");
  v.initial = StateAt(v.initial_fit.Selected(), track.points.front().t_s, options.fit);
  v.final = StateAt(v.initial_fit.Selected(), track.points.back().t_s, options.fit);
  v.heading_at_impact_rad = kNaN;
  AddWarnings(*warnings, v.name + " fit: ", v.initial_fit.warnings);
  AddWarnings(*warnings, v.name + " start: ", v.initial.warnings);
  AddWarnings(*warnings, v.name + " end: ", v.final.warnings);
  return v;
}

// Whether the vehicles stay within contact distance of each other at every
// row of `a` from `from_s` to `to_s` (and there is one).
bool StayTogether(const VehicleTrack& a, const VehicleTrack& b, double from_s, double to_s,
                  double contact_m) {
  int rows = 0, together = 0;
  for (const auto& p : a.points) {
    if (p.t_s < from_s || p.t_s > to_s) continue;
    const auto other = core::PositionAt(b, p.t_s);
    ++rows;
    if (std::hypot(other[0] - p.x_m, other[1] - p.y_m) <= contact_m) ++together;
  }
  return rows > 0 && together == rows;
}

// The impact quantities from the four velocities at the impact time (the
// fits of rec->vehicles), with their sigmas; the warnings go to rec.
// The sentence a student reads first, by the rules of estimation/verdict.h:
// momentum conserved, not conserved, or this clip cannot tell; then elastic,
// inelastic or cannot tell, and the restitution (or that the clip does not
// determine it), each with its numbers. Sets the one-word verdicts too.
std::string Verdict(ImpactEstimate* im) {
  im->momentum_verdict = MomentumVerdictName(JudgeMomentum(im->momentum_change_relative));
  im->energy_verdict = EnergyVerdictName(EnergyVerdict::kCannotTell);
  const std::string s = MomentumSentence(im->momentum_change_relative);
  if (im->restitution_of_window) {
    return s +
           "; the vehicles kept together after contact (pushing or sliding along each "
           "other): the after-speeds are the pair's, not the rebound, so this clip cannot tell "
           "elastic from inelastic";
  }
  if (!std::isfinite(im->restitution.value)) return s + "; restitution undefined";
  im->energy_verdict = EnergyVerdictName(JudgeEnergy(im->energy_lost_relative));
  return s + "; " + EnergySentence(im->energy_lost_relative) + "; " +
         RestitutionSentence(im->restitution);
}

// The point --about names must lie on the floor the tracks cover: their
// bounding box grown by half its size each way (a tether's post, a corner of
// the table), not a mistyped unit.
void CheckAboutPoint(const TracksFile& tracks, const std::array<double, 2>& about) {
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const VehicleTrack& t : tracks.vehicles) {
    for (const TrackPoint& p : t.points) {
      lo[0] = std::min(lo[0], p.x_m), hi[0] = std::max(hi[0], p.x_m);
      lo[1] = std::min(lo[1], p.y_m), hi[1] = std::max(hi[1], p.y_m);
    }
  }
  const double pad = 0.5 * std::max({hi[0] - lo[0], hi[1] - lo[1], 0.1});
  if (!(about[0] >= lo[0] - pad && about[0] <= hi[0] + pad && about[1] >= lo[1] - pad &&
        about[1] <= hi[1] + pad)) {
    char text[320];
    std::snprintf(text, sizeof text,
                  "(%.3f, %.3f) m is off the floor the tracks cover (x %.3f to %.3f m, y %.3f to "
                  "%.3f m, with half their extent around them): give the point in the tracks' "
                  "floor frame, in metres",
                  about[0], about[1], lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad);
    throw InputError(tracks.source, 0, "--about", text);
  }
}

// The pair's angular momentum about a point, before and after the impact,
// with sigmas from the velocities' covariance (the positions' millimetre
// errors are left out: at a lever arm of 10 cm they add about 1 % of what a
// 1 cm/s velocity error does).
void EstimateAngularMomentum(const ReconstructionOptions& options, Reconstruction* rec) {
  ImpactEstimate& im = *rec->impact;
  const VehicleReconstruction* v[2] = {&rec->vehicles[0], &rec->vehicles[1]};
  const double mass = v[0]->mass_kg + v[1]->mass_kg;
  if (options.about_m) {
    im.about_m = *options.about_m;
    im.about = "--about";
  } else {
    for (int axis = 0; axis < 2; ++axis) {
      double sum = 0.0;
      for (const auto* r : v) {
        sum += r->mass_kg * (axis == 0 ? r->pre_impact.x_m.value : r->pre_impact.y_m.value);
      }
      im.about_m[axis] = sum / mass;
    }
    im.about = "the centre of mass at the impact";
  }
  const double z = TwoSidedZ(options.fit.confidence);
  auto of = [&](bool after) {
    double value = 0.0, variance = 0.0;
    bool have = true;
    for (const auto* r : v) {
      const MotionState& s = after ? r->post_impact : r->pre_impact;
      const double rx = s.x_m.value - im.about_m[0], ry = s.y_m.value - im.about_m[1];
      // m (rx vy - ry vx): its gradient in (vx, vy) is m (-ry, rx).
      value += r->mass_kg * (rx * s.vy_mps.value - ry * s.vx_mps.value);
      const double gx = -r->mass_kg * ry, gy = r->mass_kg * rx;
      const auto& c = s.velocity_covariance;
      variance += gx * gx * c[0] + 2 * gx * gy * c[1] + gy * gy * c[3];
      have = have && s.vx_mps.sigma.has_value();
    }
    return std::pair{value, have ? std::optional<double>(std::sqrt(variance)) : std::nullopt};
  };
  const auto [before, sb] = of(false);
  const auto [after, sa] = of(true);
  im.angular_momentum_before = MakeEstimate(before, sb, z);
  im.angular_momentum_after = MakeEstimate(after, sa, z);
  // The four fits use disjoint points: before and after are independent.
  im.angular_momentum_change = MakeEstimate(
      after - before,
      sb && sa ? std::optional<double>(std::hypot(*sb, *sa)) : std::optional<double>(), z);
}

void EstimateImpact(const TracksFile& tracks, const std::vector<const core::VehicleSpec*>& spec,
                    const Contact& contact, const ReconstructionOptions& options,
                    Reconstruction* rec) {
  ImpactEstimate& impact = *rec->impact;
  const double t_impact = impact.t_s;
  const VehicleReconstruction& ra = rec->vehicles[0];
  const VehicleReconstruction& rb = rec->vehicles[1];
  const double pa[2] = {ra.pre_impact.x_m.value, ra.pre_impact.y_m.value};
  const double pb[2] = {rb.pre_impact.x_m.value, rb.pre_impact.y_m.value};
  const double centres = std::hypot(pb[0] - pa[0], pb[1] - pa[1]);
  impact.point_m = {0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])};
  impact.normal = {(pb[0] - pa[0]) / centres, (pb[1] - pa[1]) / centres};
  const double ma = ra.mass_kg, mb = rb.mass_kg;
  const auto n = impact.normal;
  // v = [va, vb, va', vb'] -> [dv_a, dv_b, restitution, energy lost, impulse,
  // relative momentum change, relative energy lost].
  auto quantities = [&](const std::array<double, 8>& v) {
    const double dax = v[4] - v[0], day = v[5] - v[1], dbx = v[6] - v[2], dby = v[7] - v[3];
    const double closing_before = (v[0] - v[2]) * n[0] + (v[1] - v[3]) * n[1];
    const double closing_after = (v[4] - v[6]) * n[0] + (v[5] - v[7]) * n[1];
    const double ke_before =
        0.5 * ma * (v[0] * v[0] + v[1] * v[1]) + 0.5 * mb * (v[2] * v[2] + v[3] * v[3]);
    const double ke_after =
        0.5 * ma * (v[4] * v[4] + v[5] * v[5]) + 0.5 * mb * (v[6] * v[6] + v[7] * v[7]);
    const double p_before = std::hypot(ma * v[0] + mb * v[2], ma * v[1] + mb * v[3]);
    const double dp = std::hypot(ma * dax + mb * dbx, ma * day + mb * dby);
    return std::array<double, 7>{std::hypot(dax, day),
                                 std::hypot(dbx, dby),
                                 -closing_after / closing_before,
                                 ke_before - ke_after,
                                 0.5 * std::hypot(ma * dax - mb * dbx, ma * day - mb * dby),
                                 dp / std::max(p_before, 1e-300),
                                 (ke_before - ke_after) / std::max(ke_before, 1e-300)};
  };
  const std::array<const MotionState*, 4> states = {&ra.pre_impact, &rb.pre_impact, &ra.post_impact,
                                                    &rb.post_impact};
  std::array<double, 8> v{};
  bool have_cov = true;
  Eigen::Matrix<double, 8, 8> cov = Eigen::Matrix<double, 8, 8>::Zero();
  for (std::size_t k = 0; k < 4; ++k) {
    v[2 * k] = states[k]->vx_mps.value;
    v[2 * k + 1] = states[k]->vy_mps.value;
    have_cov = have_cov && states[k]->vx_mps.sigma.has_value();
    const auto& c = states[k]->velocity_covariance;
    cov.block<2, 2>(static_cast<int>(2 * k), static_cast<int>(2 * k)) << c[0], c[1], c[2], c[3];
  }
  const auto q = quantities(v);
  constexpr int kQ = 7;
  std::array<std::optional<double>, kQ> sigma;
  if (have_cov) {
    // The four fits use disjoint points: their velocities are independent.
    Eigen::Matrix<double, kQ, 8> j;
    for (int k = 0; k < 8; ++k) {
      auto vp = v, vm = v;
      const double h = 1e-7;
      vp[static_cast<std::size_t>(k)] += h;
      vm[static_cast<std::size_t>(k)] -= h;
      const auto qp = quantities(vp), qm = quantities(vm);
      for (int r = 0; r < kQ; ++r)
        j(r, k) = (qp[static_cast<std::size_t>(r)] - qm[static_cast<std::size_t>(r)]) / (2.0 * h);
    }
    const Eigen::Matrix<double, kQ, kQ> cq = j * cov * j.transpose();
    for (int r = 0; r < kQ; ++r)
      sigma[static_cast<std::size_t>(r)] = std::sqrt(std::max(0.0, cq(r, r)));
  }
  const double z = TwoSidedZ(options.fit.confidence);
  auto estimate = [z](double value, std::optional<double> s) { return MakeEstimate(value, s, z); };
  impact.delta_v_mps = {estimate(q[0], sigma[0]), estimate(q[1], sigma[1])};
  const double closing_before = (v[0] - v[2]) * n[0] + (v[1] - v[3]) * n[1];
  if (closing_before > 0.0) {
    impact.restitution = estimate(q[2], sigma[2]);
  } else {
    impact.restitution = estimate(kNaN, std::nullopt);
    rec->warnings.push_back(
        "the vehicles were not closing along the line of centres: restitution is undefined");
  }
  {
    // Vehicles that stay together after the impact (pushing, sliding along
    // each other, a rebound the motors undo within a frame or two) show the
    // pair's motion in the post-impact window, not the rebound: a restitution
    // near 0 or below, while they stay within contact distance.
    const double from = t_impact + options.exclude_s;
    const double to = std::min(t_impact + options.post_window_s, contact.t_hi);
    impact.restitution_of_window =
        StayTogether(tracks.vehicles[0], tracks.vehicles[1], from, to, contact.distance_m) &&
        impact.restitution.value < 0.1;
    if (impact.restitution_of_window) {
      rec->warnings.push_back(Format(
          "restitution %.3f: the vehicles do not move apart in the post-impact window (%.3f to "
          "%.3f s; centres within the contact distance %.3f m throughout), so it is the "
          "window's, not the rebound's; --simulation-fit --fit-restitution models the rebound",
          impact.restitution.value, from, to, contact.distance_m));
    }
  }
  impact.energy_lost_j = estimate(q[3], sigma[3]);
  impact.impulse_ns = estimate(q[4], sigma[4]);
  const double jax = ma * (v[4] - v[0]), jay = ma * (v[5] - v[1]);
  const double jbx = mb * (v[6] - v[2]), jby = mb * (v[7] - v[3]);
  impact.momentum_residual_ns = std::hypot(jax + jbx, jay + jby);
  impact.momentum_residual_relative = impact.momentum_residual_ns / std::max(q[4], 1e-300);
  impact.pdof_rad = {core::WrapAngle(std::atan2(-jay, -jax) - ra.heading_at_impact_rad),
                     core::WrapAngle(std::atan2(-jby, -jbx) - rb.heading_at_impact_rad)};
  impact.momentum_before_ns = {ma * v[0] + mb * v[2], ma * v[1] + mb * v[3]};
  impact.momentum_after_ns = {ma * v[4] + mb * v[6], ma * v[5] + mb * v[7]};
  impact.momentum_change_relative = estimate(q[5], sigma[5]);
  impact.kinetic_before_j =
      0.5 * ma * (v[0] * v[0] + v[1] * v[1]) + 0.5 * mb * (v[2] * v[2] + v[3] * v[3]);
  impact.kinetic_after_j = impact.kinetic_before_j - q[3];
  impact.energy_lost_relative = estimate(q[6], sigma[6]);
  impact.verdict = Verdict(&impact);
  // The contact point's restitution, where both vehicles' headings give
  // their angular velocities either side.
  {
    const double pre_from = t_impact - options.pre_window_s, pre_to = t_impact - options.exclude_s;
    const double post_from = t_impact + options.exclude_s,
                 post_to = t_impact + options.post_window_s;
    std::array<Estimate, 2> before, after;
    bool have = true;
    for (int k = 0; k < 2; ++k) {
      const auto b = FitAngularRate(tracks.vehicles[k], pre_from, pre_to - 1e-9, z);
      const auto a = FitAngularRate(tracks.vehicles[k], post_from + 1e-9, post_to, z);
      have = have && b && a;
      if (b) before[k] = *b;
      if (a) after[k] = *a;
    }
    if (have) {
      std::array<double, 64> c{};
      for (int r = 0; r < 8; ++r) {
        for (int col = 0; col < 8; ++col) c[r * 8 + col] = cov(r, col);
      }
      std::array<double, 2> inertia;
      for (int k = 0; k < 2; ++k) {
        const core::VehicleSpec& s = *spec[k];
        inertia[k] = s.mass_kg * (s.length_m * s.length_m + s.width_m * s.width_m) / 12.0;
      }
      impact.contact_point = ContactPointImpactOf(v, c, {ma, mb}, inertia, before, after, z);
      if (!impact.contact_point) impact.contact_point_note = "the impulse is too small";
    } else {
      impact.contact_point_note =
          "the tracks have no body-axis headings (a tag's) either side of the impact, so the "
          "angular velocities are not observed; for round bodies without friction the line of "
          "centres is the contact normal and the restitution above is the contact point's";
    }
  }
  rec->warnings.push_back(
      "energy_lost_J is translational only: rotation is not fitted from positions");
}

// The impact found, without the kinematic windows, which cannot be fitted
// (`why`): each vehicle's name and mass only, and a verdict that says so.
void WithoutWindows(const std::string& why, const std::vector<const core::VehicleSpec*>& spec,
                    Reconstruction* rec) {
  for (const core::VehicleSpec* s : spec) {
    VehicleReconstruction& v = rec->vehicles.emplace_back();
    v.name = s->name;
    v.mass_kg = s->mass_kg;
    v.heading_at_impact_rad = kNaN;
  }
  ImpactEstimate& im = *rec->impact;
  im.windows_missing = why;
  im.momentum_verdict = MomentumVerdictName(MomentumVerdict::kCannotTell);
  im.energy_verdict = EnergyVerdictName(EnergyVerdict::kCannotTell);
  im.verdict = "the kinematic windows are not fitted (" + why + "), so this clip cannot tell";
  rec->warnings.push_back("the kinematic windows either side of the impact are not fitted: " + why);
}

}  // namespace

void AnswerByPulse(const CollisionPulseEstimate& pulse, ImpactEstimate* impact) {
  impact->pulse = pulse;
  impact->window_verdict = impact->verdict;
  impact->window_momentum_verdict = impact->momentum_verdict;
  impact->window_energy_verdict = impact->energy_verdict;
  const std::string momentum =
      impact->windows_missing.empty()
          ? MomentumSentence(impact->momentum_change_relative)
          : "momentum: this clip cannot tell whether it is conserved (the simulated contact "
            "conserves it by construction, and the kinematic windows that would check it are "
            "not fitted: " +
                impact->windows_missing + ")";
  if (!impact->windows_missing.empty()) {
    impact->momentum_verdict = MomentumVerdictName(MomentumVerdict::kCannotTell);
  }
  impact->energy_verdict = EnergyVerdictName(JudgeEnergy(pulse.kinetic_lost_relative));
  impact->verdict = momentum + "; " + EnergySentence(pulse.kinetic_lost_relative) +
                    " (the fitted simulation's pulse: kinetic energy " +
                    core::FormatEstimate(pulse.kinetic_before_j, 1.0, -1, true) + " J before, " +
                    core::FormatEstimate(pulse.kinetic_after_j, 1.0, -1, true) + " J after); " +
                    RestitutionSentence(pulse.restitution);
}

Reconstruction Reconstruct(const TracksFile& tracks, const std::vector<core::VehicleSpec>& vehicles,
                           const std::string& vehicles_source, const ReconstructionOptions& options,
                           const core::Scenario* world) {
  options.Check();
  const std::vector<const core::VehicleSpec*> spec =
      MatchVehicles(tracks, vehicles, vehicles_source, options);
  if (options.about_m) CheckAboutPoint(tracks, *options.about_m);
  Reconstruction rec;
  // 1. The first possible contact, 2. the impact near it.
  Contact contact;
  if (tracks.vehicles.size() == 2) {
    contact = FirstPossibleContact(tracks.vehicles[0], tracks.vehicles[1], spec);
  } else {
    contact.never = "the tracks have " + std::to_string(tracks.vehicles.size()) +
                    " vehicle(s); a collision is reconstructed between two";
    for (const core::VehicleSpec& v : vehicles) {  // none found, or each merged or at the edge
      if (std::find(spec.begin(), spec.end(), &v) != spec.end()) continue;
      contact.never += "; '" + v.name + "' has no row to fit: check it on the overlay";
    }
  }
  if (std::isnan(contact.t_s)) {
    rec.no_impact_reason = contact.never;
    for (std::size_t i = 0; i < tracks.vehicles.size(); ++i) {
      rec.vehicles.push_back(FitWholeTrack(tracks.vehicles[i], *spec[i], options, world,
                                           tracks.source, &rec.warnings));
    }
    return rec;
  }
  const ImpactTime found = FindImpact(tracks, spec, contact, options);
  ImpactEstimate& impact = rec.impact.emplace();
  impact.t_s = found.t_s;
  impact.detection = Format(
      "largest momentum change between straight-line fits %.3f s either side, with the centres "
      "within the contact distance: at t = %.4f s "
      "(searched %.3f..%.3f s around the first possible contact at %.3f s",
      found.window_s, found.t_s, found.from_s, found.to_s, contact.t_s);
  impact.detection +=
      Format(", centres within %.3f m); sum of m |dv| %.4g N s", contact.distance_m, found.score);
  // 3. Fits before and after, and the initial state; 4. the impact quantities.
  const ReconstructionOptions windows = AdaptWindows(tracks, found.t_s, options, &rec.warnings);
  if (options.impact_without_windows) {
    // Only where the track itself is that short on a side of the impact:
    // windows emptied by the options (--exclude-s) stay an error.
    for (const VehicleTrack& track : tracks.vehicles) {
      const auto before = std::count_if(track.points.begin(), track.points.end(),
                                        [&](const TrackPoint& p) { return p.t_s < found.t_s; });
      const auto after = static_cast<long>(track.points.size()) - before;
      if (std::min<long>(before, after) >= windows.min_points) continue;
      if (const auto short_window = ShortWindow(track, found.t_s, windows, tracks.source)) {
        WithoutWindows(short_window->message(), spec, &rec);
        return rec;
      }
    }
  }
  for (std::size_t i = 0; i < 2; ++i) {
    rec.vehicles.push_back(FitVehicle(tracks.vehicles[i], *spec[i], found.t_s, windows, world,
                                      tracks.source, &rec.warnings));
  }
  EstimateImpact(tracks, spec, contact, windows, &rec);
  EstimateAngularMomentum(windows, &rec);
  const VehicleReconstruction &a = rec.vehicles[0], &b = rec.vehicles[1];
  rec.impact->contact_distance = ContactDistanceOf(
      a.pre_impact, a.post_impact, b.pre_impact, b.post_impact, TwoSidedZ(a.pre_impact.confidence));
  return rec;
}

}  // namespace crashlab::estimation
