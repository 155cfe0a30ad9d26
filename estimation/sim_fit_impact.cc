// The impact as the fitted simulation has it: its first collision pulse, and
// sigmas propagated from the fitted parameters.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "estimation/sim_fit_stages.h"
#include "sim/simulation.h"

namespace crashlab::estimation::internal {
namespace {

// The pulse's quantities: dv a, dv b, pdof a, pdof b, impulse, restitution,
// energy lost; then speed before a, b, speed after a, b, heading before a,
// b, heading after a, b; then the pair's translational kinetic energy
// before, after, and the fraction of it lost.
constexpr int kQuantities = 18;
constexpr int kSpeedBefore = 7, kSpeedAfter = 9, kHeadingBefore = 11, kHeadingAfter = 13;
constexpr int kKineticBefore = 15, kKineticAfter = 16, kKineticLost = 17;
using Quantities = Eigen::Matrix<double, kQuantities, 1>;

// `scenario`: the one simulated, for the vehicles' masses.
std::optional<Quantities> PulseOf(const sim::SimResult& r, const core::ContactEvent& reference,
                                  const core::Scenario& scenario) {
  if (r.collisions.empty()) return std::nullopt;
  const core::ContactEvent& c = r.collisions.front();
  if (c.vehicles != reference.vehicles) return std::nullopt;
  Quantities q;
  q.head<7>() << c.delta_v_mps[0], c.delta_v_mps[1], c.pdof_rad[0], c.pdof_rad[1], c.impulse_ns,
      c.restitution, c.energy_lost_j;
  q[kKineticBefore] = q[kKineticAfter] = 0.0;
  for (int k = 0; k < 2; ++k) {
    q[kSpeedBefore + k] = std::hypot(c.before[k].vx_mps, c.before[k].vy_mps);
    q[kSpeedAfter + k] = std::hypot(c.after[k].vx_mps, c.after[k].vy_mps);
    q[kHeadingBefore + k] = std::atan2(c.before[k].vy_mps, c.before[k].vx_mps);
    q[kHeadingAfter + k] = std::atan2(c.after[k].vy_mps, c.after[k].vx_mps);
    const double m = scenario.vehicles[c.vehicles[k]].mass_kg;
    q[kKineticBefore] += 0.5 * m * q[kSpeedBefore + k] * q[kSpeedBefore + k];
    q[kKineticAfter] += 0.5 * m * q[kSpeedAfter + k] * q[kSpeedAfter + k];
  }
  q[kKineticLost] = 1.0 - q[kKineticAfter] / std::max(q[kKineticBefore], 1e-300);
  return q;
}

// A difference of two pulses, the angles wrapped.
Quantities Difference(const Quantities& a, const Quantities& b) {
  Quantities d = a - b;
  for (int i : {2, 3, kHeadingBefore, kHeadingBefore + 1, kHeadingAfter, kHeadingAfter + 1}) {
    d[i] = std::remainder(d[i], 2.0 * M_PI);
  }
  return d;
}

}  // namespace

void SimulationFit::ImpactOfFit(const std::vector<double>* covariance, double scale) {
  // The pulse at the reported values: the fitted starts, and the reported
  // restitution (a weakly determined one is its profile's middle, not the
  // best fit's).
  const bool restitution_fitted = layout_.Fits(SceneScalar::kRestitution);
  ParameterBlocks at = best_;
  if (restitution_fitted && result_.restitution) {
    layout_.SetScalar(&at, SceneScalar::kRestitution, result_.restitution->value);
  }
  auto simulate = [&](const ParameterBlocks& p) {
    std::vector<const double*> ptrs;
    for (const auto& b : p) ptrs.push_back(b.data());
    core::Scenario sc = layout_.Apply(base_, ptrs.data());
    sc.duration_s = base_.duration_s;
    ++simulations_;
    return sim::Simulate(sc);
  };
  const sim::SimResult best = simulate(at);
  if (best.collisions.empty()) {
    result_.warnings.push_back(
        "the fitted simulation has no collision in the fitted span: no impact from it");
    return;
  }
  const core::ContactEvent& c = best.collisions.front();
  const Quantities q0 = *PulseOf(best, c, scenario_);

  // d(pulse)/d(parameter) by secants, for every parameter but a fitted
  // restitution.
  const std::size_t n = layout_.ParameterCount();
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(kQuantities, static_cast<Eigen::Index>(n));
  bool derivatives_ok = true;
  const std::vector<ParameterLayout::Secant> secants = layout_.Secants(at);
  const std::size_t restitution_block =
      restitution_fitted ? layout_.BlockOf(SceneScalar::kRestitution) : n + 1;
  for (std::size_t k = 0; k < secants.size(); ++k) {
    const ParameterLayout::Secant& s = secants[k];
    if (s.block == restitution_block) continue;
    const double value = at[s.block][s.index];
    const double hi = std::min(value + s.step, s.upper), lo = std::max(value - s.step, s.lower);
    if (!(hi > lo)) continue;
    std::optional<Quantities> side[2];
    for (int sign = 0; sign < 2; ++sign) {
      ParameterBlocks p = at;
      p[s.block][s.index] = sign == 0 ? hi : lo;
      side[sign] = PulseOf(simulate(p), c, scenario_);
    }
    if (!side[0] || !side[1]) {
      derivatives_ok = false;
      continue;
    }
    jacobian.col(static_cast<Eigen::Index>(k)) = Difference(*side[0], *side[1]) / (hi - lo);
  }

  Eigen::Matrix<double, kQuantities, kQuantities> cov_q =
      Eigen::Matrix<double, kQuantities, kQuantities>::Zero();
  const bool have_sigma = covariance != nullptr && derivatives_ok;
  if (have_sigma) {
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
        cov(covariance->data(), static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    // With a fitted restitution, the starts' covariance given it (its
    // share is added below, from its profile): the marginal one already
    // holds the restitution's uncertainty through their correlation, and
    // adding the share to it counted that twice (the 95 % intervals of the
    // passive crashes' delta-v covered the truth in 200 of 200 crashes).
    Eigen::MatrixXd given = cov;
    if (restitution_fitted) {
      const Eigen::Index r = static_cast<Eigen::Index>(
          ParameterLayout::kVehicleBlockSize * layout_.vehicles() + restitution_block -
          layout_.vehicles());  // the flat index of its one value
      if (given(r, r) > 0.0) given -= given.col(r) * given.row(r) / given(r, r);
    }
    cov_q = scale * scale * jacobian * given * jacobian.transpose();
  } else {
    result_.warnings.push_back(
        "the impact of the fitted simulation has no sigmas: " +
        std::string(covariance == nullptr ? "the parameters' covariance is not available"
                                          : "a perturbed start changed which vehicles collide"));
  }
  // A fitted restitution's share, not linearised (the energy lost goes as
  // 1 - e^2, and a weakly determined restitution's interval is lopsided),
  // along its profile: the pulse of the refitted simulation at each profile
  // point, interpolated at the ends of the restitution's 95 % interval, the
  // larger change taken as z sigmas. Along the profile the starts move with
  // the restitution to keep the tracks fitted, so the pulse changes less
  // than with the starts held (which made the passive crashes' delta-v
  // intervals half again too wide).
  Quantities restitution_share = Quantities::Zero();
  const Profile* profile = nullptr;
  for (const Profile& p : profiles_) {
    if (p.scalar == SceneScalar::kRestitution) profile = &p;
  }
  if (restitution_fitted && result_.restitution && profile != nullptr) {
    std::vector<std::pair<double, Quantities>> along;  // {restitution, pulse}, by restitution
    for (std::size_t i = 0; i < profile->points.size(); ++i) {
      const std::optional<Quantities> q = PulseOf(simulate(profile->solutions[i]), c, scenario_);
      if (q) along.emplace_back(profile->points[i].first, *q);
    }
    std::sort(along.begin(), along.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    auto at_value = [&](double e) -> std::optional<Quantities> {
      if (along.size() < 2) return std::nullopt;
      std::size_t hi = 1;
      while (hi + 1 < along.size() && along[hi].first < e) ++hi;
      const auto& a = along[hi - 1];
      const auto& b = along[hi];
      // Beyond the profile's ends (it spans +-0.3; a weakly determined
      // restitution's interval can reach 0 and 1), its last trend continued.
      const double t = (e - a.first) / std::max(b.first - a.first, 1e-12);
      return Quantities(a.second + t * Difference(b.second, a.second));
    };
    for (double end : {result_.restitution->lower, result_.restitution->upper}) {
      const std::optional<Quantities> q = at_value(end);
      if (q) restitution_share = restitution_share.cwiseMax(Difference(*q, q0).cwiseAbs() / z_);
    }
  }
  auto estimate = [&](int i) {
    const double var = std::max(0.0, cov_q(i, i)) + restitution_share[i] * restitution_share[i];
    return MakeEstimate(q0[i], have_sigma ? std::optional<double>(std::sqrt(var)) : std::nullopt,
                        z_);
  };

  CollisionPulseEstimate pulse;
  pulse.t_s = c.t_s + t0_;
  for (int k = 0; k < 2; ++k) {
    pulse.vehicles[k] = scenario_.vehicles[c.vehicles[k]].name;
    pulse.delta_v_mps[k] = estimate(k);
    pulse.pdof_rad[k] = estimate(2 + k);
    pulse.speed_before_mps[k] = estimate(kSpeedBefore + k);
    pulse.speed_after_mps[k] = estimate(kSpeedAfter + k);
    pulse.heading_before_rad[k] = estimate(kHeadingBefore + k);
    pulse.heading_after_rad[k] = estimate(kHeadingAfter + k);
    pulse.other_impulse_ns[k] = c.other_impulse_ns[k];
  }
  pulse.impulse_ns = estimate(4);
  pulse.restitution = estimate(5);
  pulse.energy_lost_j = estimate(6);
  pulse.kinetic_before_j = estimate(kKineticBefore);
  pulse.kinetic_after_j = estimate(kKineticAfter);
  pulse.kinetic_lost_relative = estimate(kKineticLost);
  pulse.restitution_fitted = restitution_fitted;
  if (restitution_fitted && result_.impact_restitution) {
    pulse.restitution = *result_.impact_restitution;  // the profile's interval
  }
  if (!restitution_fitted) {
    result_.warnings.push_back(
        "the impact's restitution is the scenario's collision_restitution, assumed, not "
        "measured (--fit-restitution fits it)");
  }
  result_.impact = pulse;
}

}  // namespace crashlab::estimation::internal
