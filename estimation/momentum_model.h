// Internal to estimation/ (momentum*.cc): a momentum problem as equations.
// The given quantities g (masses, given speeds and headings, slides) and the
// unknowns x (solved speeds and headings) are two vectors; each body's phase
// (before, after) says where its speed and heading come from. The residuals
// are conservation of momentum (and of kinetic energy when elastic), scaled
// so that least squares weighs them alike.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/units.h"
#include "estimation/momentum.h"

namespace crashlab::estimation::internal {

using core::kDegPerRad;  // core/units.h
using core::kPi;
using core::WrapAngle;  // into (-pi, pi]

// Where one phase's speed and heading come from: a given value (index into the
// vector of given quantities `g`) or an unknown (index into the parameters `x`).
struct PhaseModel {
  int root = 0;  // the body whose velocity this body shares (itself unless joined)
  enum class Speed { kGiven, kUnknown, kSlide } speed = Speed::kGiven;
  int speed_index = -1;  // g or x
  int slide_index = -1;  // g: distance, friction, end speed
  bool heading_unknown = false;
  int heading_index = -1;  // g or x
};

struct Model {
  std::vector<double> g;                         // given quantities (SI)
  std::vector<double> g_sigma;                   // their 1-sigma
  std::vector<int> mass_index;                   // per body, into g
  std::vector<std::array<PhaseModel, 2>> phase;  // per body: [before, after]
  int unknowns = 0;
  std::vector<std::string> unknown_names;
  bool elastic = false;
  double gravity = 9.81;
  double momentum_scale = 1.0;  // kg m/s
  double energy_scale = 1.0;    // J
  // Heading unknowns fixed at their current value (bodies found at rest).
  std::vector<bool> frozen;
};

template <typename T>
void Velocity(const Model& model, std::size_t body, int ph, const T* x,
              const std::vector<double>& g, T* v) {
  const PhaseModel& p = model.phase[static_cast<std::size_t>(model.phase[body][ph].root)][ph];
  T speed(0.0);
  switch (p.speed) {
    case PhaseModel::Speed::kGiven:
      speed = T(g[p.speed_index]);
      break;
    case PhaseModel::Speed::kUnknown:
      speed = x[p.speed_index];
      break;
    case PhaseModel::Speed::kSlide: {
      const double v2 = g[p.slide_index + 2] * g[p.slide_index + 2] +
                        2.0 * g[p.slide_index + 1] * model.gravity * g[p.slide_index];
      speed = T(std::sqrt(std::max(v2, 0.0)));
      break;
    }
  }
  const T heading = p.heading_unknown ? x[p.heading_index] : T(g[p.heading_index]);
  using std::cos;
  using std::sin;
  v[0] = speed * cos(heading);
  v[1] = speed * sin(heading);
}

// Momentum after - before (2), and energy after - before (1, elastic only),
// divided by their scales so that least squares weighs them alike.
template <typename T>
void Residuals(const Model& model, const T* x, const std::vector<double>& g, T* r) {
  T p[2][2] = {{T(0.0), T(0.0)}, {T(0.0), T(0.0)}};
  T e[2] = {T(0.0), T(0.0)};
  for (std::size_t b = 0; b < model.phase.size(); ++b) {
    const double m = g[model.mass_index[b]];
    for (int ph = 0; ph < 2; ++ph) {
      T v[2];
      Velocity(model, b, ph, x, g, v);
      p[ph][0] += m * v[0];
      p[ph][1] += m * v[1];
      e[ph] += 0.5 * m * (v[0] * v[0] + v[1] * v[1]);
    }
  }
  r[0] = (p[1][0] - p[0][0]) / model.momentum_scale;
  r[1] = (p[1][1] - p[0][1]) / model.momentum_scale;
  if (model.elastic) r[2] = (e[1] - e[0]) / model.energy_scale;
}

struct ConservationFunctor {
  const Model* model;
  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    Residuals(*model, parameters[0], model->g, residuals);
    return true;
  }
};

inline int Equations(const Model& model) { return model.elastic ? 3 : 2; }

// The equations of `problem`. Throws core::InputError (naming the problem's
// file and `bodies` line) for a join to a body it does not have.
Model BuildModel(const MomentumProblem& problem, const MomentumOptions& options);

// Every body's velocity components, before and after: what tells solutions
// apart.
std::vector<double> VelocityKey(const Model& model, const std::vector<double>& x);

// 0.5 |r|^2 of the scaled residuals.
double ScaledCost(const Model& model, const std::vector<double>& x);

// A speed unknown whose heading is unknown too can be negated with the heading
// turned by 180 degrees: keep speeds >= 0 and headings in (-pi, pi].
void Canonicalise(const Model& model, std::vector<double>& x);

// d(residuals)/dx by central differences.
Eigen::MatrixXd JacobianX(const Model& model, const std::vector<double>& x);

// Numerical rank of `j` over the columns not frozen.
int Rank(const Eigen::MatrixXd& j, const std::vector<bool>& frozen);

// Reported quantities as a function of (x, g): every body's velocity before
// and after (vx, vy), then the energy lost.
std::vector<double> Outputs(const Model& model, const std::vector<double>& x,
                            const std::vector<double>& g);

// Linear propagation of the given sigmas to the outputs: x(g) is defined by
// minimising |r(x, g)|, so dx/dg = -J_x^+ J_g (exact for a square system,
// Gauss-Newton for least squares); then dO/dg = O_g + O_x dx/dg. NaN where
// the Jacobians are not finite.
Eigen::MatrixXd OutputCovariance(const Model& model, const std::vector<double>& x);

}  // namespace crashlab::estimation::internal
