// estimation/contact_distance.h: where the windows' lines bend, and how far
// apart the centres were then.
#include "estimation/contact_distance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace crashlab::estimation {
namespace {

// The states' values a vehicle at a time: x, y, vx, vy before, then after.
using Values = std::array<double, 16>;

// The contact time (relative to the states' time) and the distance then;
// none without a bend.
std::optional<std::array<double, 2>> Solve(const Values& v) {
  double num = 0.0, den = 0.0, change = 0.0;
  for (int k = 0; k < 2; ++k) {
    const double* pre = &v[8 * k];
    const double* post = &v[8 * k + 4];
    const double dx = pre[0] - post[0], dy = pre[1] - post[1];
    const double dvx = pre[2] - post[2], dvy = pre[3] - post[3];
    num += dx * dvx + dy * dvy;
    den += dvx * dvx + dvy * dvy;
    change = std::max(change, std::hypot(dvx, dvy));
  }
  if (!(den > 0.0) || change < 1e-3) return std::nullopt;
  const double tau = -num / den;
  const double* a = &v[0];
  const double* b = &v[8];
  return std::array<double, 2>{tau, std::hypot(a[0] + a[2] * tau - b[0] - b[2] * tau,
                                               a[1] + a[3] * tau - b[1] - b[3] * tau)};
}

}  // namespace

std::optional<ContactDistance> ContactDistanceOf(const MotionState& pre_a,
                                                 const MotionState& post_a,
                                                 const MotionState& pre_b,
                                                 const MotionState& post_b, double z) {
  const MotionState* states[4] = {&pre_a, &post_a, &pre_b, &post_b};
  Values values{}, sigmas{};
  for (int s = 0; s < 4; ++s) {
    const Estimate* e[4] = {&states[s]->x_m, &states[s]->y_m, &states[s]->vx_mps,
                            &states[s]->vy_mps};
    for (int i = 0; i < 4; ++i) {
      if (!e[i]->sigma) return std::nullopt;
      values[4 * s + i] = e[i]->value;
      sigmas[4 * s + i] = *e[i]->sigma;
    }
  }
  const std::optional<std::array<double, 2>> at = Solve(values);
  if (!at) return std::nullopt;
  // Central differences, one value at a time, at a tenth of its sigma.
  double variance = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!(sigmas[i] > 0.0)) continue;
    const double h = 0.1 * sigmas[i];
    Values hi = values, lo = values;
    hi[i] += h;
    lo[i] -= h;
    const auto up = Solve(hi), down = Solve(lo);
    if (!up || !down) return std::nullopt;
    const double slope = ((*up)[1] - (*down)[1]) / (2.0 * h);
    variance += slope * slope * sigmas[i] * sigmas[i];
  }
  ContactDistance c;
  c.t_s = pre_a.t_s + (*at)[0];
  c.distance_m = core::MakeEstimate((*at)[1], std::sqrt(variance), z);
  return c;
}

}  // namespace crashlab::estimation
