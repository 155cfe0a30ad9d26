// crashlab momentum: a textbook momentum problem solved, in words and as
// JSON, and a student's answer graded against it.
#pragma once

#include <optional>
#include <string>

#include "estimation/momentum.h"
#include "estimation/momentum_answer.h"

namespace crashlab::pipeline {

struct MomentumOptions {
  std::string problem;  // problem file (docs/momentum.md)
  std::string out;      // also write the JSON here; empty: not
  std::string answer;   // a student's answer to grade; empty: none
  estimation::MomentumAnswerOptions tolerance;
  // Throws core::InputError naming the flag.
  void Check() const;
};

struct MomentumOutput {
  estimation::MomentumSolution solution;
  std::string json;                                // estimation::MomentumSolutionJson
  std::string words;                               // estimation::MomentumAnswerText
  std::optional<estimation::MomentumGrade> grade;  // with an answer
};

// Loads and solves the problem; grades the answer; with `out` also writes
// the JSON there (never over anything but a regular file). Throws
// core::InputError for bad input, before anything is written.
MomentumOutput Momentum(const MomentumOptions& options);

}  // namespace crashlab::pipeline
