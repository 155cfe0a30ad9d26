// libFuzzer: scenario files (core::ParseScenario), with the round trip that
// scenario.resolved.yaml promises checked on every scenario that parses.
#include "core/scenario.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crashlab;
  fuzz::ExpectOnlyInputErrors([&] {
    const core::Scenario scenario = core::ParseScenario(fuzz::Text(data, size), "fuzz.yaml");
    const core::Scenario again = core::ParseScenario(core::ScenarioToYaml(scenario), "resolved");
    if (!(again == scenario)) __builtin_trap();
  });
  return 0;
}
