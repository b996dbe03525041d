#pragma once
// Sparse symmetric positive-definite solves through CHOLMOD (supernodal, BLAS-backed).
// The symbolic analysis can be reused for matrices with the same pattern.
#include <memory>
#include <string>

#include <Eigen/Sparse>

namespace bonnet {

class SparseCholesky {
 public:
  /// `what` names the system in error messages ("sphere map Laplacian").
  explicit SparseCholesky(std::string what);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// Symbolic analysis + numeric factorization. Throws SolverError if A is not SPD.
  void compute(const Eigen::SparseMatrix<double>& A);
  /// Numeric factorization only, reusing the last analysis (same sparsity pattern).
  void factorize(const Eigen::SparseMatrix<double>& A);
  /// Solves A X = B; throws SolverError on non-finite results.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

 private:
  struct Impl;
  std::string what_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bonnet
