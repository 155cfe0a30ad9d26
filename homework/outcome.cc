// A collision's outcome and the key values of the questions asked of it.
#include "homework/outcome.h"

#include <cmath>

namespace crashlab::homework {
namespace {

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

std::optional<KeyValue> Evaluate(const Outcome& outcome, const std::string& quantity,
                                 const std::string& unit, std::string* why) {
  const auto dim = QuantityDimension(quantity, why);
  if (!dim) return std::nullopt;
  KeyValue k;
  k.dimension = dim->first;
  k.unit = unit.empty() && dim->first != Dimension::kDimensionless ? dim->second : unit;
  const auto [body, prop] = Split(quantity);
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

}  // namespace crashlab::homework
