// crashlab sweep (pipeline/sweep.h): the draws' scenarios made by setting
// fields of the resolved scenario's YAML, each simulated on the pool.
#include "pipeline/sweep.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "core/csv.h"
#include "core/error.h"
#include "core/output_dir.h"
#include "core/parallel.h"
#include "core/random.h"
#include "core/scenario.h"
#include "core/yaml_reader.h"
#include "pipeline/batch_internal.h"
#include "pipeline/simulate.h"
#include "report/report.h"

namespace crashlab::pipeline {
namespace {

using Row = std::vector<std::string>;

// The outcome's columns, after the draw's number and its values.
const std::vector<std::string>& OutcomeColumns() {
  static const std::vector<std::string> columns = {"status",
                                                   "message",
                                                   "collided",
                                                   "impact_t_s",
                                                   "speed_before_1_mps",
                                                   "speed_before_2_mps",
                                                   "speed_after_1_mps",
                                                   "speed_after_2_mps",
                                                   "delta_v_1_mps",
                                                   "delta_v_2_mps",
                                                   "restitution",
                                                   "impulse_ns",
                                                   "energy_lost_j",
                                                   "collisions"};
  return columns;
}

std::string Number(double v, const char* format = "%.6g") {
  if (!std::isfinite(v)) return "";
  char text[40];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

bool AllDigits(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

// "vehicles[0].start.x_m" and "vehicles.red.start.x_m" as their parts.
std::vector<std::string> PathParts(const std::string& field) {
  std::vector<std::string> parts;
  std::string part;
  for (const char c : field) {
    if (c == '.' || c == '[' || c == ']') {
      if (!part.empty()) parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  if (!part.empty()) parts.push_back(part);
  return parts;
}

// What `node` holds, for a message: its keys, or its elements' names.
std::string Holds(const YAML::Node& node) {
  std::string text;
  auto add = [&](const std::string& s) { text += (text.empty() ? "" : ", ") + s; };
  if (node.IsMap()) {
    for (const auto& kv : node) add(kv.first.as<std::string>());
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      add(node[i].IsMap() && node[i]["name"] ? node[i]["name"].as<std::string>()
                                             : std::to_string(i));
    }
  }
  return text.empty() ? "nothing" : text;
}

// The scalar at `field` in `root`, bound to the tree (assigning it sets the
// field). Throws core::InputError naming --vary where there is none.
YAML::Node FindField(const YAML::Node& root, const std::string& field) {
  YAML::Node node;
  node.reset(root);
  std::string at = "the scenario";
  for (const std::string& part : PathParts(field)) {
    YAML::Node next;
    bool found = false;
    // Read through a const view: a non-const operator[] adds a missing key.
    const YAML::Node& view = node;
    if (view.IsSequence()) {
      for (std::size_t i = 0; i < view.size() && !found; ++i) {
        const bool named =
            view[i].IsMap() && view[i]["name"] && view[i]["name"].as<std::string>() == part;
        if (named || (AllDigits(part) && std::stoul(part) == i)) {
          next.reset(view[i]);
          found = true;
        }
      }
    } else if (view.IsMap()) {
      for (auto it = view.begin(); it != view.end() && !found; ++it) {
        if (it->first.as<std::string>() == part) {
          next.reset(it->second);
          found = true;
        }
      }
    }
    if (!found) {
      throw core::InputError("", 0, "--vary",
                             "unknown field '" + field + "': " + at + " has no '" + part +
                                 "' (it has: " + Holds(node) + "; docs/scenario.md)");
    }
    at = "'" + (at == "the scenario" ? part : at.substr(1, at.size() - 2) + "." + part) + "'";
    node.reset(next);
  }
  if (!node.IsScalar()) {
    throw core::InputError(
        "", 0, "--vary",
        "'" + field + "' is not one value (it holds: " + Holds(node) + "); name one of them");
  }
  return node;
}

bool IsInteger(const std::string& text) {
  return AllDigits(text[0] == '-' ? text.substr(1) : text);
}

// The value of `v` for one draw, as its text.
std::string DrawValue(const SweepVary& v, bool integer, core::Rng& rng) {
  const double u = rng.Uniform();
  if (!v.range) {
    const std::size_t n = v.choices.size();
    return v.choices[std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)))];
  }
  if (integer) {
    const double span = v.high - v.low + 1.0;
    return Number(std::min(v.high, std::floor(v.low + u * span)), "%.0f");
  }
  return Number(v.low + u * (v.high - v.low), "%.10g");
}

// The scenario of one draw, or the InputError its values give.
core::Scenario ScenarioWith(const std::string& base, const std::vector<SweepVary>& vary,
                            const std::vector<std::string>& values, const std::string& source) {
  const YAML::Node tree = core::ParseYaml(base, source);
  for (std::size_t k = 0; k < vary.size(); ++k) {
    YAML::Node field = FindField(tree, vary[k].field);
    field = values[k];
  }
  YAML::Emitter emitter;
  emitter << tree;
  return core::ParseScenario(emitter.c_str(), source);
}

// Throws core::InputError naming --vary for a field that is not there, or
// an end of its range (each choice) that the scenario's checks refuse.
void CheckVary(const std::string& base, const std::vector<SweepVary>& vary, std::size_t k,
               const std::string& source) {
  const SweepVary& v = vary[k];
  FindField(core::ParseYaml(base, source), v.field);
  std::vector<std::string> values = v.choices;
  if (v.range) values = {Number(v.low, "%.10g"), Number(v.high, "%.10g")};
  for (const std::string& value : values) {
    try {
      std::vector<std::string> set(vary.size());
      for (std::size_t i = 0; i < vary.size(); ++i) {
        set[i] = FindField(core::ParseYaml(base, source), vary[i].field).as<std::string>();
      }
      set[k] = value;
      ScenarioWith(base, vary, set, source);
    } catch (const core::InputError& e) {
      throw core::InputError("", 0, "--vary",
                             v.text + ": the value " + value + " is refused: " + e.field() +
                                 (e.field().empty() ? "" : ": ") + e.message());
    }
  }
}

Row OutcomeRow(const sim::SimResult& r) {
  Row row(OutcomeColumns().size());
  row[0] = "ok";
  row[2] = r.collisions.empty() ? "no" : "yes";
  row[13] = std::to_string(r.collisions.size());
  if (r.collisions.empty()) return row;
  const core::ContactEvent& e = r.collisions.front();
  for (std::size_t k = 0; k < e.vehicles.size() && k < 2; ++k) {
    const int i = e.vehicles[k];
    if (i < 0 || i > 1) continue;
    row[4 + i] = Number(std::hypot(e.before[k].vx_mps, e.before[k].vy_mps));
    row[6 + i] = Number(std::hypot(e.after[k].vx_mps, e.after[k].vy_mps));
    row[8 + i] = Number(e.delta_v_mps[k]);
  }
  row[3] = Number(e.t_s);
  row[10] = Number(e.restitution);
  row[11] = Number(e.impulse_ns);
  row[12] = Number(e.energy_lost_j);
  return row;
}

Row RunDraw(const SweepOptions& o, const std::string& base, const std::vector<bool>& integer,
            int draw) {
  core::Rng rng(o.seed, core::RandomStream::kSweep, static_cast<std::uint64_t>(draw));
  std::vector<std::string> values;
  for (std::size_t k = 0; k < o.vary.size(); ++k) {
    values.push_back(DrawValue(o.vary[k], integer[k], rng));
  }
  Row row = {std::to_string(draw)};
  row.insert(row.end(), values.begin(), values.end());
  Row outcome;
  const std::string source = o.scenario + " (draw " + std::to_string(draw) + ")";
  try {
    const core::Scenario s = ScenarioWith(base, o.vary, values, source);
    outcome = OutcomeRow(SimulateChecked(s, source));
  } catch (const core::InputError& e) {
    outcome.assign(OutcomeColumns().size(), "");
    outcome[0] = "failed";
    outcome[1] = e.field() + (e.field().empty() ? "" : ": ") + e.message();
    for (char& c : outcome[1]) c = static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
  }
  row.insert(row.end(), outcome.begin(), outcome.end());
  return row;
}

std::string RunFingerprint(const SweepOptions& o, const std::string& base) {
  std::string text = std::string(kSweepFormat) + "\n" + o.scenario + "\n" + base + "\n";
  for (const SweepVary& v : o.vary) text += "vary " + v.text + "\n";
  text += "draws " + std::to_string(o.draws) + " seed " + std::to_string(o.seed) + "\n";
  return Fingerprint(text);
}

}  // namespace

SweepVary ParseVary(const std::string& text) {
  SweepVary v;
  v.text = text;
  const std::size_t eq = text.find('=');
  const auto fail = [&](const std::string& why) {
    throw core::InputError("", 0, "--vary",
                           "'" + text + "': " + why +
                               " (expected FIELD=LOW:HIGH or FIELD=A,B,..., e.g. "
                               "collision.restitution=0.1:0.6)");
  };
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) fail("no FIELD=VALUES");
  v.field = text.substr(0, eq);
  const std::string values = text.substr(eq + 1);
  const std::size_t colon = values.find(':');
  if (colon == std::string::npos) {
    v.range = false;
    std::string item;
    for (std::size_t p = 0; p <= values.size(); ++p) {
      if (p == values.size() || values[p] == ',') {
        if (item.empty()) fail("an empty value");
        v.choices.push_back(item);
        item.clear();
      } else {
        item += values[p];
      }
    }
    return v;
  }
  try {
    std::size_t a = 0, b = 0;
    v.low = std::stod(values.substr(0, colon), &a);
    v.high = std::stod(values.substr(colon + 1), &b);
    if (a != colon || b != values.size() - colon - 1) fail("LOW and HIGH must be numbers");
  } catch (const std::logic_error&) {
    fail("LOW and HIGH must be numbers");
  }
  if (!std::isfinite(v.low) || !std::isfinite(v.high) || v.low > v.high) {
    fail("expected finite LOW <= HIGH");
  }
  return v;
}

void SweepOptions::Check() const {
  if (scenario.empty()) throw core::InputError("", 0, "scenario", "give a scenario file");
  if (vary.empty()) throw core::InputError("", 0, "--vary", "give at least one FIELD=LOW:HIGH");
  if (draws < 1 || draws > 100000) throw core::InputError("", 0, "--draws", "expected 1-100000");
  if (jobs < 0 || jobs > 256) throw core::InputError("", 0, "--jobs", "expected 0-256");
  core::CheckOutputFolder(out);
  shard.Check();
  for (std::size_t i = 0; i < vary.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (vary[i].field == vary[j].field) {
        throw core::InputError("", 0, "--vary", "'" + vary[i].field + "' is varied twice");
      }
    }
  }
}

SweepOutput Sweep(const SweepOptions& o, const Progress& progress) {
  o.Check();
  const std::string base = core::ScenarioToYaml(core::LoadScenario(o.scenario));
  std::vector<bool> integer;
  for (std::size_t k = 0; k < o.vary.size(); ++k) {
    CheckVary(base, o.vary, k, o.scenario);
    const std::string now =
        FindField(core::ParseYaml(base, o.scenario), o.vary[k].field).as<std::string>();
    const SweepVary& v = o.vary[k];
    integer.push_back(v.range && IsInteger(now) && std::floor(v.low) == v.low &&
                      std::floor(v.high) == v.high);
  }
  SweepOutput output;
  output.columns = {"draw"};
  for (const SweepVary& v : o.vary) output.columns.push_back(v.field);
  for (const std::string& c : OutcomeColumns()) output.columns.push_back(c);
  output.run = RunFingerprint(o, base);
  BatchManifest manifest{output.run, "sweep", o.scenario, o.shard, {}};
  std::vector<int> here;
  for (int d = 0; d < o.draws; ++d) {
    manifest.ids.push_back(std::to_string(d));
    if (o.shard.Holds(static_cast<std::size_t>(d))) here.push_back(d);
  }
  output.rows.resize(here.size());
  std::mutex mutex;
  int done = 0;
  const int total = static_cast<int>(here.size());
  core::ParallelFor(here.size(), o.jobs, [&](std::size_t k) {
    output.rows[k] = RunDraw(o, base, integer, here[k]);
    std::lock_guard<std::mutex> lock(mutex);
    if (progress) progress("sweep", ++done, total);
  });
  const std::size_t status = 1 + o.vary.size();
  for (const Row& r : output.rows) {
    output.failed += r[status] != "ok";
    output.collided += r[status + 2] == "yes";
  }
  output.draws_here = total;
  const std::string csv = SweepCsv(output.columns, output.rows);
  const std::string json = TableJson(kSweepFormat, manifest, output.columns, output.rows);
  core::OutputDir out(o.out);
  out.Write("sweep.csv", csv);
  out.Write("sweep.json", json);
  out.Write("report.html", SweepPage(csv, json));
  out.Commit();
  return output;
}

std::string SweepCsv(const std::vector<std::string>& columns,
                     const std::vector<std::vector<std::string>>& rows) {
  std::string csv = core::CsvLine(columns);
  for (const Row& r : rows) csv += core::CsvLine(r);
  return csv;
}

std::string SweepPage(const std::string& sweep_csv, const std::string& sweep_json) {
  report::FolderContents contents;
  contents.folder_name = "sweep";
  contents.files["sweep.csv"] = sweep_csv;
  contents.files["sweep.json"] = sweep_json;
  return report::ReportHtml(contents);
}

}  // namespace crashlab::pipeline
