// crashlab batch (pipeline/batch.h): each input of this shard run into its
// own sub-folder on the thread pool, then the table and the page.
#include "pipeline/batch.h"

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <new>

#include "core/error.h"
#include "core/output_dir.h"
#include "core/parallel.h"
#include "core/scenario.h"
#include "pipeline/batch_internal.h"
#include "report/report.h"

namespace crashlab::pipeline {
namespace fs = std::filesystem;
namespace {

// The files at the top of a previous run's sub-folder: stale unless the new
// run writes them again (an input's folder is replaced whole).
std::vector<std::string> PreviousFiles(const fs::path& folder) {
  std::vector<std::string> files;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return files;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
    if (e.is_regular_file(ec)) files.push_back(e.path().filename().string());
  }
  return files;
}

BatchRow RunReconstruction(const BatchInput& in, core::OutputDir& out, int inner_jobs,
                           core::SpareThreads* spare) {
  ReconstructOptions o;
  o.track = in.track;
  o.track.out = out.out().string();
  o.fit.simulation.enabled = in.simulation_fit;
  o.fit.simulation.jobs = inner_jobs;
  o.fit.simulation.spare_threads = spare;
  return ReconstructionRow(in, ReconstructInto(o, out, Progress()));
}

BatchRow RunSimulation(const BatchInput& in, core::OutputDir& out) {
  SimulateOutput s;
  s.scenario = core::LoadScenario(in.scenario);
  s.result = SimulateChecked(s.scenario, in.scenario);
  for (const auto& v : s.scenario.vehicles) s.names.push_back(v.name);
  WriteSimulation(s.scenario, s.result, out);
  return SimulationRow(in, s);
}

// `text` with every `from` replaced by `to`.
std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  if (from.empty()) return text;
  for (std::size_t p = text.find(from); p != std::string::npos;
       p = text.find(from, p + to.size())) {
    text.replace(p, from.size(), to);
  }
  return text;
}

// One input into out_root/id, committed with its batch_input.json; a failure
// of any kind becomes its row, with the exit status the command would give.
// A message names the input's folder by its id alone ("pucks/tracks.csv"),
// never by --out or the staging folder, so that every shard and every
// machine writes the same row.
BatchRow RunInput(const BatchInput& in, const fs::path& out_root, const std::string& fingerprint,
                  int inner_jobs, core::SpareThreads* spare) {
  const fs::path folder = out_root / in.id;
  std::string staging;
  const auto failed = [&](int code, const std::string& message) {
    std::string m = ReplaceAll(message, staging, in.id);
    m = ReplaceAll(m, fs::absolute(folder).lexically_normal().string(), in.id);
    return FailedRow(in, code, ReplaceAll(m, folder.string(), in.id));
  };
  try {
    core::OutputDir out(folder);
    staging = out.Path("").parent_path().string();
    const BatchRow row =
        in.simulate ? RunSimulation(in, out) : RunReconstruction(in, out, inner_jobs, spare);
    out.Write(kBatchInputFile, BatchInputJson(fingerprint, row));
    out.Commit(PreviousFiles(folder));
    return row;
  } catch (const core::InputError& e) {
    return failed(core::kExitBadInput, e.what());
  } catch (const core::InternalError& e) {
    return failed(core::kExitInternalError, std::string("internal error: ") + e.what());
  } catch (const std::bad_alloc&) {
    return failed(core::kExitInternalError, "internal error: out of memory");
  } catch (const std::exception& e) {
    return failed(core::kExitInternalError, std::string("internal error: ") + e.what());
  }
}

std::string KindOf(const std::vector<BatchInput>& inputs) {
  bool simulate = false, reconstruct = false;
  for (const BatchInput& in : inputs) (in.simulate ? simulate : reconstruct) = true;
  return simulate && reconstruct ? "mixed" : simulate ? "simulate" : "reconstruct";
}

}  // namespace

void BatchOptions::Check() const {
  if (input.empty()) {
    throw core::InputError("", 0, "INPUT", "give a folder of clips or scenarios, or a CSV list");
  }
  core::CheckOutputFolder(out);
  if (jobs < 0 || jobs > 256) {
    throw core::InputError("", 0, "--jobs", "expected 0 (one per core) to 256");
  }
  shard.Check();
}

std::string BatchRunFingerprint(const std::vector<BatchInput>& inputs) {
  std::string all = "crashlab batch 1\n";
  for (const BatchInput& in : inputs) all += CanonicalInput(in) + "\n";
  return Fingerprint(all);
}

BatchOutput Batch(const BatchOptions& options, const Progress& progress) {
  BatchOutput output;
  output.inputs = BatchInputs(options);
  output.run = BatchRunFingerprint(output.inputs);
  for (std::size_t i = 0; i < output.inputs.size(); ++i) {
    if (options.shard.Holds(i)) output.here.push_back(i);
  }
  // The list is good: from here every input's folder is committed into --out
  // as it finishes, so that an interrupted batch resumes.
  std::error_code ec;
  fs::create_directories(options.out, ec);
  if (ec) throw core::InputError(options.out, 0, "", "cannot create folder: " + ec.message());
  // --jobs threads in all: inputs side by side, and an input's own
  // simulations on the threads left over (all of them for one input alone;
  // none with --jobs 1), and on those that have no input left to start (the
  // last inputs' simulations on the cores the others have finished with).
  // The bytes do not depend on any of these numbers.
  const int threads = core::ThreadsFor(options.jobs);
  const int inner_jobs =
      std::max(1, threads / std::max<int>(1, static_cast<int>(output.here.size())));
  core::SpareThreads spare;
  output.rows.resize(output.here.size());
  std::vector<char> reused(output.here.size(), 0);
  std::mutex mutex;
  int done = 0;
  const int total = static_cast<int>(output.here.size());
  if (progress) progress("batch", 0, total);
  core::ParallelForLending(output.here.size(), options.jobs, spare, [&](std::size_t k) {
    const BatchInput& in = output.inputs[output.here[k]];
    const std::string fingerprint = Fingerprint(CanonicalInput(in));
    BatchRow row;
    if (!options.redo) row = ReusableRow((fs::path(options.out) / in.id).string(), fingerprint);
    reused[k] = !row.empty();
    if (row.empty()) row = RunInput(in, options.out, fingerprint, inner_jobs, &spare);
    output.rows[k] = std::move(row);
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (progress) progress("batch", done, total);
  });
  for (std::size_t k = 0; k < output.rows.size(); ++k) {
    if (reused[k]) {
      ++output.reused;
    } else {
      ++output.ran;
    }
    if (output.rows[k][BatchStatusColumn()] != "ok") ++output.failed;
  }
  const std::string csv = BatchCsv(output.rows);
  BatchManifest manifest{output.run, KindOf(output.inputs), options.input, options.shard, {}};
  for (const BatchInput& in : output.inputs) manifest.ids.push_back(in.id);
  const std::string json = BatchJson(manifest, output.rows);
  core::OutputDir top(options.out);
  top.Write("batch.csv", csv);
  top.Write("batch.json", json);
  top.Write("report.html", BatchPage(csv, json));
  top.Commit();
  return output;
}

std::string BatchPage(const std::string& batch_csv, const std::string& batch_json) {
  report::FolderContents contents;
  contents.folder_name = "batch";
  contents.files["batch.csv"] = batch_csv;
  contents.files["batch.json"] = batch_json;
  return report::ReportHtml(contents);
}

}  // namespace crashlab::pipeline
