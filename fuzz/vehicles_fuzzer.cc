// libFuzzer: vehicles files, whole scenarios or vehicles-only (core::ParseVehiclesFile).
#include "core/scenario.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crashlab;
  fuzz::ExpectOnlyInputErrors(
      [&] { core::ParseVehiclesFile(fuzz::Text(data, size), "fuzz.yaml"); });
  return 0;
}
