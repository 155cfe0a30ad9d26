#include "estimation/sim_fit_residual.h"

#include <algorithm>
#include <utility>

#include "core/trajectory.h"
#include "sim/simulation.h"

namespace crashlab::estimation::internal {

SimResidual::SimResidual(const core::Scenario& base, std::vector<Observation> obs,
                         const ParameterLayout& layout, int* counter, double exposure_s)
    : base_(base),
      obs_(std::move(obs)),
      layout_(layout),
      counter_(counter),
      exposure_s_(exposure_s) {
  base_.output_rate_hz = base_.physics_rate_hz;  // every step, for interpolation
}

bool SimResidual::operator()(double const* const* p, double* residuals) const {
  const core::Scenario sc = ScenarioFor(p);
  sim::SimResult r;
  try {
    r = sim::Simulate(sc);
  } catch (...) {
    return false;
  }
  ++*counter_;
  const std::size_t n = sc.vehicles.size();
  const double rate = sc.physics_rate_hz;
  auto at = [&](double tau_s, int vehicle) {
    const core::Pose pose =
        core::PoseAt(r.trajectory, static_cast<int>(n), vehicle, 1.0 / rate, tau_s);
    return std::pair{pose.x, pose.y};
  };
  // A motion-blurred frame shows the average position over its exposure
  // (centred on the frame's time), as the renderer integrates it and a
  // camera films it.
  const int subs = exposure_s_ > 0.0 ? std::max(2, static_cast<int>(exposure_s_ * rate) + 1) : 1;
  for (std::size_t i = 0; i < obs_.size(); ++i) {
    const Observation& o = obs_[i];
    double x = 0.0, y = 0.0;
    for (int k = 0; k < subs; ++k) {
      const double tau = subs == 1 ? o.tau_s : o.tau_s + exposure_s_ * ((k + 0.5) / subs - 0.5);
      const auto [px, py] = at(tau, o.vehicle);
      x += px / subs;
      y += py / subs;
    }
    residuals[2 * i] = (x - o.x_m) / o.sigma_m;
    residuals[2 * i + 1] = (y - o.y_m) / o.sigma_m;
  }
  return true;
}

std::vector<double> ResidualsAt(const core::Scenario& settings,
                                const std::vector<Observation>& observations,
                                const ParameterLayout& layout, const ParameterBlocks& params,
                                int* counter, double exposure_s) {
  SimResidual residual(settings, observations, layout, counter, exposure_s);
  std::vector<double> r(static_cast<std::size_t>(residual.NumResiduals()));
  std::vector<const double*> ptrs;
  for (const auto& b : params) ptrs.push_back(b.data());
  if (!residual(ptrs.data(), r.data())) r.clear();
  return r;
}

}  // namespace crashlab::estimation::internal
