#include "estimation/experiment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/parallel.h"
#include "estimation/braitenberg_dynamics.h"
#include "estimation/check.h"

namespace crashlab::estimation {

void ExperimentOptions::Check() const {
  internal::CheckPositionSigma("noise_sigma_m", noise_sigma_m, "");
  internal::CheckField(fps >= 1.0 && fps <= 1000.0, "fps", fps, "1-1000 frames per second");
  internal::CheckField(duration_s >= 0.0 && duration_s <= 120.0, "duration_s", duration_s,
                       "0 (the scenario's) to 120 s");
  internal::CheckField(grid_m >= 0.02 && grid_m <= 2.0, "grid_m", grid_m, "0.02-2 m");
  internal::CheckField(arena_half_m >= 0.2 && arena_half_m <= 20.0, "arena_half_m", arena_half_m,
                       "0.2-20 m");
}

std::vector<std::array<double, 2>> PredictPath(const core::Scenario& world,
                                               const core::VehicleSpec& vehicle,
                                               const core::ControllerSpec& controller, double scale,
                                               double dt_s, double duration_s) {
  core::VehicleSpec v = vehicle;
  v.controller = controller;
  const internal::RobotDynamics robot(v, world.lights, world.floor_friction);
  double s[internal::kRobotStateSize] = {v.start.x_m, v.start.y_m, v.start.heading_rad, 0.0, 0.0};
  const std::array<double, 2> cruise = robot.Cruising(s, scale);
  s[3] = cruise[0];
  s[4] = cruise[1];
  std::vector<std::array<double, 2>> path;
  const int frames = static_cast<int>(std::floor(duration_s / dt_s + 1e-9)) + 1;
  for (int f = 0; f < frames; ++f) {
    if (f > 0) robot.Advance(s, scale, dt_s);
    path.push_back({s[0], s[1]});
  }
  return path;
}

namespace {

double SquaredDistance(const std::vector<std::array<double, 2>>& a,
                       const std::vector<std::array<double, 2>>& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    sum += std::pow(a[i][0] - b[i][0], 2) + std::pow(a[i][1] - b[i][1], 2);
  }
  return sum;
}

// The candidate's score: the closest pair's discrimination, each rival's
// supply scale fitted (golden-section search over 0.5-2 in log scale).
ExperimentCandidate Score(const core::Scenario& world, const core::VehicleSpec& vehicle,
                          const std::vector<ControllerHypothesis>& hypotheses, double dt,
                          double duration, double sigma) {
  ExperimentCandidate c;
  c.lamp_x_m = world.lights.front().x_m;
  c.lamp_y_m = world.lights.front().y_m;
  std::vector<std::vector<std::array<double, 2>>> truth;
  for (const ControllerHypothesis& h : hypotheses) {
    truth.push_back(PredictPath(world, vehicle, h.controller, 1.0, dt, duration));
  }
  c.discrimination = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hypotheses.size(); ++i) {
    for (std::size_t j = 0; j < hypotheses.size(); ++j) {
      if (i == j) continue;
      auto cost = [&](double log_scale) {
        return SquaredDistance(truth[i], PredictPath(world, vehicle, hypotheses[j].controller,
                                                     std::exp(log_scale), dt, duration));
      };
      const double g = 0.5 * (std::sqrt(5.0) - 1.0);
      double lo = std::log(0.5), hi = std::log(2.0);
      double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
      double f1 = cost(x1), f2 = cost(x2);
      for (int it = 0; it < 10; ++it) {
        if (f1 < f2) {
          hi = x2;
          x2 = x1;
          f2 = f1;
          x1 = hi - g * (hi - lo);
          f1 = cost(x1);
        } else {
          lo = x1;
          x1 = x2;
          f1 = f2;
          x2 = lo + g * (hi - lo);
          f2 = cost(x2);
        }
      }
      const double d = std::min({f1, f2, cost(0.0)}) / (2.0 * sigma * sigma);
      if (d < c.discrimination) {
        c.discrimination = d;
        c.closest_pair = hypotheses[i].label + " / " + hypotheses[j].label;
      }
    }
  }
  return c;
}

}  // namespace

ExperimentDesign DesignExperiment(const core::Scenario& base, const std::string& vehicle,
                                  const std::vector<ControllerHypothesis>& hypotheses,
                                  const ExperimentOptions& options) {
  options.Check();
  if (base.lights.empty()) {
    throw core::InputError("", 0, "lights",
                           "the scenario has no lamps: the experiment places its first lamp");
  }
  const core::VehicleSpec* v = nullptr;
  for (const core::VehicleSpec& s : base.vehicles) {
    if (s.name == vehicle || vehicle.empty()) v = v ? v : &s;
  }
  if (v == nullptr) {
    throw core::InputError("", 0, "--vehicle", "the scenario has no vehicle '" + vehicle + "'");
  }
  if (hypotheses.size() < 2) {
    throw core::InputError("", 0, "--hypotheses", "at least two hypotheses to tell apart");
  }
  for (const ControllerHypothesis& h : hypotheses) {
    if (h.controller.kind == core::ControllerKind::kCustom && h.fit_program) {
      throw core::InputError("", 0, "--hypotheses",
                             "custom with free gains is what a run measures, not a story to rule "
                             "out: name the controllers (or a none:PWM) to tell apart");
    }
  }
  ExperimentDesign design;
  design.vehicle = v->name;
  design.hypotheses = hypotheses;
  design.frame_dt_s = 1.0 / options.fps;
  const double duration = options.duration_s > 0.0 ? options.duration_s : base.duration_s;
  // The arena: the walls' extent, else a square around the start.
  double x0 = v->start.x_m - options.arena_half_m, x1 = v->start.x_m + options.arena_half_m;
  double y0 = v->start.y_m - options.arena_half_m, y1 = v->start.y_m + options.arena_half_m;
  if (!base.walls.empty()) {
    x0 = y0 = 1e300;
    x1 = y1 = -1e300;
    for (const core::WallSegment& w : base.walls) {
      x0 = std::min({x0, w.x1_m, w.x2_m});
      x1 = std::max({x1, w.x1_m, w.x2_m});
      y0 = std::min({y0, w.y1_m, w.y2_m});
      y1 = std::max({y1, w.y1_m, w.y2_m});
    }
  }
  std::vector<std::array<double, 2>> grid;
  for (double x = x0; x <= x1 + 1e-9; x += options.grid_m) {
    for (double y = y0; y <= y1 + 1e-9; y += options.grid_m) {
      if (std::hypot(x - v->start.x_m, y - v->start.y_m) >= 0.15) grid.push_back({x, y});
    }
  }
  design.candidates.resize(grid.size());
  core::ParallelFor(grid.size(), 0, [&](std::size_t k) {
    core::Scenario world = base;
    world.lights.front().x_m = grid[k][0];
    world.lights.front().y_m = grid[k][1];
    design.candidates[k] =
        Score(world, *v, hypotheses, design.frame_dt_s, duration, options.noise_sigma_m);
  });
  design.current = Score(base, *v, hypotheses, design.frame_dt_s, duration, options.noise_sigma_m);
  design.best = design.current;
  for (const ExperimentCandidate& c : design.candidates) {
    if (c.discrimination > design.best.discrimination) design.best = c;
  }
  design.scenario = base;
  design.scenario.duration_s = duration;
  design.scenario.lights.front().x_m = design.best.lamp_x_m;
  design.scenario.lights.front().y_m = design.best.lamp_y_m;
  for (const ControllerHypothesis& h : hypotheses) {
    design.paths.push_back(
        PredictPath(design.scenario, *v, h.controller, 1.0, design.frame_dt_s, duration));
  }
  const double needed = std::log(99.0 * static_cast<double>(hypotheses.size() - 1));
  design.runs_to_099 = design.best.discrimination > 0.0 ? needed / design.best.discrimination
                                                        : std::numeric_limits<double>::infinity();
  return design;
}

std::string ExperimentJson(const ExperimentDesign& d) {
  auto candidate = [](const ExperimentCandidate& c) {
    return nlohmann::json{{"lamp_x_m", c.lamp_x_m},
                          {"lamp_y_m", c.lamp_y_m},
                          {"discrimination", c.discrimination},
                          {"closest_pair", c.closest_pair}};
  };
  nlohmann::json j;
  j["vehicle"] = d.vehicle;
  nlohmann::json labels = nlohmann::json::array();
  for (const ControllerHypothesis& h : d.hypotheses) labels.push_back(h.label);
  j["hypotheses"] = labels;
  j["best"] = candidate(d.best);
  j["current"] = candidate(d.current);
  j["runs_to_weight_0_99"] =
      std::isfinite(d.runs_to_099) ? nlohmann::json(d.runs_to_099) : nlohmann::json(nullptr);
  nlohmann::json all = nlohmann::json::array();
  for (const ExperimentCandidate& c : d.candidates) all.push_back(candidate(c));
  j["candidates"] = all;
  return j.dump(2) + "\n";
}

}  // namespace crashlab::estimation
