#include "linalg/eigen.h"

#include <chrono>
#include <cmath>

#include "core/errors.h"

namespace bonnet {

EigenPair smallest_eigenpair(const Eigen::SparseMatrix<double>& E, const Eigen::VectorXd& m,
                             Eigen::VectorXd start, SparseCholesky& chol, bool& analyzed,
                             const InverseIteration& o, const std::string& what) {
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  const double scale = std::max(1.0, E.diagonal().cwiseAbs().mean() / m.mean());
  // The shift only has to make the factorization exist; where rounding leaves E slightly
  // indefinite (e.g. meshes with tiny faces) it grows, which moves no eigenvector.
  for (double relative = 1e-10;; relative *= 100) {
    Eigen::SparseMatrix<double> K = E;
    const double shift = relative * E.diagonal().cwiseAbs().mean() / m.mean();
    for (int k = 0; k < K.rows(); ++k) K.coeffRef(k, k) += shift * m[k];
    try {
      if (!analyzed) {
        chol.compute(K);
        analyzed = true;
      } else {
        chol.factorize(K);
      }
      break;
    } catch (const SolverError&) {
      if (relative >= 1e-6) throw;
    }
  }
  EigenPair s;
  s.factorization_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  t0 = Clock::now();
  s.vector = std::move(start);
  s.residual = INFINITY;
  for (int it = 1; it <= o.max_iterations; ++it) {
    s.vector = chol.solve(m.cwiseProduct(s.vector));
    s.vector /= std::sqrt(s.vector.dot(m.cwiseProduct(s.vector)));
    const Eigen::VectorXd Ev = E * s.vector;
    s.value = s.vector.dot(Ev);
    const Eigen::VectorXd Mv = m.cwiseProduct(s.vector);
    s.residual = (Ev - s.value * Mv).norm() / Mv.norm() / scale;
    s.iterations = it;
    if (s.residual <= o.tolerance) break;
  }
  s.solve_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!(s.residual <= o.accept))
    throw SolverError(what + ": eigen solve did not converge in " +
                      std::to_string(o.max_iterations) + " iterations (relative residual " +
                      std::to_string(s.residual) + ")");
  return s;
}

}  // namespace bonnet
