// crashlab momentum: a textbook momentum problem solved, as JSON.
#pragma once

#include <string>

#include "estimation/momentum.h"

namespace crashlab::pipeline {

struct MomentumOutput {
  estimation::MomentumSolution solution;
  std::string json;  // estimation::MomentumSolutionJson
};

// Loads and solves the problem at `problem_path`; with `out_path` also writes
// the JSON there (never over anything but a regular file). Throws
// core::InputError for bad input, before anything is written.
MomentumOutput Momentum(const std::string& problem_path, const std::string& out_path);

}  // namespace crashlab::pipeline
