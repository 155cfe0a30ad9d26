// What batch.cc, batch_rows.cc and merge.cc share (pipeline/batch.h).
#pragma once

#include <string>

#include "pipeline/batch.h"
#include "pipeline/reconstruct.h"
#include "pipeline/simulate.h"

namespace crashlab::pipeline {

// The files of a batch folder itself, which no input's sub-folder may be
// named: batch.csv, batch.json, report.html.
bool IsReservedBatchName(const std::string& name);

// An input's sub-folder holds this file once it is finished: its row and
// its fingerprint, committed with its outputs.
inline constexpr const char* kBatchInputFile = "batch_input.json";

// The text that identifies the work of an input: its kind, files and
// options (not --out, --jobs or --shard), hashed into its fingerprint.
std::string CanonicalInput(const BatchInput& input);

// The rows of a finished input, of one that failed (its exit status: 2 for
// bad input, 1 for an internal error, and the message), and the empty
// start of one (the input's id, source and kind filled in).
BatchRow EmptyRow(const BatchInput& input);
BatchRow ReconstructionRow(const BatchInput& input, const ReconstructOutput& output);
BatchRow SimulationRow(const BatchInput& input, const SimulateOutput& output);
BatchRow FailedRow(const BatchInput& input, int exit_code, const std::string& message);

// batch_input.json's text, and its row back where it is of `fingerprint`
// (empty otherwise: another run's, damaged, or not there).
std::string BatchInputJson(const std::string& fingerprint, const BatchRow& row);
BatchRow ReusableRow(const std::string& folder, const std::string& fingerprint);

// The manifests' formats (batch.json, sweep.json).
inline constexpr const char* kBatchFormat = "crashlab batch 1";
inline constexpr const char* kSweepFormat = "crashlab sweep 1";

// A manifest of rows (batch.json, sweep.json: docs/formats.md): `format`,
// the run, its kind and input, the shard, every input's id, this folder's
// rows under `columns` (one of which is "status", "ok" or "failed").
std::string TableJson(const std::string& format, const BatchManifest& manifest,
                      const std::vector<std::string>& columns, const std::vector<BatchRow>& rows);

// The index of the "status" column ("ok" or "failed") in a row.
int BatchStatusColumn();

// The fingerprint of a whole batch: every input's CanonicalInput, in order
// (not the shards: every shard of a run, and the run on one machine, share it).
std::string BatchRunFingerprint(const std::vector<BatchInput>& inputs);

}  // namespace crashlab::pipeline
