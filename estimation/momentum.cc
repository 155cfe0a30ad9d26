#include "estimation/momentum.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <tuple>

#include "core/error.h"
#include "core/yaml_reader.h"
#include "estimation/ceres_setup.h"
#include "estimation/check.h"

namespace crashlab::estimation {
namespace {

using core::InputError;
using core::MapReader;
using core::ParseYaml;

constexpr double kPi = std::numbers::pi;
constexpr double kDegPerRad = 180.0 / kPi;

double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

// ------------------------------------------------------------------ parsing

// A number, or the word `unknown`.
std::optional<double> NumberOrUnknown(MapReader& r, const std::string& key,
                                      const std::function<std::string(double)>& check = {}) {
  if (!r.Has(key)) r.Fail(key, "missing: give a number or 'unknown'");
  const YAML::Node child = r.Child(key);
  if (child.IsScalar()) {
    if (child.Scalar() == "unknown") return std::nullopt;
    try {
      (void)child.as<double>();
    } catch (const YAML::Exception&) {
      r.Fail(key, "expected a number or 'unknown', got '" + child.Scalar() + "'");
    }
  }
  return r.Number(key, std::nullopt, check);
}

// A 1-sigma for `value_key`; only allowed when that value is given.
double Sigma(MapReader& r, const std::string& key, bool value_given, const std::string& value_key) {
  const double sigma = r.Number(key, 0.0, core::NonNegative());
  if (sigma > 0.0 && !value_given) {
    r.Fail(key, "a sigma needs a given " + value_key + ", not 'unknown'");
  }
  return sigma;
}

MomentumMotion ParseMotion(MapReader& m, bool after) {
  MomentumMotion motion;
  motion.line = m.Line();
  if (m.Has("joined")) {
    motion.kind = MomentumMotion::Kind::kJoined;
    motion.joined = m.String("joined");
    motion.line = m.LineOf("joined");
    m.Finish();
    return motion;
  }
  const bool slide = m.Has("slide");
  if (slide && !after) m.Fail("slide", "a slide is only allowed in 'after'");
  if (slide) {
    motion.kind = MomentumMotion::Kind::kSlide;
    MapReader s(m.Child("slide"), m.file(), m.FieldPath("slide"));
    motion.slide_distance_m = s.Number("distance_m", std::nullopt, core::NonNegative());
    motion.slide_distance_sigma_m = s.Number("distance_sigma_m", 0.0, core::NonNegative());
    motion.friction = s.Number("friction", std::nullopt, core::Positive());
    motion.friction_sigma = s.Number("friction_sigma", 0.0, core::NonNegative());
    motion.end_speed_mps = s.Number("end_speed_mps", 0.0, core::NonNegative());
    motion.end_speed_sigma_mps = s.Number("end_speed_sigma_mps", 0.0, core::NonNegative());
    s.Finish();
    if (m.Has("speed_mps")) m.Fail("speed_mps", "a slide gives the speed: remove speed_mps");
    if (m.Has("speed_sigma_mps")) m.Fail("speed_sigma_mps", "a slide gives the speed");
  } else {
    const auto speed = NumberOrUnknown(m, "speed_mps", [](double v) {
      return v >= 0.0 ? std::string() : std::string("a speed >= 0 (turn the heading instead)");
    });
    motion.speed_mps = speed;
    motion.speed_sigma_mps = Sigma(m, "speed_sigma_mps", speed.has_value(), "speed_mps");
  }
  const bool at_rest = motion.kind == MomentumMotion::Kind::kVelocity && motion.speed_mps &&
                       *motion.speed_mps == 0.0 && motion.speed_sigma_mps == 0.0;
  if (at_rest && !m.Has("heading_deg")) {
    motion.heading_rad = 0.0;  // a body at rest has no heading to give
  } else {
    const auto heading_deg = NumberOrUnknown(m, "heading_deg");
    if (heading_deg) motion.heading_rad = *heading_deg / kDegPerRad;
    motion.heading_sigma_rad =
        Sigma(m, "heading_sigma_deg", heading_deg.has_value(), "heading_deg") / kDegPerRad;
  }
  m.Finish();
  return motion;
}

}  // namespace

MomentumProblem ParseMomentumProblem(const std::string& yaml_text, const std::string& source_name) {
  const YAML::Node root = ParseYaml(yaml_text, source_name);
  MapReader top(root, source_name, "");
  MomentumProblem problem;
  problem.source = source_name;
  if (top.Has("elastic")) {
    try {
      problem.elastic = top.Child("elastic").as<bool>();
    } catch (const YAML::Exception&) {
      top.Fail("elastic", "expected true or false");
    }
  }
  if (!top.Has("bodies")) top.Fail("bodies", "missing required list of bodies");
  const YAML::Node list = top.Child("bodies");
  problem.bodies_line = top.LineOf("bodies");
  if (!list.IsSequence()) top.Fail("bodies", "expected a list of bodies (- name: ...)");
  if (list.size() < 2) top.Fail("bodies", "expected at least two bodies");
  for (std::size_t i = 0; i < list.size(); ++i) {
    MapReader b(list[i], source_name, "bodies[" + std::to_string(i) + "]");
    MomentumBody body;
    body.line = b.Line();
    body.name = b.String("name");
    if (body.name.empty()) b.Fail("name", "expected a non-empty name");
    for (const auto& other : problem.bodies) {
      if (other.name == body.name) b.Fail("name", "duplicate body name '" + body.name + "'");
    }
    body.mass_kg = b.Number("mass_kg", std::nullopt, core::Positive());
    body.mass_sigma_kg = b.Number("mass_sigma_kg", 0.0, core::NonNegative());
    for (const bool after : {false, true}) {
      const std::string key = after ? "after" : "before";
      if (!b.Has(key)) b.Fail(key, "missing required map (speed_mps, heading_deg, ...)");
      MapReader m(b.Child(key), source_name, b.FieldPath(key));
      (after ? body.after : body.before) = ParseMotion(m, after);
    }
    b.Finish();
    problem.bodies.push_back(std::move(body));
  }
  // Joins name existing bodies and end at a body that moves by itself.
  for (std::size_t i = 0; i < problem.bodies.size(); ++i) {
    for (const bool after : {false, true}) {
      const std::string field =
          "bodies[" + std::to_string(i) + "]." + (after ? "after" : "before") + ".joined";
      std::size_t current = i;
      for (std::size_t steps = 0;; ++steps) {
        const MomentumMotion& m =
            after ? problem.bodies[current].after : problem.bodies[current].before;
        if (m.kind != MomentumMotion::Kind::kJoined) break;
        const auto it = std::find_if(problem.bodies.begin(), problem.bodies.end(),
                                     [&](const MomentumBody& b) { return b.name == m.joined; });
        const int line = after ? problem.bodies[i].after.line : problem.bodies[i].before.line;
        if (it == problem.bodies.end()) {
          std::string names;
          for (const auto& b : problem.bodies) names += (names.empty() ? "" : ", ") + b.name;
          throw InputError(source_name, line, field,
                           "no body named '" + m.joined + "' (bodies: " + names + ")");
        }
        const std::size_t next = static_cast<std::size_t>(it - problem.bodies.begin());
        if (next == current)
          throw InputError(source_name, line, field, "a body cannot join itself");
        if (steps > problem.bodies.size()) {
          throw InputError(source_name, line, field,
                           "joins go round in a circle: one body of the group must give its "
                           "speed_mps and heading_deg");
        }
        current = next;
      }
    }
  }
  top.Finish();
  return problem;
}

MomentumProblem LoadMomentumProblem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the problem file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseMomentumProblem(text.str(), path);
}

void MomentumOptions::Check() const {
  internal::CheckField(gravity_mps2 > 0.0, "gravity_mps2", gravity_mps2, "an acceleration > 0");
  internal::CheckField(starts >= 1, "starts", starts, "at least 1");
  internal::CheckField(max_iterations >= 1, "max_iterations", max_iterations, "at least 1");
  internal::CheckField(exact_tolerance > 0.0, "exact_tolerance", exact_tolerance, "a number > 0");
}

namespace {

// ------------------------------------------------------------------ the equations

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

int Equations(const Model& model) { return model.elastic ? 3 : 2; }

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
    CRASHLAB_CHECK(false, "join to an unknown body survived parsing");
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

// ------------------------------------------------------------------ solving

struct Candidate {
  std::vector<double> x;
  double cost = 0.0;        // 0.5 |r|^2 (scaled residuals)
  std::vector<double> key;  // every body's velocity components, before and after
  int odd = 0;              // solved speeds that are negative or zero against a given heading
  bool no_interaction = false;
};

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

// A speed unknown whose heading is unknown too can be negated with the heading
// turned by 180 degrees: keep speeds >= 0 and headings in (-pi, pi].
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

// Reported quantities as a function of (x, g): every body's velocity before
// and after (vx, vy), then the energy lost.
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

// Linear propagation of the given sigmas to the outputs: x(g) is defined by
// minimising |r(x, g)|, so dx/dg = -J_x^+ J_g (exact for a square system,
// Gauss-Newton for least squares); then dO/dg = O_g + O_x dx/dg.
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

}  // namespace

MomentumSolution SolveMomentum(const MomentumProblem& problem, const MomentumOptions& options) {
  options.Check();
  Model model = BuildModel(problem, options);
  MomentumSolution sol;
  sol.unknowns = model.unknowns;
  sol.equations = Equations(model);
  sol.elastic = model.elastic;
  if (sol.unknowns > sol.equations) {
    std::string names;
    for (const auto& n : model.unknown_names) names += (names.empty() ? "" : ", ") + n;
    throw InputError(problem.source, problem.bodies_line, "bodies",
                     "under-determined: " + std::to_string(sol.unknowns) + " unknowns (" + names +
                         ") but only " + std::to_string(sol.equations) +
                         " equations (momentum x and y" +
                         (model.elastic ? ", kinetic energy" : "") + "); give " +
                         std::to_string(sol.unknowns - sol.equations) + " more value(s)" +
                         (model.elastic ? "" : " or add 'elastic: true'"));
  }
  sol.determination = sol.unknowns == 0               ? "no unknowns"
                      : sol.unknowns == sol.equations ? "exactly determined"
                                                      : "over-determined";
  double mass_total = 0.0;
  for (const auto& b : problem.bodies) mass_total += b.mass_kg;
  const double typical_speed = model.momentum_scale / mass_total;
  const double tolerance_cost = 0.5 * options.exact_tolerance * options.exact_tolerance;

  // Solve from every start; keep the physically distinct solutions.
  std::vector<Candidate> found;
  const int starts = model.unknowns == 0 ? 1 : options.starts;
  for (int k = 0; k < starts; ++k) {
    std::vector<double> x = StartingPoint(model, k, typical_speed);
    if (model.unknowns > 0) x = SolveFrom(model, x, options);
    Canonicalise(model, x);
    Candidate c;
    c.cost = ScaledCost(model, x);
    c.key = VelocityKey(model, x);
    c.x = std::move(x);
    const bool duplicate = std::any_of(found.begin(), found.end(), [&](const Candidate& f) {
      for (std::size_t i = 0; i < c.key.size(); ++i) {
        if (std::abs(c.key[i] - f.key[i]) > 1e-6 * std::max(typical_speed, 1e-12)) return false;
      }
      return true;
    });
    if (!duplicate) found.push_back(std::move(c));
  }
  double best_cost = found.front().cost;
  for (const auto& c : found) best_cost = std::min(best_cost, c.cost);
  const bool exact = best_cost <= tolerance_cost;
  std::vector<Candidate> keep;
  for (auto& c : found) {
    const bool same_level =
        exact ? c.cost <= tolerance_cost : c.cost <= best_cost * (1.0 + 1e-6) + 1e-300;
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
  // Preferred: solved speeds positive along given headings, bodies actually
  // interacting, smallest residual; ties broken by the velocities themselves so
  // that the choice is deterministic.
  std::sort(keep.begin(), keep.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.odd, a.no_interaction, a.cost, a.key) <
           std::tie(b.odd, b.no_interaction, b.cost, b.key);
  });
  const Candidate& best = keep.front();

  // Degeneracy: headings of bodies at rest are free and fixed at 0; any other
  // rank deficiency means the values given do not determine the unknowns.
  std::vector<double> x = best.x;
  for (std::size_t b = 0; b < model.phase.size(); ++b) {
    for (int ph = 0; ph < 2; ++ph) {
      const PhaseModel& p = model.phase[b][ph];
      if (p.root != static_cast<int>(b) || !p.heading_unknown) continue;
      double v[2];
      Velocity(model, b, ph, x.data(), model.g, v);
      if (std::hypot(v[0], v[1]) <= 1e-6 * typical_speed) {
        model.frozen[static_cast<std::size_t>(p.heading_index)] = true;
        x[static_cast<std::size_t>(p.heading_index)] = 0.0;
        sol.warnings.push_back(problem.bodies[b].name + (ph == 0 ? " before" : " after") +
                               ": at rest, its heading is undefined (reported as 0)");
      }
    }
  }
  int free_unknowns = 0;
  for (bool f : model.frozen) free_unknowns += f ? 0 : 1;
  if (model.unknowns > 0 && Rank(JacobianX(model, x), model.frozen) < free_unknowns) {
    std::string names;
    for (const auto& n : model.unknown_names) names += (names.empty() ? "" : ", ") + n;
    throw InputError(problem.source, problem.bodies_line, "bodies",
                     "under-determined: the equations do not fix all of the unknowns (" + names +
                         ") for the values given (e.g. two unknown speeds along the same "
                         "heading); give more values");
  }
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
  if (any_sigma) cov = OutputCovariance(model, x);
  sol.bodies = BodyResults(problem, model, x, any_sigma ? &cov : nullptr);
  for (std::size_t i = 1; i < keep.size(); ++i) {
    sol.alternatives.push_back(BodyResults(problem, model, keep[i].x, nullptr));
  }
  if (!sol.alternatives.empty()) {
    sol.warnings.push_back("the equations have " + std::to_string(keep.size()) +
                           " distinct solutions; the others are listed under 'alternatives'");
  }

  // Energies and residuals, unscaled.
  double p[2][2] = {{0.0, 0.0}, {0.0, 0.0}}, e[2] = {0.0, 0.0};
  for (std::size_t b = 0; b < model.phase.size(); ++b) {
    const double m = problem.bodies[b].mass_kg;
    for (int ph = 0; ph < 2; ++ph) {
      double v[2];
      Velocity(model, b, ph, x.data(), model.g, v);
      p[ph][0] += m * v[0];
      p[ph][1] += m * v[1];
      e[ph] += 0.5 * m * (v[0] * v[0] + v[1] * v[1]);
    }
  }
  sol.energy_before_j = e[0];
  sol.energy_after_j = e[1];
  sol.energy_lost_j = e[0] - e[1];
  if (any_sigma) {
    const int last = static_cast<int>(cov.rows()) - 1;
    sol.energy_lost_sigma_j = std::sqrt(std::max(0.0, cov(last, last)));
  }
  sol.momentum_residual_x_kg_mps = p[1][0] - p[0][0];
  sol.momentum_residual_y_kg_mps = p[1][1] - p[0][1];
  sol.momentum_residual_kg_mps =
      std::hypot(sol.momentum_residual_x_kg_mps, sol.momentum_residual_y_kg_mps);
  sol.momentum_residual_relative = sol.momentum_residual_kg_mps / model.momentum_scale;
  if (model.elastic) sol.energy_residual_j = e[1] - e[0];
  return sol;
}

std::string MomentumSolution::BriefReport() const {
  std::ostringstream s;
  s << determination << ": " << unknowns << " unknowns, " << equations << " equations; energy lost "
    << energy_lost_j << " J; momentum residual " << momentum_residual_kg_mps << " kg m/s";
  if (!alternatives.empty()) s << "; " << alternatives.size() << " alternative solution(s)";
  return s.str();
}

namespace {

nlohmann::ordered_json VelocityJson(const MomentumVelocity& v) {
  nlohmann::ordered_json j;
  j["speed_mps"] = v.speed_mps;
  j["heading_deg"] = v.heading_rad * kDegPerRad;
  if (v.speed_sigma_mps) j["speed_sigma_mps"] = *v.speed_sigma_mps;
  if (v.heading_sigma_rad) j["heading_sigma_deg"] = *v.heading_sigma_rad * kDegPerRad;
  nlohmann::ordered_json solved = nlohmann::ordered_json::array();
  if (v.speed_solved) solved.push_back("speed_mps");
  if (v.heading_solved) solved.push_back("heading_deg");
  j["solved"] = solved;
  return j;
}

nlohmann::ordered_json BodiesJson(const std::vector<MomentumBodyResult>& bodies) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& b : bodies) {
    nlohmann::ordered_json j;
    j["name"] = b.name;
    j["mass_kg"] = b.mass_kg;
    j["before"] = VelocityJson(b.before);
    j["after"] = VelocityJson(b.after);
    list.push_back(j);
  }
  return list;
}

}  // namespace

std::string MomentumSolutionJson(const MomentumSolution& s) {
  nlohmann::ordered_json j;
  j["determination"] = s.determination;
  j["unknowns"] = s.unknowns;
  j["equations"] = s.equations;
  j["elastic"] = s.elastic;
  j["bodies"] = BodiesJson(s.bodies);
  j["energy_before_J"] = s.energy_before_j;
  j["energy_after_J"] = s.energy_after_j;
  j["energy_lost_J"] = s.energy_lost_j;
  if (s.energy_lost_sigma_j) j["energy_lost_sigma_J"] = *s.energy_lost_sigma_j;
  j["momentum_residual"] = {{"x_kg_mps", s.momentum_residual_x_kg_mps},
                            {"y_kg_mps", s.momentum_residual_y_kg_mps},
                            {"norm_kg_mps", s.momentum_residual_kg_mps},
                            {"relative", s.momentum_residual_relative}};
  if (s.energy_residual_j) j["energy_residual_J"] = *s.energy_residual_j;
  nlohmann::ordered_json alternatives = nlohmann::ordered_json::array();
  for (const auto& a : s.alternatives) alternatives.push_back(BodiesJson(a));
  j["alternatives"] = alternatives;
  j["warnings"] = s.warnings;
  return j.dump(2) + "\n";
}

}  // namespace crashlab::estimation
