#include "linalg/eigen.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <arpack.hpp>

#include "core/errors.h"

namespace bonnet {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Factors K = E + ε diag(m) and returns ε. The shift only has to make the factorization
// exist; where rounding leaves E slightly indefinite (e.g. meshes with tiny faces) it grows,
// which moves no eigenvector.
double factor_shifted(const ComplexSparse& E, const Eigen::VectorXd& m, ComplexCholesky& chol) {
  const double mean_diagonal = E.diagonal().real().cwiseAbs().mean();
  for (double relative = 1e-10;; relative *= 100) {
    ComplexSparse K = E;
    const double shift = relative * mean_diagonal / m.mean();
    for (int k = 0; k < K.rows(); ++k) K.coeffRef(k, k) += shift * m[k];
    try {
      chol.factorize(K);
      return shift;
    } catch (const SolverError&) {
      if (relative >= 1e-6) throw;
    }
  }
}

// ARPACK's symmetric driver in shift-invert mode (mode 3, B = M) on the real form of the
// pencil, OP = P K⁻¹ M P through the complex factor, P the M-orthogonal projector off the
// (M-orthonormal, real-form) `deflate` vectors. Returns the eigenvalue of E nearest the shift
// outside them and its vector (real form); adds the solves to `solves`.
std::pair<double, Eigen::VectorXd> arpack_nearest(const Eigen::VectorXd& mr, Eigen::VectorXd start,
                                                  double shift, const ComplexCholesky& chol,
                                                  const std::vector<Eigen::VectorXd>& deflate,
                                                  int max_restarts, double tolerance, int& solves,
                                                  const std::string& what) {
  const a_int n = static_cast<a_int>(mr.size());
  const a_int nev = 1, ncv = std::min<a_int>(n - 1, 20);
  auto project = [&](Eigen::VectorXd& x) {
    for (const Eigen::VectorXd& u : deflate) x -= u.dot(mr.cwiseProduct(x)) * u;
  };
  project(start);
  std::vector<double> v(static_cast<size_t>(n) * ncv), workd(3 * n), workl(ncv * (ncv + 8));
  a_int iparam[11] = {1, 0, max_restarts, 1, 0, 0, 3, 0, 0, 0, 0}, ipntr[11] = {};
  a_int ido = 0, info = 1;  // info 1: start from `start`
  for (;;) {
    arpack::saupd(ido, arpack::bmat::generalized, n, arpack::which::largest_magnitude, nev,
                  tolerance, start.data(), ncv, v.data(), n, iparam, ipntr, workd.data(),
                  workl.data(), static_cast<a_int>(workl.size()), info);
    Eigen::Map<Eigen::VectorXd> x(workd.data() + ipntr[0] - 1, n),
        y(workd.data() + ipntr[1] - 1, n);
    if (ido == -1 || ido == 1) {
      Eigen::VectorXd px = x;
      project(px);
      const Eigen::VectorXd b = mr.cwiseProduct(px);
      Eigen::VectorXd sol = to_real(chol.solve(to_complex(b)));
      ++solves;
      project(sol);
      y = sol;
    } else if (ido == 2) {
      y = mr.cwiseProduct(x);
    } else {
      break;
    }
  }
  if (info < 0 || iparam[4] < 1)
    throw SolverError(what + ": ARPACK failed (info " + std::to_string(info) + ", " +
                      std::to_string(iparam[4]) + " converged)");
  std::vector<a_int> select(ncv);
  double d = 0;
  Eigen::VectorXd z(n);
  a_int einfo = 0;
  // K = E + εM = E − σM with σ = −ε, so seupd maps the Ritz value back to E's eigenvalue.
  arpack::seupd(1, arpack::howmny::ritz_vectors, select.data(), &d, z.data(), n, -shift,
                arpack::bmat::generalized, n, arpack::which::largest_magnitude, nev, tolerance,
                start.data(), ncv, v.data(), n, iparam, ipntr, workd.data(), workl.data(),
                static_cast<a_int>(workl.size()), einfo);
  if (einfo != 0)
    throw SolverError(what + ": ARPACK eigenvectors failed (" + std::to_string(einfo) + ")");
  return {d, z};
}

// λ₁ and its vector by ARPACK; then λ₂ by a second run off the quaternionic line of λ₁'s
// vector (φ, φi, φj, φk: every eigenvalue is 4-fold in the real form, and Lanczos alone
// returns rounding's copies of λ₁ in place of λ₂).
Eigen::VectorXcd arpack_smallest(const Eigen::VectorXd& m, const Eigen::VectorXcd& start,
                                 double shift, const ComplexCholesky& chol,
                                 const EigenSolveOptions& o, EigenPair& s,
                                 const std::string& what) {
  Eigen::VectorXd mr(2 * m.size());
  for (Eigen::Index i = 0; i < mr.size(); ++i) mr[i] = m[i / 2];
  int solves = 0;
  Eigen::VectorXd phi = arpack_nearest(mr, to_real(start), shift, chol, {}, o.max_iterations,
                                       o.tolerance, solves, what)
                            .second;
  phi /= std::sqrt(phi.dot(mr.cwiseProduct(phi)));
  std::vector<Eigen::VectorXd> line{phi};
  for (const Quaternion& unit :
       {Quaternion(0, 1, 0, 0), Quaternion(0, 0, 1, 0), Quaternion(0, 0, 0, 1)}) {
    Eigen::VectorXd u(phi.size());
    for (Eigen::Index i = 0; i < phi.size() / 4; ++i)
      u.segment<4>(4 * i) = (Quaternion::from_vector(phi.segment<4>(4 * i)) * unit).vector();
    line.push_back(u);
  }
  Eigen::VectorXd other = Eigen::VectorXd::Ones(phi.size());
  s.second_value =
      arpack_nearest(mr, other, shift, chol, line, o.max_iterations, o.tolerance, solves, what)
          .first;
  s.iterations = solves;
  return to_complex(phi);
}

}  // namespace

EigenPair smallest_eigenpair(const ComplexSparse& E, const Eigen::VectorXd& m,
                             Eigen::VectorXcd start, ComplexCholesky& chol,
                             const EigenSolveOptions& o, const std::string& what) {
  auto t0 = Clock::now();
  const double scale = std::max(1.0, E.diagonal().real().cwiseAbs().mean() / m.mean());
  const double shift = factor_shifted(E, m, chol);
  EigenPair s;
  s.factorization_seconds = seconds_since(t0);
  t0 = Clock::now();
  // Inverse iteration; after ARPACK it only polishes (usually one solve).
  auto polish = [&](Eigen::VectorXcd v) {
    s.vector = std::move(v);
    s.residual = INFINITY;
    for (int it = 1; it <= o.max_iterations; ++it) {
      s.vector = chol.solve(m.cwiseProduct(s.vector));
      s.vector /= std::sqrt(s.vector.dot(m.cwiseProduct(s.vector)).real());
      const Eigen::VectorXcd Ev = E * s.vector;
      s.value = s.vector.dot(Ev).real();  // vᴴ E v, real for Hermitian E
      const Eigen::VectorXcd Mv = m.cwiseProduct(s.vector);
      s.residual = (Ev - s.value * Mv).norm() / Mv.norm() / scale;
      ++s.iterations;
      if (s.residual <= o.tolerance) break;
    }
  };
  auto lanczos = [&](const Eigen::VectorXcd& v, const EigenSolveOptions& lo) {
    const int before = s.iterations;
    Eigen::VectorXcd phi = arpack_smallest(m, v, shift, chol, lo, s, what);
    s.iterations += before;
    return phi;
  };
  polish(o.solver == Eigensolver::kArpack ? lanczos(start, o) : std::move(start));
  // Where λ₂ is close to λ₁ inverse iteration crawls; Lanczos from where it got to does not
  // (the vertex operator on folded surfaces at a few hundred vertices). The rescue gets at
  // least kFallbackRestarts restarts, whatever cap starved the inverse iteration.
  if (!(s.residual <= o.accept) && o.solver == Eigensolver::kInverseIteration) {
    constexpr int kFallbackRestarts = 30;
    EigenSolveOptions fallback = o;
    fallback.max_iterations = std::max(o.max_iterations, kFallbackRestarts);
    polish(lanczos(s.vector, fallback));
    s.fell_back_to_arpack = true;
  }
  s.solve_seconds = seconds_since(t0);
  if (!(s.residual <= o.accept))
    throw SolverError(what + ": eigen solve did not converge in " + std::to_string(s.iterations) +
                      " solves (relative residual " + std::to_string(s.residual) + ")");
  return s;
}

}  // namespace bonnet
