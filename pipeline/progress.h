// Progress of long work (rendering, tracking, fitting), reported by the
// pipeline and shown by the command line as a bar.
#pragma once

#include <functional>
#include <string>

namespace crashlab::pipeline {

// Called with the stage's name ("render", "tracking", "simulation fit"), the
// units done and the units expected (-1: unknown). May be empty.
using Progress = std::function<void(const std::string& stage, int done, int total)>;

}  // namespace crashlab::pipeline
