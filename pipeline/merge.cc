// crashlab merge (pipeline/merge.h).
#include "pipeline/merge.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/input_file.h"
#include "core/output_dir.h"
#include "pipeline/batch_internal.h"
#include "pipeline/sweep.h"

namespace crashlab::pipeline {
namespace fs = std::filesystem;
namespace {

using Json = nlohmann::ordered_json;

struct ShardFolder {
  std::string folder;
  bool sweep = false;  // a sweep's (sweep.json), else a batch's (batch.json)
  BatchManifest manifest;
  std::vector<std::string> columns;
  std::vector<BatchRow> rows;
};

ShardFolder ReadShard(const std::string& folder) {
  std::error_code ec;
  const bool sweep = fs::is_regular_file(fs::path(folder) / "sweep.json", ec);
  const fs::path file = fs::path(folder) / (sweep ? "sweep.json" : "batch.json");
  if (!fs::is_directory(folder, ec) || !fs::is_regular_file(file, ec)) {
    throw core::InputError(folder, 0, "",
                           "not a shard folder: it holds no batch.json or sweep.json (give the "
                           "--out folders of 'crashlab batch --shard K/N' or 'crashlab sweep "
                           "--shard K/N')");
  }
  ShardFolder s;
  s.folder = folder;
  s.sweep = sweep;
  const std::string format = sweep ? kSweepFormat : kBatchFormat;
  try {
    const Json j = Json::parse(core::ReadInputFile(file.string(), "shard manifest"));
    if (j.at("format").get<std::string>() != format) {
      throw core::InputError(file.string(), 0, "format", "expected '" + format + "'");
    }
    BatchManifest& m = s.manifest;
    m.run = j.at("run").get<std::string>();
    m.kind = j.at("kind").get<std::string>();
    m.input = j.at("input").get<std::string>();
    m.shard.index = j.at("shard").at("index").get<int>();
    m.shard.count = j.at("shard").at("count").get<int>();
    m.ids = j.at("inputs").get<std::vector<std::string>>();
    s.columns = j.at("columns").get<std::vector<std::string>>();
    if (!sweep && s.columns != BatchColumns()) {
      throw core::InputError(file.string(), 0, "columns",
                             "not the columns of this crashlab's batch.csv");
    }
    if (s.columns.empty() ||
        std::find(s.columns.begin(), s.columns.end(), "status") == s.columns.end()) {
      throw core::InputError(file.string(), 0, "columns", "no 'status' column");
    }
    s.rows = j.at("rows").get<std::vector<BatchRow>>();
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(file.string(), 0, "", std::string("not a shard manifest: ") + e.what());
  }
  s.manifest.shard.Check(file.string() + " shard");
  return s;
}

// Throws unless `s` is a shard of the same run as `first`.
void CheckSameRun(const ShardFolder& first, const ShardFolder& s) {
  const BatchManifest &a = first.manifest, &b = s.manifest;
  std::string differs;
  if (a.run != b.run || a.ids != b.ids || first.columns != s.columns) {
    differs = "inputs or options (fingerprint " + b.run + ", not " + a.run + ")";
  }
  if (a.shard.count != b.shard.count) {
    differs = "shard count (" + b.shard.Text() + " against " + a.shard.Text() + ")";
  }
  if (first.sweep != s.sweep) differs = "kind (a sweep and a batch)";
  if (!differs.empty()) {
    throw core::InputError(s.folder, 0, "",
                           std::string("a shard of another run than ") + first.folder +
                               ": it differs in its " + differs +
                               "; merge only the N shards of one run");
  }
}

// The shards by index, each once and none missing.
std::vector<const ShardFolder*> InOrder(const std::vector<ShardFolder>& shards) {
  const int n = shards.front().manifest.shard.count;
  std::vector<const ShardFolder*> by_index(static_cast<std::size_t>(n), nullptr);
  for (const ShardFolder& s : shards) {
    const ShardFolder*& slot = by_index[static_cast<std::size_t>(s.manifest.shard.index - 1)];
    if (slot != nullptr) {
      throw core::InputError(s.folder, 0, "",
                             "shard " + s.manifest.shard.Text() + " again (also " + slot->folder +
                                 "): give each shard's folder once");
    }
    slot = &s;
  }
  std::string missing;
  for (int k = 0; k < n; ++k) {
    if (!by_index[static_cast<std::size_t>(k)]) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(k + 1) + "/" + std::to_string(n);
    }
  }
  if (!missing.empty()) {
    throw core::InputError("", 0, "DIR...",
                           "shard(s) " + missing + " missing: give all " + std::to_string(n) +
                               " shard folders of the run");
  }
  return by_index;
}

// The rows of all shards in the batch's order, each checked against the
// input its place holds and, where finished, its sub-folder.
std::vector<BatchRow> MergedRows(const std::vector<const ShardFolder*>& shards) {
  const BatchManifest& m = shards.front()->manifest;
  std::vector<std::size_t> next(shards.size(), 0);
  std::vector<BatchRow> rows;
  for (std::size_t i = 0; i < m.ids.size(); ++i) {
    const std::size_t k = i % shards.size();
    const ShardFolder& s = *shards[k];
    if (next[k] >= s.rows.size() || s.rows[next[k]].size() != s.columns.size() ||
        s.rows[next[k]][0] != m.ids[i]) {
      throw core::InputError(s.folder, 0, "",
                             "holds no row for its input '" + m.ids[i] +
                                 "' (an unfinished or edited shard: run its batch again)");
    }
    const BatchRow& row = s.rows[next[k]++];
    std::error_code ec;
    if (!s.sweep && row[BatchStatusColumn()] == "ok" &&
        !fs::is_regular_file(fs::path(s.folder) / m.ids[i] / kBatchInputFile, ec)) {
      throw core::InputError((fs::path(s.folder) / m.ids[i]).string(), 0, "",
                             "missing or incomplete: its row says finished");
    }
    rows.push_back(row);
  }
  return rows;
}

// Copies the finished inputs' sub-folders into `out`; returns the files copied.
int CopyFolders(const std::vector<const ShardFolder*>& shards, const std::vector<BatchRow>& rows,
                core::OutputDir& out) {
  int files = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i][BatchStatusColumn()] != "ok") continue;
    const std::string& id = rows[i][0];
    const fs::path from = fs::path(shards[i % shards.size()]->folder) / id;
    std::error_code ec;
    std::vector<fs::path> entries;
    for (const auto& e : fs::recursive_directory_iterator(from, ec)) entries.push_back(e.path());
    if (ec) throw core::InputError(from.string(), 0, "", "cannot list: " + ec.message());
    out.Folder(id);
    for (const fs::path& p : entries) {
      const std::string name = (fs::path(id) / fs::relative(p, from)).string();
      if (fs::is_directory(fs::symlink_status(p, ec))) {
        out.Folder(name);
      } else if (fs::is_regular_file(fs::symlink_status(p, ec))) {
        fs::copy_file(p, out.Path(name), ec);
        if (ec)
          throw core::InputError(out.out().string() + "/" + name, 0, "",
                                 "cannot write: " + ec.message());
        ++files;
      }
    }
  }
  return files;
}

}  // namespace

void MergeOptions::Check() const {
  if (folders.empty()) throw core::InputError("", 0, "DIR...", "give the shard folders");
  core::CheckOutputFolder(out);
  std::error_code ec;
  for (const std::string& f : folders) {
    if (fs::exists(out, ec) && fs::exists(f, ec) && fs::equivalent(f, out, ec)) {
      throw core::InputError("", 0, "--out",
                             "'" + out + "' is one of the shard folders; merge into another");
    }
  }
}

MergeOutput Merge(const MergeOptions& options) {
  options.Check();
  std::vector<ShardFolder> shards;
  for (const std::string& f : options.folders) {
    shards.push_back(ReadShard(f));
    CheckSameRun(shards.front(), shards.back());
  }
  const std::vector<const ShardFolder*> ordered = InOrder(shards);
  const std::vector<BatchRow> rows = MergedRows(ordered);
  MergeOutput output;
  const ShardFolder& first = shards.front();
  BatchManifest m = first.manifest;
  m.shard = Shard{};
  output.kind = m.kind;
  output.shards = static_cast<int>(shards.size());
  output.inputs = static_cast<int>(rows.size());
  const std::size_t status = static_cast<std::size_t>(
      std::find(first.columns.begin(), first.columns.end(), "status") - first.columns.begin());
  for (const BatchRow& r : rows) (r[status] == "ok" ? output.ok : output.failed)++;
  core::OutputDir out(options.out);
  if (first.sweep) {
    const std::string csv = SweepCsv(first.columns, rows);
    const std::string json = TableJson(kSweepFormat, m, first.columns, rows);
    out.Write("sweep.csv", csv);
    out.Write("sweep.json", json);
    out.Write("report.html", SweepPage(csv, json));
  } else {
    output.files = CopyFolders(ordered, rows, out);
    const std::string csv = BatchCsv(rows);
    const std::string json = BatchJson(m, rows);
    out.Write("batch.csv", csv);
    out.Write("batch.json", json);
    out.Write("report.html", BatchPage(csv, json));
  }
  out.Commit();
  return output;
}

}  // namespace crashlab::pipeline
