// Simulation in the loop: the solves, from the starts fitted before any
// contact through the scans of friction and restitution to the multi-start
// fit of every kept observation.
#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/tracks.h"
#include "core/units.h"
#include "estimation/ceres_setup.h"
#include "estimation/sim_fit_stages.h"
#include "sim/simulation.h"

namespace crashlab::estimation::internal {

SimulationFit::Solved SimulationFit::Solve(const std::vector<Observation>& observations,
                                           ParameterBlocks* params, double duration_s,
                                           std::optional<SceneScalar> held,
                                           std::optional<int> jobs) {
  core::Scenario sc = base_;
  sc.duration_s = duration_s;
  // A solve given its own threads (one, inside a loop of solves) borrows none.
  auto* cost =
      new SimCost(SimResidual(sc, observations, layout_, &simulations_, options_.exposure_s),
                  layout_, options_.relative_step, jobs.value_or(options_.jobs),
                  jobs ? nullptr : options_.spare_threads);
  ContiguousBlocks contiguous(*params);
  const std::vector<double*>& blocks = contiguous.pointers();
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, blocks);
  if (held) problem.SetParameterBlockConstant(blocks[layout_.BlockOf(*held)]);
  for (SceneScalar s : layout_.scalars()) {
    problem.SetParameterLowerBound(blocks[layout_.BlockOf(s)], 0, ParameterLayout::Lower(s));
    problem.SetParameterUpperBound(blocks[layout_.BlockOf(s)], 0, ParameterLayout::Upper(s));
  }
  ceres::Solver::Options solver = SolverOptions(options_.max_iterations);
  if (!options_.line_search) solver.max_num_line_search_step_size_iterations = 0;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  contiguous.CopyTo(params);
  return {summary.final_cost, summary.BriefReport()};
}

double SimulationFit::FirstPossibleContact() const {
  // The tracks' centres closer than the vehicles' half-diagonals and 2 cm.
  double t_contact = t1_;
  const std::vector<core::VehicleSpec>& vehicles = scenario_.vehicles;
  for (std::size_t a = 0; a < vehicles.size(); ++a) {
    for (std::size_t b = a + 1; b < vehicles.size(); ++b) {
      const double reach = core::ContactReachM(vehicles[a], vehicles[b], core::kContactMarginM);
      const core::TrackApproach approach = core::ApproachOf(*track_of_[a], *track_of_[b], reach);
      if (approach.first_within_s) t_contact = std::min(t_contact, *approach.first_within_s);
    }
  }
  return t_contact;
}

void SimulationFit::FitBeforeContact() {
  // Before any contact is possible the motion is smooth, and the start speed,
  // which the motors forget within a tenth of a second, is found without the
  // impact's rough cost landscape. Several start speeds, since a
  // straight-line guess reports the cruising speed.
  t_contact_ = FirstPossibleContact();
  std::vector<Observation> early;
  for (const Observation& o : obs_) {
    if (o.tau_s + t0_ < t_contact_) early.push_back(o);
  }
  const std::size_t n = layout_.vehicles();
  if (early.size() >= 6 * n) {
    double best_early = 1e300;
    ParameterBlocks best = seed_;
    const std::vector<double> factors =
        layout_.cruising() ? std::vector<double>{1.0} : std::vector<double>{1.0, 0.75, 0.5};
    for (double factor : factors) {
      ParameterBlocks p = seed_;
      for (std::size_t v = 0; v < n; ++v) {
        VehicleStart start = layout_.Start(p, v);
        start.drive *= factor;
        layout_.SetStart(&p, v, start);
      }
      const Solved s = Solve(early, &p, (t_contact_ - t0_) + 2.0 / scenario_.physics_rate_hz);
      Step();
      if (s.final_cost < best_early) {
        best_early = s.final_cost;
        best = p;
      }
    }
    seed_ = best;
  } else {
    result_.warnings.push_back("contact may begin almost at once: no pre-contact stage");
    Step(layout_.cruising() ? 1 : 3);
  }
  stage1_ = seed_;
}

void SimulationFit::KeepPostContactWindow() {
  // Later than post_contact_window_s after the first possible contact, in a
  // sliding contact pushed by the motors, the simulation depends chaotically
  // on everything (SimFitOptions).
  all_obs_ = obs_;
  whole_duration_s_ = base_.duration_s;
  if (options_.post_contact_window_s > 0.0 && t_contact_ < t1_) {
    // The impact as the stage-1 solution simulates it (the tracks' first
    // possible contact comes earlier: the centres are within the sum of the
    // half-diagonals well before a nose meets a side).
    double t_impact = t_contact_;
    {
      SimResidual probe(base_, {}, layout_, &simulations_, options_.exposure_s);
      std::vector<const double*> ptrs;
      for (const auto& b : stage1_) ptrs.push_back(b.data());
      try {
        const sim::SimResult r = sim::Simulate(probe.ScenarioFor(ptrs.data()));
        if (!r.collisions.empty()) t_impact = std::max(t_contact_, t0_ + r.collisions.front().t_s);
      } catch (const std::exception&) {
      }
    }
    const double t_end = t_impact + options_.post_contact_window_s;
    std::erase_if(obs_, [&](const Observation& o) { return o.tau_s + t0_ > t_end; });
    base_.duration_s = std::min(base_.duration_s, (t_end - t0_) + 2.0 / scenario_.physics_rate_hz);
  }
  result_.observations = static_cast<int>(obs_.size());
}

void SimulationFit::ScanScalars() {
  // Friction and restitution show only in the few frames after the impact,
  // and the cost is rough in them at the solver's step: scan each over its
  // range with the stage-1 starts held (one simulation a point; before any
  // post-impact frame has pulled the starts), take the parabola through the
  // best three, and start stage 2 from there.
  for (SceneScalar scalar : layout_.scalars()) {
    const double upper = ParameterLayout::Upper(scalar);
    auto cost_at = [&](double value) {
      ParameterBlocks p = seed_;
      layout_.SetScalar(&p, scalar, value);
      const std::vector<double> r = ResidualsAt(base_, obs_, p);
      if (r.empty()) return 1e300;
      double c = 0.0;
      for (double x : r) c += 0.5 * x * x;
      return c;
    };
    constexpr int kGrid = 20;
    std::vector<double> values, costs;
    for (int i = 0; i <= kGrid; ++i) {
      values.push_back(upper * i / kGrid);
      costs.push_back(cost_at(values.back()));
    }
    const int best = static_cast<int>(std::min_element(costs.begin(), costs.end()) - costs.begin());
    const int c = std::clamp(best, 1, kGrid - 1);
    const double h = upper / kGrid;
    const double curvature = (costs[c + 1] - 2 * costs[c] + costs[c - 1]) / (h * h);  // of cost
    double value = values[best];
    if (curvature > 0.0) {
      value = std::clamp(values[c] - 0.5 * h * (costs[c + 1] - costs[c - 1]) /
                                         (costs[c + 1] - 2 * costs[c] + costs[c - 1]),
                         0.0, upper);
    }
    layout_.SetScalar(&seed_, scalar, value);
    Step();
  }
}

void SimulationFit::SolveFromStarts() {
  for (int start = 0; start < options_.starts; ++start) {
    ParameterBlocks params = seed_;
    if (start > 0) {  // perturbed starts: 5 mm, 2 degrees, 5 % of the drive
      for (std::size_t v = 0; v < layout_.vehicles(); ++v) {
        VehicleStart s = layout_.Start(params, v);
        s.x_m += 0.005 * rng_.Normal();
        s.y_m += 0.005 * rng_.Normal();
        s.heading_rad += core::RadFromDeg(2.0) * rng_.Normal();
        s.drive *= 1.0 + 0.05 * rng_.Normal();
        layout_.SetStart(&params, v, s);
      }
    }
    const Solved s = Solve(obs_, &params, base_.duration_s);
    Step();
    const double rms =
        options_.position_sigma_m * std::sqrt(2.0 * s.final_cost / (2.0 * obs_.size()));
    result_.start_rms_m.push_back(rms);
    if (s.final_cost < best_cost_) {
      best_cost_ = s.final_cost;
      best_ = params;
      result_.best_start = start;
      result_.rms_residual_m = rms;
      result_.termination = s.brief_report;
    }
  }
  if (best_.empty()) {
    throw core::InputError(source_, 0, "",
                           "the simulation fit found no solution: every start's cost is beyond "
                           "1e300 or not a number (tracks far from the scenario?)");
  }
  dof_ = 2 * static_cast<int>(obs_.size()) - static_cast<int>(layout_.ParameterCount());
}

}  // namespace crashlab::estimation::internal
