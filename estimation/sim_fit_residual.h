// Internal to estimation/ (sim_fit*.cc): the residuals of simulation in the
// loop, one simulation of the scenario per evaluation.
#pragma once

#include <ceres/ceres.h>

#include <atomic>
#include <vector>

#include "core/parallel.h"
#include "core/scenario.h"
#include "estimation/sim_fit_layout.h"

namespace crashlab::estimation::internal {

// One observed position.
struct Observation {
  int vehicle;
  double tau_s;  // since the first observation
  double x_m, y_m, sigma_m;
};

// The simulated trajectory at the observations, as whitened residuals (x
// and y of each observation, simulated minus observed over its sigma), over
// the blocks of `layout`. Safe to call from several threads at once.
class SimResidual {
 public:
  // Simulates `base` (at every physics step, for interpolation) with the
  // parameters in place; counts each simulation run in *counter. With an
  // `exposure_s` > 0 a frame shows the position averaged over its exposure.
  SimResidual(const core::Scenario& base, std::vector<Observation> obs,
              const ParameterLayout& layout, std::atomic<int>* counter, double exposure_s);

  int NumResiduals() const { return 2 * static_cast<int>(obs_.size()); }

  // The scenario that `p` simulates.
  core::Scenario ScenarioFor(double const* const* p) const { return layout_.Apply(base_, p); }

  // False (a failed evaluation) when the simulator throws.
  bool operator()(double const* const* p, double* residuals) const;

 private:
  core::Scenario base_;
  std::vector<Observation> obs_;
  ParameterLayout layout_;
  std::atomic<int>* counter_;
  double exposure_s_;
};

// SimResidual as a Ceres cost function with central-difference derivatives:
// for parameter x the step is relative_step * max(|x|, 1) (so a heading of 0
// or a restitution of 0 is stepped as if it were 1), the simulations of one
// Jacobian (two per parameter, and the point itself) run on `jobs` threads
// (core::ThreadsFor), and on those it can borrow from `spare` (may be null).
// The same numbers for any number of threads.
class SimCost final : public ceres::CostFunction {
 public:
  SimCost(SimResidual residual, const ParameterLayout& layout, double relative_step, int jobs,
          core::SpareThreads* spare = nullptr);
  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override;
  const SimResidual& residual() const { return residual_; }

 private:
  SimResidual residual_;
  double relative_step_;
  int jobs_;
  core::SpareThreads* spare_;
};

// One simulation of `params` against `observations`, with `settings`'
// duration and the rest: the whitened residuals, empty if it failed.
std::vector<double> ResidualsAt(const core::Scenario& settings,
                                const std::vector<Observation>& observations,
                                const ParameterLayout& layout, const ParameterBlocks& params,
                                std::atomic<int>* counter, double exposure_s);

}  // namespace crashlab::estimation::internal
