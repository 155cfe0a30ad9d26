#include "estimation/momentum_model.h"

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace crashlab::estimation::internal {

Model BuildModel(const MomentumProblem& problem, const MomentumOptions& options) {
  Model model;
  model.elastic = problem.elastic;
  model.gravity = options.gravity_mps2;
  auto give = [&](double value, double sigma) {
    model.g.push_back(value);
    model.g_sigma.push_back(sigma);
    return static_cast<int>(model.g.size()) - 1;
  };
  auto unknown = [&](const std::string& name) {
    model.unknown_names.push_back(name);
    return model.unknowns++;
  };
  const std::size_t n = problem.bodies.size();
  model.phase.resize(n);
  auto index_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < n; ++i) {
      if (problem.bodies[i].name == name) return static_cast<int>(i);
    }
    // The parser rejects this; a problem built in code may not have been parsed.
    throw core::InputError(problem.source, problem.bodies_line, "bodies",
                           "a join to '" + name + "', which is not a body of the problem");
  };
  double momentum_scale = 0.0, energy_scale = 0.0, mass_total = 0.0;
  std::vector<std::array<double, 2>> known_speed_of(n, {-1.0, -1.0});
  for (std::size_t b = 0; b < n; ++b) {
    const MomentumBody& body = problem.bodies[b];
    model.mass_index.push_back(give(body.mass_kg, body.mass_sigma_kg));
    mass_total += body.mass_kg;
    for (int ph = 0; ph < 2; ++ph) {
      const MomentumMotion& m = ph == 0 ? body.before : body.after;
      const std::string prefix = body.name + (ph == 0 ? ".before." : ".after.");
      PhaseModel& p = model.phase[b][ph];
      p.root = static_cast<int>(b);
      if (m.kind == MomentumMotion::Kind::kJoined) {
        int root = index_of(m.joined);
        const MomentumBody* rb = &problem.bodies[static_cast<std::size_t>(root)];
        while ((ph == 0 ? rb->before : rb->after).kind == MomentumMotion::Kind::kJoined) {
          root = index_of((ph == 0 ? rb->before : rb->after).joined);
          rb = &problem.bodies[static_cast<std::size_t>(root)];
        }
        p.root = root;
        continue;
      }
      double known_speed = -1.0;
      if (m.kind == MomentumMotion::Kind::kSlide) {
        p.speed = PhaseModel::Speed::kSlide;
        p.slide_index = give(m.slide_distance_m, m.slide_distance_sigma_m);
        give(m.friction, m.friction_sigma);
        give(m.end_speed_mps, m.end_speed_sigma_mps);
        known_speed = std::sqrt(m.end_speed_mps * m.end_speed_mps +
                                2.0 * m.friction * options.gravity_mps2 * m.slide_distance_m);
      } else if (m.speed_mps) {
        p.speed = PhaseModel::Speed::kGiven;
        p.speed_index = give(*m.speed_mps, m.speed_sigma_mps);
        known_speed = *m.speed_mps;
      } else {
        p.speed = PhaseModel::Speed::kUnknown;
        p.speed_index = unknown(prefix + "speed_mps");
      }
      if (m.heading_rad) {
        p.heading_index = give(*m.heading_rad, m.heading_sigma_rad);
      } else {
        p.heading_unknown = true;
        p.heading_index = unknown(prefix + "heading_deg");
      }
      if (known_speed >= 0.0) known_speed_of[b][ph] = known_speed;
    }
  }
  // Momentum and energy scales from the given speeds; joined bodies move with
  // their group's root, so each member's mass counts.
  for (std::size_t b = 0; b < n; ++b) {
    for (int ph = 0; ph < 2; ++ph) {
      const auto root = static_cast<std::size_t>(model.phase[b][ph].root);
      const double speed = known_speed_of[root][ph];
      if (speed < 0.0) continue;
      momentum_scale += problem.bodies[b].mass_kg * speed;
      energy_scale += 0.5 * problem.bodies[b].mass_kg * speed * speed;
    }
  }
  // With no given speed at all, a 1 m/s reference keeps the scales finite.
  model.momentum_scale = momentum_scale > 0.0 ? momentum_scale : mass_total;
  model.energy_scale = energy_scale > 0.0 ? energy_scale : 0.5 * mass_total;
  model.frozen.assign(static_cast<std::size_t>(model.unknowns), false);
  return model;
}

std::vector<double> VelocityKey(const Model& model, const std::vector<double>& x) {
  std::vector<double> key;
  for (std::size_t b = 0; b < model.phase.size(); ++b) {
    for (int ph = 0; ph < 2; ++ph) {
      double v[2];
      Velocity(model, b, ph, x.data(), model.g, v);
      key.push_back(v[0]);
      key.push_back(v[1]);
    }
  }
  return key;
}

double ScaledCost(const Model& model, const std::vector<double>& x) {
  double r[3] = {0.0, 0.0, 0.0};
  Residuals(model, x.data(), model.g, r);
  return 0.5 * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
}

void Canonicalise(const Model& model, std::vector<double>& x) {
  for (std::size_t b = 0; b < model.phase.size(); ++b) {
    for (const PhaseModel& p : model.phase[b]) {
      if (p.root != static_cast<int>(b)) continue;
      if (p.speed == PhaseModel::Speed::kUnknown && p.heading_unknown &&
          x[static_cast<std::size_t>(p.speed_index)] < 0.0) {
        x[static_cast<std::size_t>(p.speed_index)] *= -1.0;
        x[static_cast<std::size_t>(p.heading_index)] += kPi;
      }
      if (p.heading_unknown) {
        x[static_cast<std::size_t>(p.heading_index)] =
            WrapAngle(x[static_cast<std::size_t>(p.heading_index)]);
      }
    }
  }
}

Eigen::MatrixXd JacobianX(const Model& model, const std::vector<double>& x) {
  const int m = Equations(model);
  Eigen::MatrixXd j(m, model.unknowns);
  for (int i = 0; i < model.unknowns; ++i) {
    std::vector<double> xp = x, xm = x;
    const double h = 1e-6 * std::max(1.0, std::abs(x[static_cast<std::size_t>(i)]));
    xp[static_cast<std::size_t>(i)] += h;
    xm[static_cast<std::size_t>(i)] -= h;
    double rp[3], rm[3];
    Residuals(model, xp.data(), model.g, rp);
    Residuals(model, xm.data(), model.g, rm);
    for (int r = 0; r < m; ++r) j(r, i) = (rp[r] - rm[r]) / (2.0 * h);
  }
  return j;
}

int Rank(const Eigen::MatrixXd& j, const std::vector<bool>& frozen) {
  std::vector<int> cols;
  for (int i = 0; i < j.cols(); ++i) {
    if (!frozen[static_cast<std::size_t>(i)]) cols.push_back(i);
  }
  if (cols.empty()) return 0;
  Eigen::MatrixXd sub(j.rows(), static_cast<int>(cols.size()));
  for (std::size_t c = 0; c < cols.size(); ++c) sub.col(static_cast<int>(c)) = j.col(cols[c]);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(sub);
  const auto& s = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < s.size(); ++i) {
    if (s(i) > 1e-7 * std::max(1.0, s(0))) ++rank;
  }
  return rank;
}

std::vector<double> Outputs(const Model& model, const std::vector<double>& x,
                            const std::vector<double>& g) {
  std::vector<double> out;
  double e[2] = {0.0, 0.0};
  for (std::size_t b = 0; b < model.phase.size(); ++b) {
    const double m = g[model.mass_index[b]];
    for (int ph = 0; ph < 2; ++ph) {
      double v[2];
      Velocity(model, b, ph, x.data(), g, v);
      out.push_back(v[0]);
      out.push_back(v[1]);
      e[ph] += 0.5 * m * (v[0] * v[0] + v[1] * v[1]);
    }
  }
  out.push_back(e[0] - e[1]);
  return out;
}

Eigen::MatrixXd OutputCovariance(const Model& model, const std::vector<double>& x) {
  const int m = Equations(model);
  const int ng = static_cast<int>(model.g.size());
  std::vector<int> free_cols;
  for (int i = 0; i < model.unknowns; ++i) {
    if (!model.frozen[static_cast<std::size_t>(i)]) free_cols.push_back(i);
  }
  const Eigen::MatrixXd jx_full = JacobianX(model, x);
  Eigen::MatrixXd jx(m, static_cast<int>(free_cols.size()));
  for (std::size_t c = 0; c < free_cols.size(); ++c) {
    jx.col(static_cast<int>(c)) = jx_full.col(free_cols[c]);
  }
  Eigen::MatrixXd jg(m, ng);
  for (int i = 0; i < ng; ++i) {
    std::vector<double> gp = model.g, gm = model.g;
    const double h = 1e-6 * std::max(1.0, std::abs(model.g[static_cast<std::size_t>(i)]));
    gp[static_cast<std::size_t>(i)] += h;
    gm[static_cast<std::size_t>(i)] -= h;
    double rp[3], rm[3];
    Residuals(model, x.data(), gp, rp);
    Residuals(model, x.data(), gm, rm);
    for (int r = 0; r < m; ++r) jg(r, i) = (rp[r] - rm[r]) / (2.0 * h);
  }
  if (!jx.allFinite() || !jg.allFinite()) {  // a decomposition of NaNs may crash: NaN sigmas
    const auto no = static_cast<Eigen::Index>(Outputs(model, x, model.g).size());
    return Eigen::MatrixXd::Constant(no, no, std::numeric_limits<double>::quiet_NaN());
  }
  Eigen::MatrixXd dxdg = Eigen::MatrixXd::Zero(model.unknowns, ng);
  if (!free_cols.empty()) {
    const Eigen::MatrixXd s = -jx.completeOrthogonalDecomposition().solve(jg);
    for (std::size_t c = 0; c < free_cols.size(); ++c)
      dxdg.row(free_cols[c]) = s.row(static_cast<int>(c));
  }
  // Central differences of the outputs along each given quantity, with x
  // following it to first order.
  const std::size_t no = Outputs(model, x, model.g).size();
  Eigen::MatrixXd d(static_cast<int>(no), ng);
  for (int i = 0; i < ng; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(model.g[static_cast<std::size_t>(i)]));
    std::vector<double> gp = model.g, gm = model.g, xp = x, xm = x;
    gp[static_cast<std::size_t>(i)] += h;
    gm[static_cast<std::size_t>(i)] -= h;
    for (int k = 0; k < model.unknowns; ++k) {
      xp[static_cast<std::size_t>(k)] += h * dxdg(k, i);
      xm[static_cast<std::size_t>(k)] -= h * dxdg(k, i);
    }
    const auto op = Outputs(model, xp, gp), om = Outputs(model, xm, gm);
    for (std::size_t o = 0; o < no; ++o) d(static_cast<int>(o), i) = (op[o] - om[o]) / (2.0 * h);
  }
  Eigen::VectorXd var(ng);
  for (int i = 0; i < ng; ++i)
    var(i) =
        model.g_sigma[static_cast<std::size_t>(i)] * model.g_sigma[static_cast<std::size_t>(i)];
  return d * var.asDiagonal() * d.transpose();
}

}  // namespace crashlab::estimation::internal
