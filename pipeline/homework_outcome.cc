// A collision's outcome (momentum problem, simulation, reconstruction, a
// student's Tracker marks) and the key values of the questions asked of it.
#include <cmath>
#include <map>

#include "core/error.h"
#include "pipeline/homework_internal.h"
#include "video/trk.h"

namespace crashlab::pipeline::hw {
namespace {

using homework::Dimension;
using homework::KeyValue;

struct Property {
  const char* name;
  Dimension dimension;
  const char* unit;
  bool per_body;
};

const Property kProperties[] = {
    {"speed_before", Dimension::kSpeed, "m/s", true},
    {"speed_after", Dimension::kSpeed, "m/s", true},
    {"heading_before", Dimension::kAngle, "deg", true},
    {"heading_after", Dimension::kAngle, "deg", true},
    {"velocity_before", Dimension::kSpeed, "m/s", true},
    {"velocity_after", Dimension::kSpeed, "m/s", true},
    {"delta_v", Dimension::kSpeed, "m/s", true},
    {"momentum_before", Dimension::kMomentum, "kg m/s", true},
    {"kinetic_before", Dimension::kEnergy, "J", true},
    {"controller", Dimension::kText, "", true},
    {"momentum_before", Dimension::kMomentum, "kg m/s", false},
    {"energy_lost", Dimension::kEnergy, "J", false},
    {"impulse", Dimension::kMomentum, "N s", false},
    {"restitution", Dimension::kDimensionless, "", false},
};

std::pair<std::string, std::string> Split(const std::string& quantity) {
  const std::size_t dot = quantity.rfind('.');
  if (dot == std::string::npos) return {"", quantity};
  return {quantity.substr(0, dot), quantity.substr(dot + 1)};
}

double Speed(double vx, double vy) { return std::hypot(vx, vy); }
double Kinetic(const BodyOutcome& b) {
  return 0.5 * b.mass_kg * (b.vx_before * b.vx_before + b.vy_before * b.vy_before);
}
double KineticAfter(const BodyOutcome& b) {
  return 0.5 * b.mass_kg * (b.vx_after * b.vx_after + b.vy_after * b.vy_after);
}

bool Fail(std::string* why, const std::string& m) {
  if (why) *why = m;
  return false;
}

bool BodyValue(const BodyOutcome& b, const std::string& prop, KeyValue& k, std::string* why) {
  const bool after = prop.find("after") != std::string::npos;
  const double vx = after ? b.vx_after : b.vx_before, vy = after ? b.vy_after : b.vy_before;
  const std::optional<double> ss = after ? b.speed_after_sigma : b.speed_before_sigma;
  const std::optional<double> hs = after ? b.heading_after_sigma : b.heading_before_sigma;
  const double speed = Speed(vx, vy);
  if (prop == "speed_before" || prop == "speed_after") {
    k.value_si = speed;
    k.sigma_si = ss;
  } else if (prop == "heading_before" || prop == "heading_after" || prop == "velocity_before" ||
             prop == "velocity_after") {
    if (speed < 1e-9) return Fail(why, b.name + " is at rest: its heading is not defined");
    if (prop[0] == 'h') {
      k.value_si = std::atan2(vy, vx);
      k.sigma_si = hs;
    } else {
      k.value_si = speed;
      k.sigma_si = ss;
      k.heading_rad = std::atan2(vy, vx);
      k.heading_sigma_rad = hs;
    }
  } else if (prop == "delta_v") {
    k.value_si = b.delta_v.value_or(Speed(b.vx_after - b.vx_before, b.vy_after - b.vy_before));
    k.sigma_si = b.delta_v_sigma;
  } else if (prop == "momentum_before") {
    k.value_si = b.mass_kg * speed;
    if (ss) k.sigma_si = b.mass_kg * *ss;
  } else if (prop == "kinetic_before") {
    k.value_si = Kinetic(b);
    if (ss) k.sigma_si = b.mass_kg * speed * *ss;
    k.slips.push_back({"v-not-squared",
                       "kinetic energy with the speed not squared (1/2 m v instead of 1/2 m v^2)",
                       0.5 * b.mass_kg * speed});
  } else if (prop == "controller") {
    if (b.controller.empty()) return Fail(why, "no controller is known for " + b.name);
    k.text = b.controller;
  }
  return true;
}

bool GlobalValue(const Outcome& o, const std::string& prop, KeyValue& k, std::string* why) {
  if (o.bodies.size() < 2) return Fail(why, "fewer than two bodies");
  if (prop == "momentum_before") {
    double px = 0.0, py = 0.0, var = 0.0;
    bool any_sigma = false;
    for (const BodyOutcome& b : o.bodies) {
      px += b.mass_kg * b.vx_before;
      py += b.mass_kg * b.vy_before;
      if (b.speed_before_sigma) {
        any_sigma = true;
        var += std::pow(b.mass_kg * *b.speed_before_sigma, 2);
      }
    }
    k.value_si = std::hypot(px, py);
    if (any_sigma) k.sigma_si = std::sqrt(var);
    for (const BodyOutcome& b : o.bodies) {
      k.slips.push_back({"one-body", "the momentum of one body only (" + b.name + "'s)",
                         b.mass_kg * Speed(b.vx_before, b.vy_before)});
    }
    k.slips.push_back(
        {"magnitudes-added", "the bodies' momenta added as numbers, not as vectors", [&] {
           double s = 0.0;
           for (const BodyOutcome& b : o.bodies) s += b.mass_kg * Speed(b.vx_before, b.vy_before);
           return s;
         }()});
  } else if (prop == "energy_lost") {
    double before = 0.0, after = 0.0, lin_before = 0.0, lin_after = 0.0;
    for (const BodyOutcome& b : o.bodies) {
      before += Kinetic(b);
      after += KineticAfter(b);
      lin_before += 0.5 * b.mass_kg * Speed(b.vx_before, b.vy_before);
      lin_after += 0.5 * b.mass_kg * Speed(b.vx_after, b.vy_after);
    }
    k.value_si = o.energy_lost_j ? o.energy_lost_j->value : before - after;
    if (o.energy_lost_j) k.sigma_si = o.energy_lost_j->sigma;
    k.slips.push_back({"v-not-squared",
                       "kinetic energy with the speed not squared (1/2 m v instead of 1/2 m v^2)",
                       lin_before - lin_after});
  } else if (prop == "impulse") {
    const BodyOutcome& b = o.bodies[0];
    k.value_si = o.impulse_ns
                     ? o.impulse_ns->value
                     : b.mass_kg * Speed(b.vx_after - b.vx_before, b.vy_after - b.vy_before);
    if (o.impulse_ns) k.sigma_si = o.impulse_ns->sigma;
  } else if (prop == "restitution") {
    if (!o.restitution) return Fail(why, "the restitution is not defined for this problem");
    k.value_si = o.restitution->value;
    k.sigma_si = o.restitution->sigma;
  }
  return true;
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
    BodyOutcome b;
    b.name = v.name;
    for (const core::VehicleSpec& s : clip.vehicles) {
      if (s.name == v.name) b.mass_kg = s.mass_kg;
    }
    b.vx_before = pre.vx_mps.value;
    b.vy_before = pre.vy_mps.value;
    b.vx_after = post.vx_mps.value;
    b.vy_after = post.vy_mps.value;
    b.speed_before_sigma = pre.speed_mps.sigma;
    b.heading_before_sigma = pre.heading_rad.sigma;
    b.speed_after_sigma = post.speed_mps.sigma;
    b.heading_after_sigma = post.heading_rad.sigma;
    o.bodies.push_back(b);
  }
  return o;
}

}  // namespace

std::optional<std::pair<Dimension, std::string>> QuantityDimension(const std::string& quantity,
                                                                   std::string* why) {
  const auto [body, prop] = Split(quantity);
  for (const Property& p : kProperties) {
    if (prop == p.name && p.per_body == !body.empty()) return std::make_pair(p.dimension, p.unit);
  }
  Fail(why,
       "unknown quantity '" + quantity +
           "'; expected BODY.speed_before, BODY.heading_before, BODY.velocity_before, the same "
           "_after, BODY.delta_v, BODY.momentum_before, BODY.kinetic_before, "
           "BODY.controller, momentum_before, energy_lost, impulse or restitution");
  return std::nullopt;
}

std::optional<KeyValue> Evaluate(const Outcome& outcome, const Question& q, std::string* why) {
  KeyValue k;
  k.dimension = q.dimension;
  k.unit = q.unit;
  const auto [body, prop] = Split(q.quantity);
  if (!QuantityDimension(q.quantity, why)) return std::nullopt;
  if (body.empty()) {
    if (!GlobalValue(outcome, prop, k, why)) return std::nullopt;
  } else {
    const BodyOutcome* b = nullptr;
    for (const BodyOutcome& c : outcome.bodies) {
      if (c.name == body) b = &c;
    }
    if (!b) {
      Fail(why, "no body named '" + body + "'");
      return std::nullopt;
    }
    if (!BodyValue(*b, prop, k, why)) return std::nullopt;
  }
  if (k.dimension != Dimension::kText && !std::isfinite(k.value_si)) {
    Fail(why, "not finite");
    return std::nullopt;
  }
  return k;
}

Outcome OutcomeFromReconstruction(const estimation::Reconstruction& r, const std::string& source) {
  if (!r.impact) {
    throw core::InputError(source, 0, "",
                           "no collision found in the tracks (" + r.no_impact_reason + ")");
  }
  Outcome o;
  const estimation::ImpactEstimate& im = *r.impact;
  for (std::size_t i = 0; i < r.vehicles.size() && i < 2; ++i) {
    const estimation::VehicleReconstruction& v = r.vehicles[i];
    BodyOutcome b;
    b.name = v.name;
    b.mass_kg = v.mass_kg;
    b.vx_before = v.pre_impact.vx_mps.value;
    b.vy_before = v.pre_impact.vy_mps.value;
    b.vx_after = v.post_impact.vx_mps.value;
    b.vy_after = v.post_impact.vy_mps.value;
    b.speed_before_sigma = v.pre_impact.speed_mps.sigma;
    b.heading_before_sigma = v.pre_impact.heading_rad.sigma;
    b.speed_after_sigma = v.post_impact.speed_mps.sigma;
    b.heading_after_sigma = v.post_impact.heading_rad.sigma;
    b.delta_v = im.delta_v_mps[i].value;
    b.delta_v_sigma = im.delta_v_mps[i].sigma;
    o.bodies.push_back(b);
  }
  o.impact_t_s = im.t_s;
  o.impulse_ns = Valued{im.impulse_ns.value, im.impulse_ns.sigma};
  o.restitution = Valued{im.restitution.value, im.restitution.sigma};
  o.energy_lost_j = Valued{im.energy_lost_j.value, im.energy_lost_j.sigma};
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

Json ClipJson(const ClipInfo& clip) {
  Json j;
  j["trk_unit"] = clip.trk_unit;
  if (clip.impact_t_s) j["impact_t_s"] = *clip.impact_t_s;
  Json tracks = Json::array();
  for (const auto& [v, t] : clip.tracks) tracks.push_back({{"vehicle", v}, {"track", t}});
  j["tracks"] = tracks;
  Json vehicles = Json::array();
  for (const core::VehicleSpec& v : clip.vehicles) {
    vehicles.push_back({{"name", v.name},
                        {"mass_kg", v.mass_kg},
                        {"length_m", v.length_m},
                        {"width_m", v.width_m},
                        {"height_m", v.height_m}});
  }
  j["vehicles"] = vehicles;
  return j;
}

ClipInfo ClipFromJson(const Json& j, const std::string& source) {
  ClipInfo c;
  try {
    c.trk_unit = j.at("trk_unit").get<std::string>();
    if (j.contains("impact_t_s")) c.impact_t_s = j.at("impact_t_s").get<double>();
    for (const Json& t : j.at("tracks")) {
      c.tracks.emplace_back(t.at("vehicle").get<std::string>(), t.at("track").get<std::string>());
    }
    for (const Json& v : j.at("vehicles")) {
      core::VehicleSpec s;
      s.name = v.at("name").get<std::string>();
      s.mass_kg = v.at("mass_kg").get<double>();
      s.length_m = v.at("length_m").get<double>();
      s.width_m = v.at("width_m").get<double>();
      s.height_m = v.at("height_m").get<double>();
      c.vehicles.push_back(s);
    }
  } catch (const Json::exception& e) {
    throw core::InputError(source, 0, "clip", std::string("not a key's clip block: ") + e.what());
  }
  return c;
}

std::uint64_t VariantSeed(std::uint64_t spec_seed, const std::string& student) {
  std::uint64_t h = 14695981039346656037ull;
  const std::string text = std::to_string(spec_seed) + ":" + student;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace crashlab::pipeline::hw
