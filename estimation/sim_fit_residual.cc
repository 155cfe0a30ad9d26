#include "estimation/sim_fit_residual.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/parallel.h"
#include "core/trajectory.h"
#include "sim/simulation.h"

namespace crashlab::estimation::internal {

SimResidual::SimResidual(const core::Scenario& base, std::vector<Observation> obs,
                         const ParameterLayout& layout, std::atomic<int>* counter,
                         double exposure_s)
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
                                std::atomic<int>* counter, double exposure_s) {
  SimResidual residual(settings, observations, layout, counter, exposure_s);
  std::vector<double> r(static_cast<std::size_t>(residual.NumResiduals()));
  std::vector<const double*> ptrs;
  for (const auto& b : params) ptrs.push_back(b.data());
  if (!residual(ptrs.data(), r.data())) r.clear();
  return r;
}

SimCost::SimCost(SimResidual residual, const ParameterLayout& layout, double relative_step,
                 int jobs, core::SpareThreads* spare)
    : residual_(std::move(residual)), relative_step_(relative_step), jobs_(jobs), spare_(spare) {
  set_num_residuals(residual_.NumResiduals());
  std::vector<int32_t>& sizes = *mutable_parameter_block_sizes();
  for (std::size_t v = 0; v < layout.vehicles(); ++v) {
    sizes.push_back(ParameterLayout::kVehicleBlockSize);
  }
  for (std::size_t s = 0; s < layout.scalars().size(); ++s) sizes.push_back(1);
}

bool SimCost::Evaluate(double const* const* p, double* residuals, double** jacobians) const {
  // The points to simulate: p itself, then p -/+ a step in each parameter
  // whose Jacobian block is asked for.
  struct Probe {
    int block = -1, index = 0;
    double step = 0.0;
  };
  const std::vector<int32_t>& sizes = parameter_block_sizes();
  std::vector<Probe> probes{Probe{}};
  for (int b = 0; jacobians != nullptr && b < static_cast<int>(sizes.size()); ++b) {
    if (jacobians[b] == nullptr) continue;
    for (int i = 0; i < sizes[b]; ++i) {
      const double h = relative_step_ * std::max(std::abs(p[b][i]), 1.0);
      probes.push_back({b, i, -h});
      probes.push_back({b, i, h});
    }
  }
  const std::size_t m = static_cast<std::size_t>(num_residuals());
  std::vector<std::vector<double>> out(probes.size(), std::vector<double>(m));
  std::vector<char> ok(probes.size(), 0);
  core::ParallelFor(probes.size(), jobs_, spare_, [&](std::size_t k) {
    const Probe& probe = probes[k];
    std::vector<std::vector<double>> values;
    std::vector<const double*> ptrs;
    for (std::size_t b = 0; b < sizes.size(); ++b) values.emplace_back(p[b], p[b] + sizes[b]);
    if (probe.block >= 0) values[probe.block][probe.index] += probe.step;
    for (const auto& v : values) ptrs.push_back(v.data());
    ok[k] = residual_(ptrs.data(), out[k].data()) ? 1 : 0;
  });
  if (std::find(ok.begin(), ok.end(), 0) != ok.end()) return false;
  if (residuals != nullptr) std::copy(out[0].begin(), out[0].end(), residuals);
  for (std::size_t k = 1; k + 1 < probes.size(); k += 2) {
    const Probe& up = probes[k + 1];  // probes[k] is the step down
    const int size = sizes[up.block];
    for (std::size_t r = 0; r < m; ++r) {
      jacobians[up.block][r * size + up.index] = (out[k + 1][r] - out[k][r]) / (2.0 * up.step);
    }
  }
  return true;
}

}  // namespace crashlab::estimation::internal
