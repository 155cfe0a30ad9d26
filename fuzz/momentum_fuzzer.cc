// libFuzzer: momentum problems, parsed and solved (estimation/momentum.h).
#include "estimation/momentum.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crashlab;
  fuzz::ExpectOnlyInputErrors([&] {
    const estimation::MomentumProblem problem =
        estimation::ParseMomentumProblem(fuzz::Text(data, size), "fuzz.yaml");
    estimation::MomentumSolutionJson(estimation::SolveMomentum(problem));
  });
  return 0;
}
