#pragma once
// Smallest eigenpair of a sparse symmetric positive semi-definite pencil E φ = λ diag(m) φ by
// inverse iteration through one CHOLMOD factorization of E + ε·diag(m) (ε tiny: E may be
// singular, e.g. when its kernel is the identity transformation).
#include <string>

#include <Eigen/Core>
#include <Eigen/Sparse>

#include "linalg/cholesky.h"

namespace bonnet {

struct InverseIteration {
  int max_iterations = 50;
  double tolerance = 1e-10;  ///< relative residual that ends the iteration
  double accept = 1e-6;      ///< relative residual above which it counts as not converged
};

struct EigenPair {
  Eigen::VectorXd vector;  ///< normalized to vᵀ diag(m) v = 1
  double value = 0;
  double residual = 0;  ///< ‖E v − λ M v‖ / ‖M v‖, relative to max(1, mean diag(E) / mean m)
  int iterations = 0;
  double factorization_seconds = 0, solve_seconds = 0;
};

/// `chol` may carry the symbolic analysis of an earlier matrix with the same pattern
/// (`analyzed` true); it is analyzed on first use. Throws SolverError naming `what` when the
/// residual stays above `accept` after max_iterations.
EigenPair smallest_eigenpair(const Eigen::SparseMatrix<double>& E, const Eigen::VectorXd& m,
                             Eigen::VectorXd start, SparseCholesky& chol, bool& analyzed,
                             const InverseIteration& options, const std::string& what);

}  // namespace bonnet
