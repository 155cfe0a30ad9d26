// CSV, and the questions and key values as the key file holds them.
#include <cmath>

#include "core/error.h"
#include "core/input_file.h"
#include "pipeline/homework_internal.h"

namespace crashlab::pipeline::hw {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

double UnitFactor(const std::string& unit) {
  const std::optional<homework::Unit> u = homework::FindUnit(unit);
  return u ? u->si_per_unit : 1.0;
}

}  // namespace

std::vector<CsvRow> ParseCsv(const std::string& text, const std::string& source,
                             std::size_t max_rows) {
  const std::string_view body = core::WithoutByteOrderMark(text);
  if (const int bad = core::FirstLineNotText(body); bad != 0) {
    throw core::InputError(source, bad, "",
                           "not UTF-8 text (binary data, or another encoding such as UTF-16)");
  }
  std::vector<CsvRow> rows;
  CsvRow row;
  std::string field;
  int line = 1;
  bool quoted = false, any = false;
  row.line = 1;
  auto end_row = [&] {
    row.fields.push_back(field);
    field.clear();
    const bool blank = row.fields.size() == 1 && row.fields[0].empty();
    if (!blank) rows.push_back(row);
    if (rows.size() > max_rows) {
      throw core::InputError(source, line, "", "more than " + std::to_string(max_rows) + " rows");
    }
    row = CsvRow{};
    any = false;
  };
  for (std::size_t i = 0; i < body.size(); ++i) {
    const char c = body[i];
    if (c == '\n') ++line;
    if (quoted) {
      if (c == '"' && i + 1 < body.size() && body[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
      continue;
    }
    if (!any) row.line = line - (c == '\n' ? 1 : 0);
    any = true;
    if (c == '"' && field.empty()) {
      quoted = true;
    } else if (c == ',') {
      row.fields.push_back(field);
      field.clear();
    } else if (c == '\n') {
      if (!field.empty() && field.back() == '\r') field.pop_back();
      end_row();
    } else {
      field += c;
    }
  }
  if (quoted) throw core::InputError(source, line, "", "a quoted field is not closed");
  if (any || !field.empty()) end_row();
  return rows;
}

int ColumnOf(const CsvRow& header, const std::string& name) {
  for (std::size_t i = 0; i < header.fields.size(); ++i) {
    std::string f = header.fields[i];
    while (!f.empty() && f.back() == ' ') f.pop_back();
    while (!f.empty() && f.front() == ' ') f.erase(f.begin());
    if (f == name) return static_cast<int>(i);
  }
  return -1;
}

std::string CsvField(const std::string& value) {
  std::string v = value;
  if (!v.empty() &&
      (v[0] == '=' || v[0] == '+' || v[0] == '@' ||
       (v[0] == '-' &&
        (v.size() == 1 || !(std::isdigit(static_cast<unsigned char>(v[1])) || v[1] == '.'))))) {
    v = "'" + v;
  }
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string CsvLine(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) s += ',';
    s += CsvField(fields[i]);
  }
  s += '\n';
  return s;
}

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
