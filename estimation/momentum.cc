// Solving momentum problems: Ceres from many starts, the physically distinct
// solutions, the preferred one, its determination and uncertainties.
#include "estimation/momentum.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>

#include "core/error.h"
#include "estimation/ceres_setup.h"
#include "estimation/check.h"
#include "estimation/momentum_model.h"

namespace crashlab::estimation {

void MomentumOptions::Check() const {
  internal::CheckField(gravity_mps2 > 0.0, "gravity_mps2", gravity_mps2, "an acceleration > 0");
  internal::CheckField(starts >= 1, "starts", starts, "at least 1");
  internal::CheckField(max_iterations >= 1, "max_iterations", max_iterations, "at least 1");
  internal::CheckField(exact_tolerance > 0.0, "exact_tolerance", exact_tolerance, "a number > 0");
}

namespace {

using core::InputError;
using internal::ConservationFunctor;
using internal::Equations;
using internal::kPi;
using internal::Model;
using internal::PhaseModel;
using internal::Velocity;
using internal::WrapAngle;

struct Candidate {
  std::vector<double> x;
  double cost = 0.0;        // 0.5 |r|^2 (scaled residuals)
  std::vector<double> key;  // every body's velocity components, before and after
  int odd = 0;              // solved speeds that are negative or zero against a given heading
  bool no_interaction = false;
};

std::vector<double> SolveFrom(const Model& model, std::vector<double> x,
                              const MomentumOptions& options) {
  auto* cost = new ceres::DynamicAutoDiffCostFunction<ConservationFunctor, 4>(
      new ConservationFunctor{&model});
  cost->AddParameterBlock(model.unknowns);
  cost->SetNumResiduals(Equations(model));
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, x.data());
  std::vector<int> frozen;
  for (int i = 0; i < model.unknowns; ++i) {
    if (model.frozen[static_cast<std::size_t>(i)]) frozen.push_back(i);
  }
  if (!frozen.empty()) {
    if (static_cast<int>(frozen.size()) == model.unknowns) return x;
    problem.SetManifold(x.data(), new ceres::SubsetManifold(model.unknowns, frozen));
  }
  // Tight tolerances: "exact" is judged on the residual afterwards.
  ceres::Solver::Summary summary;
  ceres::Solve(internal::SolverOptions(options.max_iterations, {1e-16, 1e-16, 1e-14}), &problem,
               &summary);
  return x;
}

// Deterministic, well-spread starting points (a Kronecker sequence): speeds
// between 0.2 and 2 times the typical speed, headings all round the circle.
std::vector<double> StartingPoint(const Model& model, int k, double typical_speed) {
  std::vector<double> x(static_cast<std::size_t>(model.unknowns), 0.0);
  for (std::size_t b = 0; b < model.phase.size(); ++b) {
    for (const PhaseModel& p : model.phase[b]) {
      if (p.root != static_cast<int>(b)) continue;
      if (p.speed == PhaseModel::Speed::kUnknown) {
        const double u =
            std::fmod(0.5 + k * 0.6180339887498949 + p.speed_index * 0.4142135623730951, 1.0);
        x[static_cast<std::size_t>(p.speed_index)] = typical_speed * (0.2 + 1.8 * u);
      }
      if (p.heading_unknown) {
        const double u =
            std::fmod(0.125 + k * 0.7548776662466927 + p.heading_index * 0.5698402909980532, 1.0);
        x[static_cast<std::size_t>(p.heading_index)] = 2.0 * kPi * u - kPi;
      }
    }
  }
  return x;
}

std::vector<MomentumBodyResult> BodyResults(const MomentumProblem& problem, const Model& model,
                                            const std::vector<double>& x,
                                            const Eigen::MatrixXd* cov) {
  std::vector<MomentumBodyResult> bodies;
  const double tiny_speed = 1e-9 * model.momentum_scale / std::max(1e-300, [&] {
                              double m = 0.0;
                              for (const auto& b : problem.bodies) m += b.mass_kg;
                              return m;
                            }());
  for (std::size_t b = 0; b < model.phase.size(); ++b) {
    MomentumBodyResult r;
    r.name = problem.bodies[b].name;
    r.mass_kg = problem.bodies[b].mass_kg;
    for (int ph = 0; ph < 2; ++ph) {
      double v[2];
      Velocity(model, b, ph, x.data(), model.g, v);
      const PhaseModel& p = model.phase[static_cast<std::size_t>(model.phase[b][ph].root)][ph];
      MomentumVelocity& out = ph == 0 ? r.before : r.after;
      out.speed_solved = p.speed == PhaseModel::Speed::kUnknown;
      out.heading_solved = p.heading_unknown;
      // Report speed and heading as the problem states them: a solved speed
      // against a given heading may come out negative (moving backwards).
      double speed = std::hypot(v[0], v[1]);
      double heading = std::atan2(v[1], v[0]);
      if (!p.heading_unknown) {
        const double given = model.g[static_cast<std::size_t>(p.heading_index)];
        const double along = v[0] * std::cos(given) + v[1] * std::sin(given);
        if (along < 0.0) speed = -speed;
        heading = WrapAngle(given);
      } else if (speed <= tiny_speed) {
        heading = 0.0;
      }
      out.speed_mps = speed;
      out.heading_rad = heading;
      if (cov != nullptr) {
        const int i = static_cast<int>(4 * b + 2 * static_cast<std::size_t>(ph));
        const Eigen::Matrix2d c = cov->block<2, 2>(i, i);
        const double s = std::hypot(v[0], v[1]);
        if (s > tiny_speed) {
          const Eigen::Vector2d u(v[0] / s, v[1] / s), w(-v[1] / s, v[0] / s);
          out.speed_sigma_mps = std::sqrt(std::max(0.0, u.dot(c * u)));
          out.heading_sigma_rad = std::sqrt(std::max(0.0, w.dot(c * w))) / s;
        } else {
          out.speed_sigma_mps = std::sqrt(std::max(0.0, c.trace()));
        }
      }
    }
    bodies.push_back(std::move(r));
  }
  return bodies;
}

// Equations that overflow (values beyond those the parser accepts).
InputError NotFinite(const MomentumProblem& problem) {
  return InputError(problem.source, problem.bodies_line, "bodies",
                    "no solution: the conservation equations are not finite for the values given "
                    "(a mass or speed far beyond the limits of docs/momentum.md?)");
}

// Every motion along one line: every heading given (a body at rest has
// none to give), all on the same line. Momentum across that line is then
// 0 = 0: no equation.
bool OneDimensional(const Model& model) {
  std::optional<double> line;
  for (std::size_t b = 0; b < model.phase.size(); ++b) {
    for (int ph = 0; ph < 2; ++ph) {
      const PhaseModel& p = model.phase[static_cast<std::size_t>(model.phase[b][ph].root)][ph];
      if (p.heading_unknown) return false;
      if (p.speed == PhaseModel::Speed::kUnknown) {
        // An unknown speed along a given heading is still on the line.
      } else if (p.speed == PhaseModel::Speed::kGiven && model.g[p.speed_index] == 0.0) {
        continue;  // at rest: no direction
      }
      const double h = model.g[p.heading_index];
      if (!line) line = h;
      if (std::abs(std::sin(h - *line)) > 1e-9) return false;
    }
  }
  return line.has_value();
}

// Under-determined by count: more unknowns than equations.
void RequireEnoughEquations(const MomentumProblem& problem, const Model& model, int equations) {
  if (model.unknowns <= equations) return;
  std::string names;
  for (const auto& n : model.unknown_names) names += (names.empty() ? "" : ", ") + n;
  throw InputError(problem.source, problem.bodies_line, "bodies",
                   "under-determined: " + std::to_string(model.unknowns) + " unknowns (" + names +
                       ") but only " + std::to_string(equations) + " equations (" +
                       (equations < internal::Equations(model) ? "momentum along the line"
                                                               : "momentum x and y") +
                       (model.elastic ? ", kinetic energy" : "") + "); give " +
                       std::to_string(model.unknowns - equations) + " more value(s)" +
                       (model.elastic ? "" : " or add 'elastic: true'"));
}

// Solves from every start; keeps the physically distinct solutions.
std::vector<Candidate> SolveFromEveryStart(const Model& model, const MomentumOptions& options,
                                           double typical_speed) {
  std::vector<Candidate> found;
  const int starts = model.unknowns == 0 ? 1 : options.starts;
  for (int k = 0; k < starts; ++k) {
    std::vector<double> x = StartingPoint(model, k, typical_speed);
    if (model.unknowns > 0) x = SolveFrom(model, x, options);
    internal::Canonicalise(model, x);
    Candidate c;
    c.cost = internal::ScaledCost(model, x);
    c.key = internal::VelocityKey(model, x);
    c.x = std::move(x);
    const bool duplicate = std::any_of(found.begin(), found.end(), [&](const Candidate& f) {
      for (std::size_t i = 0; i < c.key.size(); ++i) {
        if (std::abs(c.key[i] - f.key[i]) > 1e-6 * std::max(typical_speed, 1e-12)) return false;
      }
      return true;
    });
    if (!duplicate) found.push_back(std::move(c));
  }
  return found;
}

// The candidates at the best level of cost (every exact one, else the least
// squares minimum), preferred first: solved speeds positive along given
// headings, bodies actually interacting, smallest residual; ties broken by
// the velocities themselves so that the choice is deterministic. `exact`:
// whether the best is an exact solution.
// Throws core::InputError when no candidate's cost is finite.
std::vector<Candidate> BestFirst(const MomentumProblem& problem, const Model& model,
                                 std::vector<Candidate> found, double typical_speed,
                                 double tolerance_cost, bool* exact) {
  double best_cost = std::numeric_limits<double>::infinity();
  for (const auto& c : found) best_cost = std::min(best_cost, c.cost);
  if (!std::isfinite(best_cost)) throw NotFinite(problem);
  *exact = best_cost <= tolerance_cost;
  std::vector<Candidate> keep;
  for (auto& c : found) {
    const bool same_level =
        *exact ? c.cost <= tolerance_cost : c.cost <= best_cost * (1.0 + 1e-6) + 1e-300;
    if (!same_level) continue;
    for (std::size_t b = 0; b < model.phase.size(); ++b) {
      for (int ph = 0; ph < 2; ++ph) {
        const PhaseModel& p = model.phase[b][ph];
        if (p.root != static_cast<int>(b) || p.speed != PhaseModel::Speed::kUnknown ||
            p.heading_unknown) {
          continue;
        }
        if (c.x[static_cast<std::size_t>(p.speed_index)] <= 1e-6 * typical_speed) ++c.odd;
      }
    }
    c.no_interaction = true;
    for (std::size_t b = 0; b < model.phase.size(); ++b) {
      for (int i = 0; i < 2; ++i) {
        if (std::abs(c.key[4 * b + i] - c.key[4 * b + 2 + i]) > 1e-6 * typical_speed) {
          c.no_interaction = false;
        }
      }
    }
    keep.push_back(std::move(c));
  }
  std::sort(keep.begin(), keep.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.odd, a.no_interaction, a.cost, a.key) <
           std::tie(b.odd, b.no_interaction, b.cost, b.key);
  });
  return keep;
}

// Headings of bodies at rest are free: fixed at 0 (frozen), with a warning.
void FreezeRestingHeadings(const MomentumProblem& problem, double typical_speed, Model* model,
                           std::vector<double>* x, std::vector<std::string>* warnings) {
  for (std::size_t b = 0; b < model->phase.size(); ++b) {
    for (int ph = 0; ph < 2; ++ph) {
      const PhaseModel& p = model->phase[b][ph];
      if (p.root != static_cast<int>(b) || !p.heading_unknown) continue;
      double v[2];
      internal::Velocity(*model, b, ph, x->data(), model->g, v);
      if (std::hypot(v[0], v[1]) <= 1e-6 * typical_speed) {
        model->frozen[static_cast<std::size_t>(p.heading_index)] = true;
        (*x)[static_cast<std::size_t>(p.heading_index)] = 0.0;
        warnings->push_back(problem.bodies[b].name + (ph == 0 ? " before" : " after") +
                            ": at rest, its heading is undefined (reported as 0)");
      }
    }
  }
}

// Any rank deficiency beyond the frozen headings means that the values given
// do not determine the unknowns.
void RequireDetermined(const MomentumProblem& problem, const Model& model,
                       const std::vector<double>& x) {
  int free_unknowns = 0;
  for (bool f : model.frozen) free_unknowns += f ? 0 : 1;
  if (model.unknowns == 0) return;
  const Eigen::MatrixXd j = internal::JacobianX(model, x);
  if (!j.allFinite()) throw NotFinite(problem);  // Eigen's SVD of a NaN matrix may crash
  if (internal::Rank(j, model.frozen) >= free_unknowns) return;
  std::string names;
  for (const auto& n : model.unknown_names) names += (names.empty() ? "" : ", ") + n;
  throw InputError(problem.source, problem.bodies_line, "bodies",
                   "under-determined: the equations do not fix all of the unknowns (" + names +
                       ") for the values given (e.g. two unknown speeds along the same "
                       "heading); give more values");
}

// Energies and momentum residuals of the solution `x`, unscaled.
void SetEnergiesAndResiduals(const MomentumProblem& problem, const Model& model,
                             const std::vector<double>& x, MomentumSolution* sol) {
  double p[2][2] = {{0.0, 0.0}, {0.0, 0.0}}, e[2] = {0.0, 0.0};
  for (std::size_t b = 0; b < model.phase.size(); ++b) {
    const double m = problem.bodies[b].mass_kg;
    for (int ph = 0; ph < 2; ++ph) {
      double v[2];
      internal::Velocity(model, b, ph, x.data(), model.g, v);
      p[ph][0] += m * v[0];
      p[ph][1] += m * v[1];
      e[ph] += 0.5 * m * (v[0] * v[0] + v[1] * v[1]);
    }
  }
  sol->energy_before_j = e[0];
  sol->energy_after_j = e[1];
  // An exact solution's rounding (-5.6e-17 J of an elastic problem) is 0.
  const double round_off = 1e-12 * std::max(e[0], e[1]);
  sol->energy_lost_j = std::abs(e[0] - e[1]) <= round_off ? 0.0 : e[0] - e[1];
  sol->momentum_residual_x_kg_mps = p[1][0] - p[0][0];
  sol->momentum_residual_y_kg_mps = p[1][1] - p[0][1];
  sol->momentum_residual_kg_mps =
      std::hypot(sol->momentum_residual_x_kg_mps, sol->momentum_residual_y_kg_mps);
  sol->momentum_residual_relative = sol->momentum_residual_kg_mps / model.momentum_scale;
  if (model.elastic) sol->energy_residual_j = -sol->energy_lost_j;
}

}  // namespace

MomentumSolution SolveMomentum(const MomentumProblem& problem, const MomentumOptions& options) {
  options.Check();
  Model model = internal::BuildModel(problem, options);
  MomentumSolution sol;
  sol.unknowns = model.unknowns;
  sol.one_dimensional = OneDimensional(model);
  sol.equations = internal::Equations(model) - (sol.one_dimensional ? 1 : 0);
  sol.elastic = model.elastic;
  RequireEnoughEquations(problem, model, sol.equations);
  sol.determination = sol.unknowns == 0               ? "no unknowns"
                      : sol.unknowns == sol.equations ? "exactly determined"
                                                      : "over-determined";
  double mass_total = 0.0;
  for (const auto& b : problem.bodies) mass_total += b.mass_kg;
  const double typical_speed = model.momentum_scale / mass_total;
  const double tolerance_cost = 0.5 * options.exact_tolerance * options.exact_tolerance;

  bool exact = false;
  const std::vector<Candidate> keep =
      BestFirst(problem, model, SolveFromEveryStart(model, options, typical_speed), typical_speed,
                tolerance_cost, &exact);
  const Candidate& best = keep.front();
  std::vector<double> x = best.x;
  FreezeRestingHeadings(problem, typical_speed, &model, &x, &sol.warnings);
  RequireDetermined(problem, model, x);
  if (!exact && sol.unknowns == sol.equations) {
    sol.warnings.push_back(
        "no exact solution: the given values are inconsistent; this is the least-squares "
        "compromise");
  }
  if (best.odd > 0) {
    sol.warnings.push_back(
        "a solved speed is zero or negative: that body moves against its given heading");
  }
  if (best.no_interaction) {
    sol.warnings.push_back("the only solution has every body keep its velocity (no collision)");
  }

  bool any_sigma = false;
  for (double s : model.g_sigma) any_sigma = any_sigma || s > 0.0;
  Eigen::MatrixXd cov;
  if (any_sigma) {
    cov = internal::OutputCovariance(model, x);
    if (!cov.allFinite()) {
      any_sigma = false;
      sol.warnings.push_back("the uncertainties are not finite: no sigmas are reported");
    }
  }
  sol.bodies = BodyResults(problem, model, x, any_sigma ? &cov : nullptr);
  for (std::size_t i = 1; i < keep.size(); ++i) {
    sol.alternatives.push_back(BodyResults(problem, model, keep[i].x, nullptr));
  }
  if (!sol.alternatives.empty()) {
    sol.warnings.push_back("the equations have " + std::to_string(keep.size()) +
                           " distinct solutions; the others are listed under 'alternatives'");
  }
  SetEnergiesAndResiduals(problem, model, x, &sol);
  if (any_sigma) {
    const int last = static_cast<int>(cov.rows()) - 1;
    sol.energy_lost_sigma_j = std::sqrt(std::max(0.0, cov(last, last)));
  }
  return sol;
}

std::string MomentumSolution::BriefReport() const {
  std::ostringstream s;
  s << determination << ": " << unknowns << " unknowns, " << equations << " equations; energy lost "
    << energy_lost_j << " J; momentum residual " << momentum_residual_kg_mps << " kg m/s";
  if (!alternatives.empty()) s << "; " << alternatives.size() << " alternative solution(s)";
  return s.str();
}

}  // namespace crashlab::estimation
