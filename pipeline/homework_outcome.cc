// A collision's outcome from a reconstruction or a student's Tracker marks,
// the clip block of the key, and the variants' seeds.
#include <cmath>
#include <string>

#include "core/error.h"
#include "pipeline/homework_internal.h"
#include "video/trk.h"

namespace crashlab::pipeline::hw {

using homework::BodyOutcome;
using homework::ClipInfo;
using homework::Outcome;
using homework::Valued;
namespace {

// A body's velocities just before and just after the impact, with sigmas.
BodyOutcome BodyOf(const std::string& name, const estimation::MotionState& pre,
                   const estimation::MotionState& post) {
  BodyOutcome b;
  b.name = name;
  b.vx_before = pre.vx_mps.value;
  b.vy_before = pre.vy_mps.value;
  b.vx_after = post.vx_mps.value;
  b.vy_after = post.vy_mps.value;
  b.speed_before_sigma = pre.speed_mps.sigma;
  b.heading_before_sigma = pre.heading_rad.sigma;
  b.speed_after_sigma = post.speed_mps.sigma;
  b.heading_after_sigma = post.heading_rad.sigma;
  return b;
}

// Each track fitted before and after `t_s` (no contact found in it).
Outcome SplitAt(const core::TracksFile& tracks, const ClipInfo& clip, double t_s,
                const std::string& source) {
  Outcome o;
  o.impact_t_s = t_s;
  for (const core::VehicleTrack& v : tracks.vehicles) {
    std::vector<core::TrackPoint> before, after;
    for (const core::TrackPoint& p : v.points) (p.t_s < t_s ? before : after).push_back(p);
    if (before.size() < 2 || after.size() < 2) {
      throw core::InputError(source, 0, "tracks",
                             "too few marks of " + v.name + " either side of the impact");
    }
    const auto pre = estimation::StateAt(estimation::FitMotion(before, source).Selected(), t_s);
    const auto post = estimation::StateAt(estimation::FitMotion(after, source).Selected(), t_s);
    BodyOutcome b = BodyOf(v.name, pre, post);
    for (const core::VehicleSpec& s : clip.vehicles) {
      if (s.name == v.name) b.mass_kg = s.mass_kg;
    }
    o.bodies.push_back(b);
  }
  return o;
}

}  // namespace

Outcome OutcomeFromReconstruction(const estimation::Reconstruction& r, const std::string& source) {
  if (!r.impact) {
    throw core::InputError(source, 0, "",
                           "no collision found in the tracks (" + r.no_impact_reason + ")");
  }
  Outcome o;
  // The reconstruction's answer: the fitted simulation's where it ran.
  const estimation::ImpactEstimate& im = *r.impact;
  const auto& pulse = im.pulse;
  for (std::size_t i = 0; i < r.vehicles.size() && i < 2; ++i) {
    const estimation::VehicleReconstruction& v = r.vehicles[i];
    const estimation::MotionState& pre = v.PreImpact();
    const estimation::MotionState& post = v.PostImpact();
    BodyOutcome b = BodyOf(v.name, pre, post);
    b.mass_kg = v.mass_kg;
    const core::Estimate& dv =
        pulse ? pulse->delta_v_mps[pulse->vehicles[0] == v.name ? 0 : 1] : im.delta_v_mps[i];
    b.delta_v = dv.value;
    b.delta_v_sigma = dv.sigma;
    o.bodies.push_back(b);
  }
  o.impact_t_s = pulse ? pulse->t_s : im.t_s;
  const core::Estimate& impulse = pulse ? pulse->impulse_ns : im.impulse_ns;
  const core::Estimate& restitution = pulse ? pulse->restitution : im.restitution;
  const core::Estimate& energy_lost = pulse ? pulse->energy_lost_j : im.energy_lost_j;
  o.impulse_ns = Valued{impulse.value, impulse.sigma};
  o.restitution = Valued{restitution.value, restitution.sigma};
  o.energy_lost_j = Valued{energy_lost.value, energy_lost.sigma};
  return o;
}

Outcome OutcomeFromTrk(const std::string& text, const std::string& source, const ClipInfo& clip) {
  video::TrkProject p;
  try {
    p = video::ParseTrk(text, source);
  } catch (const core::InputError& e) {
    if (e.field() != "length_unit" || clip.trk_unit.empty()) throw;
    video::TrkOptions o;
    o.length_unit = clip.trk_unit;  // a project naming no unit: the clip's
    p = video::ParseTrk(text, source, o);
  }
  std::vector<const video::TrkTrack*> marked;
  for (const video::TrkTrack& t : p.tracks) {
    if (t.kind == "PointMass" && !t.points.empty()) marked.push_back(&t);
  }
  core::TracksFile tracks;
  tracks.source = source;
  for (std::size_t i = 0; i < clip.tracks.size(); ++i) {
    const video::TrkTrack* t = p.FindTrack(clip.tracks[i].second);
    if (!t && i < marked.size()) t = marked[i];
    if (!t || t->points.empty()) {
      throw core::InputError(source, 0, "tracks",
                             "no marks for " + clip.tracks[i].first +
                                 " (a point-mass track named '" + clip.tracks[i].second + "')");
    }
    core::VehicleTrack vt;
    vt.name = clip.tracks[i].first;
    for (const video::TrkPoint& m : t->points) {
      const video::Point2 f = p.FloorFromImage(m.frame, {m.x_px, m.y_px});
      const double t_s = p.start_time_s + m.frame * p.delta_t_s;
      if (!vt.points.empty() && t_s <= vt.points.back().t_s) continue;
      vt.points.push_back({t_s, f.x, f.y, 0.0, m.line});
      vt.heading_rad.push_back(std::nan(""));
      vt.heading_is_axis.push_back(false);
    }
    tracks.vehicles.push_back(vt);
  }
  // Hand marks are sparse (Tracker users mark every few frames): a fit window
  // of three marks is allowed, the least a constant-velocity fit with a
  // sigma needs. The teacher's marks and the students' are fitted alike.
  estimation::ReconstructionOptions options;
  options.min_points = 3;
  const estimation::Reconstruction r =
      estimation::Reconstruct(tracks, clip.vehicles, source + " (vehicles of the key)", options);
  if (!r.impact && clip.impact_t_s) return SplitAt(tracks, clip, *clip.impact_t_s, source);
  return OutcomeFromReconstruction(r, source);
}

}  // namespace crashlab::pipeline::hw
