// CSV, and the questions and key values as the key file holds them.
#include <cmath>

#include "core/error.h"
#include "core/input_file.h"
#include "core/units.h"
#include "pipeline/homework_internal.h"

namespace crashlab::pipeline::hw {
namespace {

using core::kRadPerDeg;

double UnitFactor(const std::string& unit) {
  const std::optional<homework::Unit> u = homework::FindUnit(unit);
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
  for (const homework::Band& b : q.rule.partial)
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

Json KeyValueJson(const homework::KeyValue& k) {
  Json j;
  if (k.dimension == homework::Dimension::kText) {
    j["text"] = k.text;
    return j;
  }
  j["value"] = k.value_si / UnitFactor(k.unit);
  j["unit"] = k.unit;
  j["value_si"] = k.value_si;
  if (k.sigma_si) j["sigma_si"] = *k.sigma_si;
  if (k.heading_rad) j["heading_deg"] = *k.heading_rad / kRadPerDeg;
  if (k.heading_rad) j["heading_rad"] = *k.heading_rad;
  if (k.heading_sigma_rad) j["heading_sigma_rad"] = *k.heading_sigma_rad;
  Json slips = Json::array();
  for (const homework::Slip& s : k.slips) {
    slips.push_back({{"kind", s.kind}, {"feedback", s.feedback}, {"value_si", s.value_si}});
  }
  j["slips"] = slips;
  return j;
}

homework::KeyValue KeyValueFromJson(const Json& j, const std::string& source,
                                    const std::string& field) {
  homework::KeyValue k;
  try {
    if (j.contains("text")) {
      k.dimension = homework::Dimension::kText;
      k.text = j.at("text").get<std::string>();
      return k;
    }
    k.unit = j.at("unit").get<std::string>();
    k.value_si = j.at("value_si").get<double>();
    if (j.contains("sigma_si")) k.sigma_si = j.at("sigma_si").get<double>();
    if (j.contains("heading_rad")) k.heading_rad = j.at("heading_rad").get<double>();
    if (j.contains("heading_sigma_rad"))
      k.heading_sigma_rad = j.at("heading_sigma_rad").get<double>();
    for (const Json& s : j.at("slips")) {
      k.slips.push_back({s.at("kind").get<std::string>(), s.at("feedback").get<std::string>(),
                         s.at("value_si").get<double>()});
    }
  } catch (const Json::exception& e) {
    throw core::InputError(source, 0, field, std::string("not a key value: ") + e.what());
  }
  return k;
}

}  // namespace crashlab::pipeline::hw
