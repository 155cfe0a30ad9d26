#include "pipeline/momentum.h"

#include "core/output_dir.h"

namespace crashlab::pipeline {

MomentumOutput Momentum(const std::string& problem_path, const std::string& out_path) {
  if (!out_path.empty()) core::CheckOutputFile(out_path);
  const estimation::MomentumProblem problem = estimation::LoadMomentumProblem(problem_path);
  MomentumOutput output{estimation::SolveMomentum(problem), {}};
  output.json = estimation::MomentumSolutionJson(output.solution);
  if (!out_path.empty()) core::WriteOutputFile(out_path, output.json);
  return output;
}

}  // namespace crashlab::pipeline
