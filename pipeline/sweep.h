// crashlab sweep SCENARIO --vary FIELD=LOW:HIGH ... --draws N: a Monte Carlo
// over a scenario's inputs. Each draw sets every varied field of the
// scenario (every default filled in, as scenario.resolved.yaml has it) to a
// value drawn for that draw alone (seeded by --seed and the draw's number,
// core/random.h's sweep stream), simulates it, and is one row of sweep.csv
// (docs/formats.md#sweepcsv): the values drawn and the collision's outcome.
// The page (report.html) has the outcome's histograms and the Δv against
// each varied input.
//
// Draws run side by side (core/parallel.h): the bytes are the same for any
// --jobs. --shard K/N runs every N-th draw; `crashlab merge` joins the
// shard folders into the one-machine bytes. A draw the simulator cannot run
// (values that diverge together) is a failed row; the sweep goes on.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/progress.h"
#include "pipeline/shard.h"

namespace crashlab::pipeline {

// One --vary: FIELD=LOW:HIGH (uniform; integers where the field is one and
// both ends are) or FIELD=A,B,C (one of the values, each as likely).
struct SweepVary {
  std::string field;  // a dotted path: collision.restitution, vehicles.red.start.speed_mps
  bool range = true;
  double low = 0.0, high = 0.0;      // a range
  std::vector<std::string> choices;  // or the values to choose from
  std::string text;                  // as given, for the messages
};

// "FIELD=LOW:HIGH" or "FIELD=A,B,..."; throws core::InputError naming --vary.
SweepVary ParseVary(const std::string& text);

struct SweepOptions {
  std::string scenario;         // the scenario file
  std::vector<SweepVary> vary;  // at least one
  int draws = 100;              // 1..100000
  std::uint64_t seed = 1;       // the draws' values come from (seed, draw)
  std::string out;              // sweep.csv, sweep.json, report.html
  int jobs = 0;                 // draws side by side; 0: one per core
  Shard shard;
  // Throws core::InputError naming the flag.
  void Check() const;
};

struct SweepOutput {
  std::vector<std::string> columns;            // of sweep.csv
  std::vector<std::vector<std::string>> rows;  // this shard's, in draw order
  int draws_here = 0, failed = 0, collided = 0;
  std::string run;  // the run's fingerprint
};

// Loads the scenario, checks every --vary (an unknown field, or an end of
// its range the scenario's checks refuse, throws core::InputError naming
// --vary before anything runs), runs this shard's draws and commits
// sweep.csv, sweep.json and report.html.
SweepOutput Sweep(const SweepOptions& options, const Progress& progress);

// sweep.csv's text: the header and the rows, through core/csv.h.
std::string SweepCsv(const std::vector<std::string>& columns,
                     const std::vector<std::vector<std::string>>& rows);

// The page of a sweep folder (sweep.csv and sweep.json), through report/.
std::string SweepPage(const std::string& sweep_csv, const std::string& sweep_json);

}  // namespace crashlab::pipeline
