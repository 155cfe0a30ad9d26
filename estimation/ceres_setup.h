// Internal to estimation/ (included by its .cc files and tests, never by a
// public header: Ceres stays out of those). The one place where Ceres' solver
// and covariance are configured, and a covariance that a non-finite Jacobian
// cannot crash.
#pragma once

#include <ceres/ceres.h>

#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace crashlab::estimation::internal {

// When a solve stops (Ceres' defaults unless a caller asks for tighter ones):
// relative change of the cost, max-norm of the projected gradient, relative
// size of the step.
struct SolverTolerances {
  double function = 1e-6;
  double gradient = 1e-10;
  double parameter = 1e-8;
};

// Levenberg-Marquardt (Ceres' trust region) with a dense QR linear solver,
// at most `max_iterations` iterations, one thread, no logging.
ceres::Solver::Options SolverOptions(int max_iterations, const SolverTolerances& tolerances = {});

// Covariance by dense SVD of the Jacobian, one thread. `pseudo_inverse`:
// truncate the Jacobian's null space (the Moore-Penrose inverse) instead of
// failing on a rank-deficient Jacobian.
ceres::Covariance::Options CovarianceOptions(bool pseudo_inverse = false);

enum class CovarianceOutcome {
  kComputed,
  // The Jacobian at the parameters could not be evaluated (a cost function
  // failed; Ceres also fails one whose values are NaN or infinite), or is
  // not finite.
  kNoFiniteJacobian,
  kFailed,  // Ceres' Compute failed (a rank-deficient Jacobian)
};

// covariance->Compute(blocks, problem), but only once the Jacobian at the
// current parameters has been evaluated and found finite: Ceres does not look
// (its dense SVD of a NaN Jacobian dies on a segmentation fault). Every cost
// function of `problem` is evaluated once more than Compute alone would: wrap
// an expensive one in MemoizedCostFunction.
//
// Ceres' Covariance puts the Jacobian's columns in the order of the
// parameter blocks' addresses (it sorts the pointers), and its SVD of the
// same columns in another order differs in the last bits. So each residual
// block's parameter blocks, in the order given to AddResidualBlock, must lie
// at increasing addresses (one buffer, as estimation/sim_fit_layout.h's
// ContiguousBlocks lays them out, or one array), never in separate heap
// allocations, whose order depends on the heap's history (which thread
// allocated them, what was freed before): the same inputs would give other
// bytes with another --jobs, or on another run. Throws core::InternalError
// when they do not.
CovarianceOutcome ComputeCovariance(
    const std::vector<std::pair<const double*, const double*>>& blocks, ceres::Problem* problem,
    ceres::Covariance* covariance);

// A cost function that remembers its last evaluation with every Jacobian, so
// that an evaluation at the same parameter values (ComputeCovariance's check,
// then Ceres' own) runs the wrapped one once. Owns `inner`, whose residual
// and parameter block sizes must be final.
class MemoizedCostFunction : public ceres::CostFunction {
 public:
  explicit MemoizedCostFunction(ceres::CostFunction* inner);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  struct Memo {
    std::vector<double> parameters;
    bool ok = false;
    std::vector<double> residuals;
    std::vector<std::vector<double>> jacobians;  // per parameter block, row-major
  };
  std::unique_ptr<ceres::CostFunction> inner_;
  mutable std::optional<Memo> memo_;
};

}  // namespace crashlab::estimation::internal
