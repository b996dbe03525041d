#include "linalg/cholesky.h"

#include <Eigen/CholmodSupport>

#include "core/errors.h"
#include "linalg/blas_threads.h"

namespace bonnet {

template <class Scalar>
struct BasicSparseCholesky<Scalar>::Impl {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<Scalar>, Eigen::Lower> llt;
  bool analyzed = false;
};

template <class Scalar>
BasicSparseCholesky<Scalar>::BasicSparseCholesky(std::string what, Ordering ordering)
    : what_(std::move(what)), impl_(new Impl) {
  // Failures become SolverError with our one-line message; CHOLMOD's own warnings would add
  // a second stderr line.
  impl_->llt.cholmod().print = 0;
  if (ordering == Ordering::kMetis) {
    impl_->llt.cholmod().nmethods = 1;
    impl_->llt.cholmod().method[0].ordering = CHOLMOD_METIS;
  }
}
template <class Scalar>
BasicSparseCholesky<Scalar>::~BasicSparseCholesky() = default;

template <class Scalar>
void BasicSparseCholesky<Scalar>::compute(const Matrix& A) {
  const SerialOpenMP serial;
  impl_->llt.analyzePattern(A);
  impl_->analyzed = true;
  factorize(A);
}

template <class Scalar>
void BasicSparseCholesky<Scalar>::factorize(const Matrix& A) {
  if (!impl_->analyzed) {
    compute(A);
    return;
  }
  const SerialOpenMP serial;
  impl_->llt.factorize(A);
  if (impl_->llt.info() != Eigen::Success)
    throw SolverError(what_ + ": Cholesky factorization failed (matrix not positive definite)");
}

template <class Scalar>
typename BasicSparseCholesky<Scalar>::Dense BasicSparseCholesky<Scalar>::solve(
    const Dense& B) const {
  const SerialOpenMP serial;
  Dense X = impl_->llt.solve(B);
  if (impl_->llt.info() != Eigen::Success || !X.allFinite())
    throw SolverError(what_ + ": solve failed or produced non-finite values");
  return X;
}

template class BasicSparseCholesky<double>;
template class BasicSparseCholesky<std::complex<double>>;

}  // namespace bonnet
