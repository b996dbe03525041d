#include "linalg/cholesky.h"

#include <Eigen/CholmodSupport>

#include "core/errors.h"

namespace bonnet {

struct SparseCholesky::Impl {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
  bool analyzed = false;
};

SparseCholesky::SparseCholesky(std::string what) : what_(std::move(what)), impl_(new Impl) {
  // Failures become SolverError with our one-line message; CHOLMOD's own warnings would add
  // a second stderr line.
  impl_->llt.cholmod().print = 0;
}
SparseCholesky::~SparseCholesky() = default;

void SparseCholesky::compute(const Eigen::SparseMatrix<double>& A) {
  impl_->llt.analyzePattern(A);
  impl_->analyzed = true;
  factorize(A);
}

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  if (!impl_->analyzed) {
    compute(A);
    return;
  }
  impl_->llt.factorize(A);
  if (impl_->llt.info() != Eigen::Success)
    throw SolverError(what_ + ": Cholesky factorization failed (matrix not positive definite)");
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& B) const {
  Eigen::MatrixXd X = impl_->llt.solve(B);
  if (impl_->llt.info() != Eigen::Success || !X.allFinite())
    throw SolverError(what_ + ": solve failed or produced non-finite values");
  return X;
}

}  // namespace bonnet
