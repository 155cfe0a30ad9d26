// The questions, key values and clip block as key.json holds them.
#include "homework/key.h"

#include <cmath>

#include "core/error.h"
#include "core/estimate.h"
#include "core/units.h"

namespace crashlab::homework {
namespace {

using core::kRadPerDeg;

double UnitFactor(const std::string& unit) {
  const std::optional<Unit> u = FindUnit(unit);
  return u ? u->si_per_unit : 1.0;
}

}  // namespace

Json QuestionJson(const Question& q) {
  Json rule = Json::object();
  const double f = UnitFactor(q.unit);
  if (q.rule.rtol) rule["rtol"] = *q.rule.rtol;
  if (q.rule.atol_si) rule["atol"] = *q.rule.atol_si / f;
  if (q.rule.sigfigs) rule["sigfigs"] = *q.rule.sigfigs;
  if (q.rule.sigma_k) rule["sigma"] = *q.rule.sigma_k;
  rule["heading_atol_deg"] = q.rule.heading_atol_rad / kRadPerDeg;
  Json bands = Json::array();
  for (const Band& b : q.rule.partial)
    bands.push_back({{"within", b.within}, {"credit", b.credit}});
  rule["partial"] = bands;
  return {{"id", q.id},     {"text", q.text},     {"quantity", q.quantity},
          {"unit", q.unit}, {"points", q.points}, {"rule", rule}};
}

Question QuestionFromJson(const Json& j, const std::string& source, const std::string& field) {
  Question q;
  try {
    q.id = j.at("id").get<std::string>();
    q.text = j.at("text").get<std::string>();
    q.quantity = j.at("quantity").get<std::string>();
    q.unit = j.at("unit").get<std::string>();
    q.points = j.at("points").get<double>();
    const Json& r = j.at("rule");
    const double f = UnitFactor(q.unit);
    if (r.contains("rtol")) q.rule.rtol = r.at("rtol").get<double>();
    if (r.contains("atol")) q.rule.atol_si = r.at("atol").get<double>() * f;
    if (r.contains("sigfigs")) q.rule.sigfigs = r.at("sigfigs").get<int>();
    if (r.contains("sigma")) q.rule.sigma_k = r.at("sigma").get<double>();
    q.rule.heading_atol_rad = r.at("heading_atol_deg").get<double>() * kRadPerDeg;
    for (const Json& b : r.at("partial")) {
      q.rule.partial.push_back({b.at("within").get<double>(), b.at("credit").get<double>()});
    }
  } catch (const Json::exception& e) {
    throw core::InputError(source, 0, field, std::string("not a key's question: ") + e.what());
  }
  std::string why;
  const auto dim = QuantityDimension(q.quantity, &why);
  if (!dim) throw core::InputError(source, 0, field + ".quantity", why);
  q.dimension = dim->first;
  q.rule.Check(source, 0, field + ".rule");
  if (!(std::isfinite(q.points) && q.points >= 0.0 && q.points <= 1e4))
    throw core::InputError(source, 0, field + ".points", "expected a number in [0, 1e4]");
  return q;
}

// A key value in the question's unit, as every estimate is written
// (core::EstimateJson: value, sigma, interval_95), its heading in degrees the
// same way, and the slips' values in the unit too.
Json KeyValueJson(const KeyValue& k) {
  Json j;
  if (k.dimension == Dimension::kText) {
    j["text"] = k.text;
    return j;
  }
  const double f = UnitFactor(k.unit);
  j["unit"] = k.unit;
  const Json estimate =
      core::EstimateJson(core::MakeEstimate(k.value_si, k.sigma_si, core::kZ95), 1.0 / f);
  for (const auto& [name, value] : estimate.items()) j[name] = value;
  if (k.heading_rad) {
    j["heading_deg"] = core::EstimateJson(
        core::MakeEstimate(*k.heading_rad, k.heading_sigma_rad, core::kZ95), core::kDegPerRad);
  }
  Json slips = Json::array();
  for (const Slip& s : k.slips) {
    slips.push_back({{"kind", s.kind}, {"feedback", s.feedback}, {"value", s.value_si / f}});
  }
  j["slips"] = slips;
  return j;
}

KeyValue KeyValueFromJson(const Json& j, const std::string& source, const std::string& field) {
  KeyValue k;
  try {
    if (j.contains("text")) {
      k.dimension = Dimension::kText;
      k.text = j.at("text").get<std::string>();
      return k;
    }
    k.unit = j.at("unit").get<std::string>();
    const double f = UnitFactor(k.unit);
    k.value_si = j.at("value").get<double>() * f;
    if (!j.at("sigma").is_null()) k.sigma_si = j.at("sigma").get<double>() * f;
    if (j.contains("heading_deg")) {
      const Json& h = j.at("heading_deg");
      k.heading_rad = h.at("value").get<double>() * kRadPerDeg;
      if (!h.at("sigma").is_null()) k.heading_sigma_rad = h.at("sigma").get<double>() * kRadPerDeg;
    }
    for (const Json& s : j.at("slips")) {
      k.slips.push_back({s.at("kind").get<std::string>(), s.at("feedback").get<std::string>(),
                         s.at("value").get<double>() * f});
    }
  } catch (const Json::exception& e) {
    throw core::InputError(source, 0, field, std::string("not a key value: ") + e.what());
  }
  return k;
}

Json ClipJson(const ClipInfo& clip) {
  Json j;
  j["trk_unit"] = clip.trk_unit;
  if (clip.impact_t_s) j["impact_t_s"] = *clip.impact_t_s;
  Json tracks = Json::array();
  for (const auto& [v, t] : clip.tracks) tracks.push_back({{"vehicle", v}, {"track", t}});
  j["tracks"] = tracks;
  Json vehicles = Json::array();
  for (const core::VehicleSpec& v : clip.vehicles) {
    vehicles.push_back({{"name", v.name},
                        {"mass_kg", v.mass_kg},
                        {"length_m", v.length_m},
                        {"width_m", v.width_m},
                        {"height_m", v.height_m}});
  }
  j["vehicles"] = vehicles;
  return j;
}

ClipInfo ClipFromJson(const Json& j, const std::string& source) {
  ClipInfo c;
  try {
    c.trk_unit = j.at("trk_unit").get<std::string>();
    if (j.contains("impact_t_s")) c.impact_t_s = j.at("impact_t_s").get<double>();
    for (const Json& t : j.at("tracks")) {
      c.tracks.emplace_back(t.at("vehicle").get<std::string>(), t.at("track").get<std::string>());
    }
    for (const Json& v : j.at("vehicles")) {
      core::VehicleSpec s;
      s.name = v.at("name").get<std::string>();
      s.mass_kg = v.at("mass_kg").get<double>();
      s.length_m = v.at("length_m").get<double>();
      s.width_m = v.at("width_m").get<double>();
      s.height_m = v.at("height_m").get<double>();
      c.vehicles.push_back(s);
    }
  } catch (const Json::exception& e) {
    throw core::InputError(source, 0, "clip", std::string("not a key's clip block: ") + e.what());
  }
  return c;
}

std::uint64_t VariantSeed(std::uint64_t spec_seed, const std::string& student) {
  std::uint64_t h = 14695981039346656037ull;
  const std::string text = std::to_string(spec_seed) + ":" + student;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace crashlab::homework
