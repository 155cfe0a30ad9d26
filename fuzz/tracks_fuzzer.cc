// libFuzzer: tracks CSV (core::ParseTracksCsv).
#include "estimation/reconstruction.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crashlab;
  fuzz::ExpectOnlyInputErrors([&] { core::ParseTracksCsv(fuzz::Text(data, size), "fuzz.csv"); });
  return 0;
}
