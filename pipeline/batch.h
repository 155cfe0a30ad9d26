// crashlab batch: many clips reconstructed (track + fit, as `crashlab
// reconstruct` does) or many scenarios simulated, each input into its own
// sub-folder of the output folder, and one table of them all (batch.csv,
// docs/formats.md) with its page (report.html).
//
// Inputs run side by side on a thread pool (core/parallel.h), each a pure
// function of its files and options: the bytes written are the same for any
// --jobs and on every run (docs/cluster.md, "Determinism"). A failed input (bad
// footage, a fit that cannot run) never stops the batch: its row says why (exit status and
// message), and its sub-folder is not written. A finished input's sub-folder is committed whole,
// with batch_input.json (its row and the fingerprint of its options): a batch run again into the
// same folder reuses it instead of running it again, so an interrupted batch resumes where it
// stopped. --shard K/N runs every N-th input (pipeline/shard.h); `crashlab merge` joins the shard
// folders.
#pragma once

#include <string>
#include <vector>

#include "pipeline/progress.h"
#include "pipeline/shard.h"
#include "pipeline/track.h"

namespace crashlab::pipeline {

struct BatchOptions {
  // A folder (every clip in it: video files, .trz bundles, and sub-folders
  // holding a rendered footage.mp4; or, with `simulate`, every .yaml
  // scenario) or a CSV list, one input per row (docs/formats.md#batch-list).
  std::string input;
  std::string out;        // output folder: batch.csv, batch.json, report.html, a sub-folder each
  bool simulate = false;  // a folder's .yaml scenarios simulated instead of its clips tracked
  // Every clip's defaults (a list's row may give its own): the vehicles
  // file (without it, a rendered clip's scenario.resolved.yaml), the camera
  // (without it, a rendered clip's camera.yaml), Tracker's length unit for
  // a .trz without one, the tracking mode.
  std::string vehicles, camera, trk_unit;
  std::string mode = "auto";
  // Simulation in the loop where it can run (a whole scenario as the
  // vehicles, an impact in the tracks), as `crashlab reconstruct` does.
  bool simulation_fit = true;
  // Threads in all: inputs run side by side, an input's simulation fit on
  // those left over and on those that no input is left for (the last
  // inputs' on the cores the others have finished with); 0: one per core.
  int jobs = 0;
  Shard shard;        // the part of the inputs this run does
  bool redo = false;  // run every input again, finished or not

  // Throws core::InputError naming the flag.
  void Check() const;
};

// One input of a batch, as listed (BatchInputs).
struct BatchInput {
  std::string id;      // its sub-folder of --out, unique in the batch
  std::string listed;  // where it comes from: "DIR/a.mp4", "list.csv:3"
  bool simulate = false;
  std::string scenario;  // simulate: the scenario file
  TrackOptions track;    // reconstruct: the clip and how to track it (out unset)
  bool simulation_fit = true;
};

// The columns of batch.csv, in order (docs/formats.md#batchcsv).
const std::vector<std::string>& BatchColumns();

// One row of batch.csv: a field per BatchColumns() entry.
using BatchRow = std::vector<std::string>;

struct BatchOutput {
  std::vector<BatchInput> inputs;  // every input of the batch, in its order
  std::vector<std::size_t> here;   // those of this shard (indices into inputs)
  std::vector<BatchRow> rows;      // one per `here` entry, in order
  int ran = 0, reused = 0, failed = 0;
  std::string run;  // the run's fingerprint
};

// The inputs `options.input` lists, in order (a folder's by name). Throws
// core::InputError naming the file, line and column for a list that cannot
// be read (an unknown column, no clip, a value of the wrong kind, two inputs
// with one id), and naming the folder for one that holds no input. A listed
// file that is missing or unreadable is not an error here: its row fails.
std::vector<BatchInput> BatchInputs(const BatchOptions& options);

// Runs this shard's inputs (progress: "batch", inputs finished of this
// shard's), then commits batch.csv, batch.json and report.html. Throws
// core::InputError only for bad options or a bad list, before anything is
// written.
BatchOutput Batch(const BatchOptions& options, const Progress& progress);

// batch.csv's text: the header and `rows`, through core/csv.h (the formula
// guard on).
std::string BatchCsv(const std::vector<BatchRow>& rows);

// batch.json's text (docs/formats.md#batchjson): the run's fingerprint, its
// kind, the shard, every input's id and this shard's rows, from which
// `crashlab merge` rebuilds what one machine writes.
struct BatchManifest {
  std::string run;    // the run's fingerprint (BatchOutput::run)
  std::string kind;   // "reconstruct", "simulate" or "mixed"
  std::string input;  // the folder or list, as given
  Shard shard;
  std::vector<std::string> ids;  // every input's id, in order
};
std::string BatchJson(const BatchManifest& manifest, const std::vector<BatchRow>& rows);

// The page of a batch folder: batch.csv and batch.json, through report/
// (titled by the batch's input, not by the folder, so that a merge of shards
// writes the same page).
std::string BatchPage(const std::string& batch_csv, const std::string& batch_json);

}  // namespace crashlab::pipeline
