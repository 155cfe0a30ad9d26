// Scenarios compiled into crashlab, so that `crashlab demo` runs from any
// folder (the files themselves are in datasets/scenarios/).
#pragma once

#include <string_view>

namespace crashlab::pipeline {

// The text of datasets/scenarios/t-bone.yaml at build time.
std::string_view BundledTBoneScenario();

}  // namespace crashlab::pipeline
