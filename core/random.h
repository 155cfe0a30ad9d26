// Seeded random streams. There is no global generator: each consumer derives its
// own stream from (seed, stream id), so adding draws to one stream leaves every
// other stream unchanged. The generator and the normal transform are written
// here rather than taken from <random> so that the bytes are the same with every
// standard library.
#pragma once

#include <cmath>
#include <cstdint>

namespace crashlab::core {

// Stream ids, one per consumer. Never renumber: outputs depend on them.
enum class RandomStream : std::uint64_t {
  kSensorNoise = 1,
  kRenderNoise = 2,
  kMonteCarlo = 3,
  kHomeworkVariant = 4,  // homework make: a student's variant
  kSweep = 5,            // crashlab sweep: a draw's values (index: the draw)
};

class Rng {
 public:
  // `index` separates sub-streams of one consumer (e.g. vehicle i, sensor j).
  Rng(std::uint64_t seed, RandomStream stream, std::uint64_t index = 0);

  std::uint64_t NextU64();
  // Uniform in [0, 1).
  double Uniform();
  // Standard normal (Box–Muller, both values used).
  double Normal();

 private:
  std::uint64_t state_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace crashlab::core
