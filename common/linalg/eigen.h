#pragma once
// Smallest eigenpair of a sparse Hermitian positive semi-definite pencil E φ = λ diag(m) φ by
// inverse iteration through one CHOLMOD factorization of E + ε·diag(m) (ε tiny: E may be
// singular, e.g. when its kernel is the identity transformation). The pencils are the
// quaternion systems of the spin flow and the area calibration in their complex form
// (linalg/quaternion_matrix.h).
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "linalg/cholesky.h"
#include "linalg/quaternion_matrix.h"

namespace bonnet {

/// kInverseIteration: repeated solves with the factor (converges as λ₁/λ₂ per solve).
/// kArpack: ARPACK-NG's implicitly restarted Lanczos in shift-invert mode through the same
/// factor (converges much faster where λ₂ is close to λ₁, and gives λ₂), then inverse
/// iteration from its vector to the same tolerance.
enum class Eigensolver { kInverseIteration, kArpack };

struct EigenSolveOptions {
  Eigensolver solver = Eigensolver::kInverseIteration;
  int max_iterations = 50;   ///< solves through the factor (ARPACK: its restarts)
  double tolerance = 1e-10;  ///< relative residual that ends the iteration
  double accept = 1e-6;      ///< relative residual above which it counts as not converged
};

struct EigenPair {
  Eigen::VectorXcd vector;  ///< normalized to vᴴ diag(m) v = 1
  double value = 0;
  double residual = 0;  ///< ‖E v − λ M v‖ / ‖M v‖, relative to max(1, mean diag(E) / mean m)
  int iterations = 0;         ///< solves through the factor
  double second_value = NAN;  ///< λ₂, the next distinct eigenvalue (ARPACK only, else NaN)
  bool fell_back_to_arpack = false;  ///< inverse iteration stalled above `accept`: ARPACK took over
  double factorization_seconds = 0, solve_seconds = 0;
};

/// `chol` may carry the symbolic analysis of an earlier matrix with the same pattern; it is
/// analysed on first use. Inverse iteration that ends above `accept` is continued by ARPACK;
/// throws SolverError naming `what` when the residual stays above `accept` after that.
EigenPair smallest_eigenpair(const ComplexSparse& E, const Eigen::VectorXd& m,
                             Eigen::VectorXcd start, ComplexCholesky& chol,
                             const EigenSolveOptions& options, const std::string& what);

}  // namespace bonnet
