// Shards: the same batch or sweep split deterministically over N machines
// (--shard K/N), each running the K-th part; `crashlab merge` joins their
// output folders into the bytes one machine writes (pipeline/merge.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace crashlab::pipeline {

struct Shard {
  int index = 1;  // K, 1-based
  int count = 1;  // N; 1: the whole work on one machine

  // Input i (0-based, in the work's own order) belongs to shard (i mod N) + 1:
  // every shard gets every N-th input, so long and short inputs mix.
  bool Holds(std::size_t i) const {
    return static_cast<int>(i % static_cast<std::size_t>(count)) + 1 == index;
  }
  std::string Text() const { return std::to_string(index) + "/" + std::to_string(count); }
  // Throws core::InputError naming `flag` unless 1 <= index <= count <= 100000.
  void Check(const std::string& flag = "--shard") const;
};

// "K/N" (3/4); throws core::InputError naming `flag` for anything else, and
// for K outside 1..N ("3/2").
Shard ParseShard(std::string_view text, const std::string& flag = "--shard");

// A 64-bit FNV-1a hash of `text` as 16 hex digits: the fingerprint of a run
// (its inputs and options) that a finished input and a shard folder carry,
// so that a resumed batch reuses only work of the same options and a merge
// refuses shards of different runs. Not cryptographic: it tells runs apart,
// it does not guard against forgery.
std::string Fingerprint(std::string_view text);

}  // namespace crashlab::pipeline
