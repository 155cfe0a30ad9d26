#include "pipeline/momentum.h"

#include "core/error.h"
#include "core/output_dir.h"

namespace crashlab::pipeline {

void MomentumOptions::Check() const {
  if (problem.empty()) throw core::InputError("", 0, "problem", "give a problem file");
  if (!out.empty()) core::CheckOutputFile(out);
  tolerance.Check();
}

MomentumOutput Momentum(const MomentumOptions& options) {
  options.Check();
  const estimation::MomentumProblem problem = estimation::LoadMomentumProblem(options.problem);
  MomentumOutput output;
  output.solution = estimation::SolveMomentum(problem);
  output.json = estimation::MomentumSolutionJson(output.solution);
  output.words = estimation::MomentumAnswerText(problem, output.solution);
  if (!options.answer.empty()) {
    output.grade = estimation::GradeMomentumAnswer(problem, output.solution, options.answer,
                                                   options.tolerance);
  }
  if (!options.out.empty()) core::WriteOutputFile(options.out, output.json);
  return output;
}

}  // namespace crashlab::pipeline
