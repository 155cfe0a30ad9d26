// The rows of batch.csv and the files that carry them (pipeline/batch.h):
// batch.csv itself, batch.json, and each finished input's batch_input.json.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/csv.h"
#include "core/input_file.h"
#include "pipeline/batch_internal.h"

namespace crashlab::pipeline {
namespace {

using Json = nlohmann::ordered_json;

enum Column {
  kInput,
  kSource,
  kKind,
  kStatus,
  kExitCode,
  kMessage,
  kFolder,
  kVehicle1,
  kVehicle2,
  kSpeedBefore1,  // value, then sigma, for both vehicles: 4 columns
  kSpeedAfter1 = kSpeedBefore1 + 4,
  kImpactT = kSpeedAfter1 + 4,
  kDeltaV1,
  kRestitution = kDeltaV1 + 4,
  kRestitutionSigma,
  kImpactFrom,
  kVerdictMomentum,
  kVerdictEnergy,
  kVerdict,
  kWarnings,
  kColumnCount
};

// Numbers as batch.csv writes them: 6 significant figures, "" for none.
std::string Number(double v) {
  if (!std::isfinite(v)) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// A field on one line: control characters (a message's line breaks) become spaces.
std::string OneLine(std::string text) {
  for (char& c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return text;
}

void SetEstimate(BatchRow& row, int column, const core::Estimate& e) {
  row[column] = Number(e.value);
  row[column + 1] = e.sigma ? Number(*e.sigma) : "";
}

std::string Joined(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& s : items) text += (text.empty() ? "" : " | ") + OneLine(s);
  return text;
}

}  // namespace

const std::vector<std::string>& BatchColumns() {
  static const std::vector<std::string> columns = {"input",
                                                   "source",
                                                   "kind",
                                                   "status",
                                                   "exit_code",
                                                   "message",
                                                   "folder",
                                                   "vehicle_1",
                                                   "vehicle_2",
                                                   "speed_before_1_mps",
                                                   "speed_before_1_sigma_mps",
                                                   "speed_before_2_mps",
                                                   "speed_before_2_sigma_mps",
                                                   "speed_after_1_mps",
                                                   "speed_after_1_sigma_mps",
                                                   "speed_after_2_mps",
                                                   "speed_after_2_sigma_mps",
                                                   "impact_t_s",
                                                   "delta_v_1_mps",
                                                   "delta_v_1_sigma_mps",
                                                   "delta_v_2_mps",
                                                   "delta_v_2_sigma_mps",
                                                   "restitution",
                                                   "restitution_sigma",
                                                   "impact_from",
                                                   "verdict_momentum",
                                                   "verdict_energy",
                                                   "verdict",
                                                   "warnings"};
  return columns;
}

int BatchStatusColumn() { return kStatus; }

bool IsReservedBatchName(const std::string& name) {
  return name == "batch.csv" || name == "batch.json" || name == "report.html";
}

BatchRow EmptyRow(const BatchInput& input) {
  BatchRow row(kColumnCount);
  row[kInput] = input.id;
  row[kSource] = OneLine(input.listed);
  row[kKind] = input.simulate ? "simulate" : "reconstruct";
  return row;
}

BatchRow FailedRow(const BatchInput& input, int exit_code, const std::string& message) {
  BatchRow row = EmptyRow(input);
  row[kStatus] = "failed";
  row[kExitCode] = std::to_string(exit_code);
  row[kMessage] = OneLine(message);
  return row;
}

BatchRow ReconstructionRow(const BatchInput& input, const ReconstructOutput& output) {
  BatchRow row = EmptyRow(input);
  row[kStatus] = "ok";
  row[kExitCode] = "0";
  row[kFolder] = input.id;
  const estimation::Reconstruction& rec = output.fitted.reconstruction;
  const auto& impact = rec.impact;
  for (std::size_t k = 0; k < rec.vehicles.size() && k < 2; ++k) {
    const estimation::VehicleReconstruction& v = rec.vehicles[k];
    const int i = static_cast<int>(k);
    row[kVehicle1 + i] = v.name;
    SetEstimate(row, kSpeedBefore1 + 2 * i, impact ? v.PreImpact().speed_mps : v.initial.speed_mps);
    SetEstimate(row, kSpeedAfter1 + 2 * i, impact ? v.PostImpact().speed_mps : v.final.speed_mps);
    if (!impact) continue;
    core::Estimate dv = impact->delta_v_mps[k];
    if (impact->pulse) {
      // The pulse names its vehicles in its own order.
      const auto& p = *impact->pulse;
      dv = p.delta_v_mps[p.vehicles[0] == v.name ? 0 : 1];
    }
    SetEstimate(row, kDeltaV1 + 2 * i, dv);
  }
  if (impact) {
    row[kImpactT] = Number(impact->pulse ? impact->pulse->t_s : impact->t_s);
    SetEstimate(row, kRestitution,
                impact->pulse ? impact->pulse->restitution : impact->restitution);
    row[kImpactFrom] = impact->pulse ? "simulation fit" : "fit windows";
    row[kVerdictMomentum] = impact->momentum_verdict;
    row[kVerdictEnergy] = impact->energy_verdict;
    row[kVerdict] = OneLine(impact->verdict);
  } else {
    row[kVerdict] = OneLine("no impact: " + rec.no_impact_reason);
  }
  std::vector<std::string> warnings = rec.warnings;
  if (output.fitted.simulation) {
    for (const std::string& w : output.fitted.simulation->warnings) {
      warnings.push_back("simulation fit: " + w);
    }
  }
  row[kWarnings] = Joined(warnings);
  return row;
}

BatchRow SimulationRow(const BatchInput& input, const SimulateOutput& output) {
  BatchRow row = EmptyRow(input);
  row[kStatus] = "ok";
  row[kExitCode] = "0";
  row[kFolder] = input.id;
  for (std::size_t k = 0; k < output.names.size() && k < 2; ++k) {
    row[kVehicle1 + static_cast<int>(k)] = output.names[k];
  }
  std::vector<std::string> warnings;
  for (const sim::StagingNote& n : output.result.staging) {
    if (n.warning) warnings.push_back(n.vehicle + " " + n.text);
  }
  row[kWarnings] = Joined(warnings);
  if (output.result.collisions.empty()) {
    row[kVerdict] = "no collision";
    return row;
  }
  const core::ContactEvent& e = output.result.collisions.front();
  for (std::size_t k = 0; k < 2 && k < e.vehicles.size(); ++k) {
    const int i = e.vehicles[k];  // the scenario's first two vehicles have columns
    if (i < 0 || i > 1) continue;
    row[kSpeedBefore1 + 2 * i] = Number(std::hypot(e.before[k].vx_mps, e.before[k].vy_mps));
    row[kSpeedAfter1 + 2 * i] = Number(std::hypot(e.after[k].vx_mps, e.after[k].vy_mps));
    row[kDeltaV1 + 2 * i] = Number(e.delta_v_mps[k]);
  }
  row[kImpactT] = Number(e.t_s);
  row[kRestitution] = Number(e.restitution);
  row[kImpactFrom] = "simulator";
  const std::size_t more = output.result.collisions.size() - 1;
  row[kVerdict] = "the first collision" + (more ? " of " + std::to_string(more + 1) : "");
  return row;
}

std::string CanonicalInput(const BatchInput& in) {
  Json j;
  j["format"] = "crashlab batch input 1";
  j["id"] = in.id;
  j["source"] = in.listed;
  if (in.simulate) {
    j["simulate"] = in.scenario;
    return j.dump();
  }
  const TrackOptions& t = in.track;
  char fps[32];
  std::snprintf(fps, sizeof fps, "%.17g", t.fps);
  j["reconstruct"] = {{"video", t.video},       {"fps", fps},
                      {"camera", t.camera},     {"trk", t.trk},
                      {"trk_unit", t.trk_unit}, {"trk_mass_unit", t.trk_mass_unit},
                      {"vehicles", t.vehicles}, {"mode", t.mode},
                      {"init", t.init},         {"simulation_fit", in.simulation_fit}};
  return j.dump();
}

std::string BatchCsv(const std::vector<BatchRow>& rows) {
  std::string text = core::CsvLine(BatchColumns());
  for (const BatchRow& r : rows) text += core::CsvLine(r);
  return text;
}

std::string TableJson(const std::string& format, const BatchManifest& m,
                      const std::vector<std::string>& columns, const std::vector<BatchRow>& rows) {
  Json j;
  j["format"] = format;
  j["run"] = m.run;
  j["kind"] = m.kind;
  j["input"] = m.input;
  j["shard"] = {{"index", m.shard.index}, {"count", m.shard.count}};
  j["inputs"] = m.ids;
  const auto status = std::find(columns.begin(), columns.end(), "status") - columns.begin();
  int ok = 0;
  for (const BatchRow& r : rows) ok += r[static_cast<std::size_t>(status)] == "ok";
  j["here"] = rows.size();
  j["ok"] = ok;
  j["failed"] = static_cast<int>(rows.size()) - ok;
  j["columns"] = columns;
  j["rows"] = rows;
  return j.dump(1) + "\n";
}

std::string BatchJson(const BatchManifest& m, const std::vector<BatchRow>& rows) {
  return TableJson(kBatchFormat, m, BatchColumns(), rows);
}

std::string BatchInputJson(const std::string& fingerprint, const BatchRow& row) {
  Json j;
  j["format"] = "crashlab batch input 1";
  j["fingerprint"] = fingerprint;
  j["columns"] = BatchColumns();
  j["row"] = row;
  return j.dump(1) + "\n";
}

BatchRow ReusableRow(const std::string& folder, const std::string& fingerprint) {
  const std::filesystem::path file = std::filesystem::path(folder) / kBatchInputFile;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return {};
  try {
    const Json j = Json::parse(core::ReadInputFile(file.string(), "batch input"));
    if (j.at("fingerprint").get<std::string>() != fingerprint ||
        j.at("columns").get<std::vector<std::string>>() != BatchColumns()) {
      return {};
    }
    BatchRow row = j.at("row").get<BatchRow>();
    return row.size() == BatchColumns().size() && row[kStatus] == "ok" ? row : BatchRow{};
  } catch (const std::exception&) {
    return {};  // damaged: the input runs again
  }
}

}  // namespace crashlab::pipeline
