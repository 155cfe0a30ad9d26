// libFuzzer: camera.yaml (OpenCV FileStorage format, read by yaml-cpp; video::ParseCamera).
#include "fuzz/fuzz_util.h"
#include "video/camera.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crashlab;
  fuzz::ExpectOnlyInputErrors([&] { video::ParseCamera(fuzz::Text(data, size), "fuzz.yaml"); });
  return 0;
}
