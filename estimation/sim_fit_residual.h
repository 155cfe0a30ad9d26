// Internal to estimation/ (sim_fit*.cc): the residuals of simulation in the
// loop, one simulation of the scenario per evaluation.
#pragma once

#include <vector>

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
// and y of each observation, simulated minus observed over its sigma): a
// functor for ceres::DynamicNumericDiffCostFunction over the blocks of
// `layout`.
class SimResidual {
 public:
  // Simulates `base` (at every physics step, for interpolation) with the
  // parameters in place; counts each simulation run in *counter. With an
  // `exposure_s` > 0 a frame shows the position averaged over its exposure.
  SimResidual(const core::Scenario& base, std::vector<Observation> obs,
              const ParameterLayout& layout, int* counter, double exposure_s);

  int NumResiduals() const { return 2 * static_cast<int>(obs_.size()); }

  // The scenario that `p` simulates.
  core::Scenario ScenarioFor(double const* const* p) const { return layout_.Apply(base_, p); }

  // False (a failed evaluation) when the simulator throws.
  bool operator()(double const* const* p, double* residuals) const;

 private:
  core::Scenario base_;
  std::vector<Observation> obs_;
  ParameterLayout layout_;
  int* counter_;
  double exposure_s_;
};

// One simulation of `params` against `observations`, with `settings`'
// duration and the rest: the whitened residuals, empty if it failed.
std::vector<double> ResidualsAt(const core::Scenario& settings,
                                const std::vector<Observation>& observations,
                                const ParameterLayout& layout, const ParameterBlocks& params,
                                int* counter, double exposure_s);

}  // namespace crashlab::estimation::internal
