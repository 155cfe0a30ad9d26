// libFuzzer: Tracker projects (.trk XML; video::ParseTrk), with and without a
// length unit from the caller.
#include "fuzz/fuzz_util.h"
#include "video/trk.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crashlab;
  const std::string text = fuzz::Text(data, size);
  fuzz::ExpectOnlyInputErrors([&] { video::ParseTrk(text, "fuzz.trk"); });
  video::TrkOptions cm;
  cm.length_unit = "cm";
  fuzz::ExpectOnlyInputErrors([&] { video::ParseTrk(text, "fuzz.trk", cm); });
  return 0;
}
