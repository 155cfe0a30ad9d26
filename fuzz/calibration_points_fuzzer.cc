// libFuzzer: calibration points and floor tags CSV (video/calibration.h).
#include "fuzz/fuzz_util.h"
#include "video/calibration.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crashlab;
  const std::string text = fuzz::Text(data, size);
  fuzz::ExpectOnlyInputErrors([&] { video::ParseFloorPoints(text, "fuzz.csv"); });
  fuzz::ExpectOnlyInputErrors([&] { video::ParseFloorTags(text, "fuzz.csv"); });
  return 0;
}
