// identify.json (docs/identify.md).
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/estimate.h"
#include "estimation/identify.h"

namespace crashlab::estimation {

namespace {

// A predicted position to the micrometre: finer than any track resolves.
double Micrometres(double m) { return std::round(m * 1e6) / 1e6; }

}  // namespace

std::string IdentifyJson(const std::vector<Identification>& identifications,
                         const std::vector<core::Light>& lights) {
  nlohmann::ordered_json vehicles = nlohmann::ordered_json::array();
  for (const Identification& id : identifications) {
    nlohmann::ordered_json ranking = nlohmann::ordered_json::array();
    for (const HypothesisFit& f : id.ranking) {
      nlohmann::ordered_json h;
      h["controller"] = f.hypothesis.label;
      h["kind"] = core::ControllerName(f.hypothesis.controller.kind);
      if (f.hypothesis.student) h["hypothesis"] = true;
      h["fitted"] = f.fitted;
      if (!f.fitted) h["not_fitted_reason"] = f.not_fitted_reason;
      h["weight"] = f.weight;
      h["bic"] = f.bic;
      h["chi2"] = f.chi2;
      h["fit_chi2"] = f.fit_chi2;
      h["parameter_count"] = f.parameters;
      h["rms_residual_m"] = f.rms_residual_m;
      nlohmann::ordered_json params = nlohmann::ordered_json::object();
      for (const auto& [name, e] : f.values) {
        params[name] = core::EstimateJson(e);
      }
      h["parameters"] = params;
      h["parameters_at_bound"] = f.at_bound;
      h["worst"] = {{"t_s", f.worst_t_s},
                    {"x_m", f.worst_x_m},
                    {"y_m", f.worst_y_m},
                    {"residual_m", f.worst_residual_m}};
      if (!f.path_t_s.empty()) {
        nlohmann::ordered_json path;
        path["t_s"] = f.path_t_s;
        path["x_m"] = nlohmann::ordered_json::array();
        path["y_m"] = nlohmann::ordered_json::array();
        for (std::size_t i = 0; i < f.path_t_s.size(); ++i) {
          path["x_m"].push_back(Micrometres(f.path_x_m[i]));
          path["y_m"].push_back(Micrometres(f.path_y_m[i]));
        }
        h["path"] = path;
      }
      ranking.push_back(h);
    }
    nlohmann::ordered_json v;
    v["name"] = id.vehicle;
    v["points"] = id.points;
    v["t0_s"] = id.t0_s;
    v["t1_s"] = id.t1_s;
    v["noise_sigma_m"] = id.noise_sigma_m;
    v["correlation_factor"] = id.correlation_factor;
    if (id.command_gap_pwm < 1e299) v["command_gap_pwm"] = id.command_gap_pwm;
    v["best"] = id.ranking.empty() ? "" : id.best().hypothesis.label;
    v["ranking"] = ranking;
    v["ties"] = id.ties;
    auto test_json = [](const LikelihoodRatioTest& t) {
      return nlohmann::ordered_json{{"simple", t.simple},
                                    {"statistic", t.statistic},
                                    {"dof", t.dof},
                                    {"p_value", t.p_value},
                                    {"verdict", t.verdict}};
    };
    if (id.against_custom) v["against_custom"] = test_json(*id.against_custom);
    if (id.student_against_custom) {
      v["hypothesis_against_custom"] = test_json(*id.student_against_custom);
    }
    v["warnings"] = id.warnings;
    vehicles.push_back(v);
  }
  nlohmann::ordered_json j;
  j["lights"] = nlohmann::ordered_json::array();
  for (const core::Light& l : lights) {
    j["lights"].push_back(
        {{"x_m", l.x_m}, {"y_m", l.y_m}, {"z_m", l.z_m}, {"intensity", l.intensity}});
  }
  j["vehicles"] = vehicles;
  return j.dump(2) + "\n";
}

}  // namespace crashlab::estimation
