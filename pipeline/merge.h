// crashlab merge DIR... --out DIR: the shard folders of one batch or sweep
// (--shard K/N on each machine) joined into exactly the bytes one machine
// writes: a batch's every input's sub-folder, batch.csv, batch.json and
// report.html; a sweep's sweep.csv, sweep.json and report.html.
#pragma once

#include <string>
#include <vector>

namespace crashlab::pipeline {

struct MergeOptions {
  std::vector<std::string> folders;  // the shard folders, in any order
  std::string out;                   // the merged folder; not one of `folders`
  // Throws core::InputError naming the flag: no folder, no --out.
  void Check() const;
};

struct MergeOutput {
  std::string kind;  // the batch's (batch.json "kind": reconstruct, simulate, mixed) or "sweep"
  int shards = 0, inputs = 0, ok = 0, failed = 0;
  int files = 0;  // copied from the shards' sub-folders
};

// Reads every folder's batch.json, checks that they are the N shards of one
// run (the same fingerprint and N, each K once, each holding the rows and
// the finished sub-folders its shard should), then stages and commits the
// whole. Throws core::InputError naming the folder (or --out) otherwise,
// before anything is written: a folder that is no shard of a batch, a
// shard of another run, two folders of one shard, a shard missing.
MergeOutput Merge(const MergeOptions& options);

}  // namespace crashlab::pipeline
