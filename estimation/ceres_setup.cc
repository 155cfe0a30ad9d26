#include "estimation/ceres_setup.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/error.h"

namespace crashlab::estimation::internal {

ceres::Solver::Options SolverOptions(int max_iterations, const SolverTolerances& tolerances) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = tolerances.function;
  so.gradient_tolerance = tolerances.gradient;
  so.parameter_tolerance = tolerances.parameter;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  return so;
}

ceres::Covariance::Options CovarianceOptions(bool pseudo_inverse) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = 1;
  if (pseudo_inverse) co.null_space_rank = -1;
  return co;
}

CovarianceOutcome ComputeCovariance(
    const std::vector<std::pair<const double*, const double*>>& blocks, ceres::Problem* problem,
    ceres::Covariance* covariance) {
  std::vector<ceres::ResidualBlockId> residual_blocks;
  problem->GetResidualBlocks(&residual_blocks);
  for (const ceres::ResidualBlockId id : residual_blocks) {
    std::vector<double*> in_order;  // as the residual block was added
    problem->GetParameterBlocksForResidualBlock(id, &in_order);
    CRASHLAB_CHECK(std::is_sorted(in_order.begin(), in_order.end(), std::less<double*>()),
                   "the covariance's parameter blocks are not at increasing addresses: Ceres "
                   "would order the Jacobian's columns by where the heap put them");
  }
  double cost = 0.0;
  ceres::CRSMatrix jacobian;
  const bool evaluated =
      problem->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &jacobian);
  const bool finite =
      std::isfinite(cost) && std::all_of(jacobian.values.begin(), jacobian.values.end(),
                                         [](double v) { return std::isfinite(v); });
  if (!evaluated || !finite) return CovarianceOutcome::kNoFiniteJacobian;
  return covariance->Compute(blocks, problem) ? CovarianceOutcome::kComputed
                                              : CovarianceOutcome::kFailed;
}

MemoizedCostFunction::MemoizedCostFunction(ceres::CostFunction* inner) : inner_(inner) {
  set_num_residuals(inner_->num_residuals());
  *mutable_parameter_block_sizes() = inner_->parameter_block_sizes();
}

bool MemoizedCostFunction::Evaluate(double const* const* parameters, double* residuals,
                                    double** jacobians) const {
  const std::vector<int>& sizes = parameter_block_sizes();
  std::vector<double> values;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    values.insert(values.end(), parameters[b], parameters[b] + sizes[b]);
  }
  const bool all_jacobians =
      jacobians != nullptr &&
      std::all_of(jacobians, jacobians + sizes.size(), [](double* j) { return j != nullptr; });
  if (!memo_ || memo_->parameters != values) {
    // Only evaluations with every Jacobian are remembered (a plain residual
    // evaluation at other values must not evict the one to be repeated).
    if (!all_jacobians) return inner_->Evaluate(parameters, residuals, jacobians);
    Memo memo;
    memo.parameters = std::move(values);
    memo.residuals.resize(static_cast<std::size_t>(num_residuals()));
    std::vector<double*> blocks;
    for (int size : sizes) {
      memo.jacobians.emplace_back(static_cast<std::size_t>(num_residuals() * size));
      blocks.push_back(memo.jacobians.back().data());
    }
    memo.ok = inner_->Evaluate(parameters, memo.residuals.data(), blocks.data());
    memo_ = std::move(memo);
  }
  if (!memo_->ok) return false;
  if (residuals != nullptr) std::copy(memo_->residuals.begin(), memo_->residuals.end(), residuals);
  if (jacobians != nullptr) {
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      if (jacobians[b] != nullptr) {
        std::copy(memo_->jacobians[b].begin(), memo_->jacobians[b].end(), jacobians[b]);
      }
    }
  }
  return true;
}

}  // namespace crashlab::estimation::internal
