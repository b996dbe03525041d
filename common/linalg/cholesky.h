#pragma once
// Sparse symmetric (Hermitian) positive-definite solves through CHOLMOD (supernodal,
// BLAS-backed). The symbolic analysis is reused for matrices with the same pattern.
#include <complex>
#include <memory>
#include <string>

#include <Eigen/Sparse>

namespace bonnet {

/// Fill-reducing ordering. kDefault is CHOLMOD's own choice (AMD, METIS where AMD fills in
/// badly); kMetis is nested dissection always, the better one for the quaternion systems of
/// the spin flow (a fifth less fill than AMD at 10k vertices, docs/notes.md).
enum class Ordering { kDefault, kMetis };

template <class Scalar>
class BasicSparseCholesky {
 public:
  using Matrix = Eigen::SparseMatrix<Scalar>;
  using Dense = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// `what` names the system in error messages ("sphere map Laplacian").
  explicit BasicSparseCholesky(std::string what, Ordering ordering = Ordering::kDefault);
  ~BasicSparseCholesky();
  BasicSparseCholesky(const BasicSparseCholesky&) = delete;
  BasicSparseCholesky& operator=(const BasicSparseCholesky&) = delete;

  /// Symbolic analysis + numeric factorization. Throws SolverError if A is not SPD.
  void compute(const Matrix& A);
  /// Numeric factorization only, reusing the last analysis (same sparsity pattern); analyses
  /// first when there is none.
  void factorize(const Matrix& A);
  /// Solves A X = B; throws SolverError on non-finite results.
  Dense solve(const Dense& B) const;

 private:
  struct Impl;
  std::string what_;
  std::unique_ptr<Impl> impl_;
};

using SparseCholesky = BasicSparseCholesky<double>;
using ComplexCholesky = BasicSparseCholesky<std::complex<double>>;

}  // namespace bonnet
