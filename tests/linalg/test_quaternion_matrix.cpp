#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "../helpers.h"
#include "linalg/cholesky.h"
#include "linalg/eigen.h"
#include "linalg/quaternion_matrix.h"

using namespace bonnet;

using test::random_quaternion;

TEST_CASE("quaternion matrix: the complex form multiplies like the real left-matrix form",
          "[linalg]") {
  std::mt19937 rng(3);
  const int n = 30;
  std::vector<std::pair<int, int>> blocks;
  for (int i = 0; i + 1 < n; ++i) blocks.emplace_back(i, i + 1);
  blocks.emplace_back(0, n - 1);
  blocks.emplace_back(4, 17);
  blocks.emplace_back(17, 4);  // duplicates merge
  QuaternionMatrix Q(n, blocks);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(4 * n, 4 * n);
  auto put = [&](int i, int j, const Quaternion& q) {
    Q.add(Q.slot(i, j), q);
    R.block<4, 4>(4 * i, 4 * j) += left_matrix(q);
  };
  for (const auto& [i, j] : blocks) {
    const Quaternion q = random_quaternion(rng);
    put(i, j, q);
    put(j, i, q.conj());  // Hermitian
  }
  for (int i = 0; i < n; ++i) put(i, i, Quaternion::real(10 + i));
  CHECK_THROWS_AS(Q.slot(2, 9), std::out_of_range);
  const ComplexSparse& C = Q.complex();
  CHECK(C.rows() == 2 * n);
  CHECK(C.nonZeros() == 4 * (n + 2 * 31));  // diagonal + 31 distinct pairs, both orders
  CHECK((ComplexSparse(C.adjoint()) - C).norm() < 1e-14);
  Eigen::VectorXd x(4 * n);
  for (int i = 0; i < n; ++i) x.segment<4>(4 * i) = random_quaternion(rng).vector();
  // Products agree, and round trips through the complex pairs are exact.
  CHECK((to_real(C * to_complex(x)) - R * x).norm() < 1e-12 * (R * x).norm());
  CHECK(to_real(to_complex(x)) == x);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXcd y = to_complex(x);
    CHECK((quaternion_at(y, i).vector() - x.segment<4>(4 * i)).norm() == 0);
  }
  // Solves agree too (R is positive definite: a dominant real diagonal).
  const Eigen::VectorXd b = R * x;
  ComplexCholesky chol("test", Ordering::kMetis);
  chol.factorize(C);
  CHECK((to_real(chol.solve(to_complex(b))) - x).norm() < 1e-10 * x.norm());
  // Setting to zero keeps the pattern.
  Q.set_zero();
  CHECK(Q.complex().nonZeros() == C.nonZeros());
  CHECK(Q.complex().norm() == 0);
}

TEST_CASE("inverse iteration finds the smallest eigenpair of a quaternion pencil", "[linalg]") {
  // Q = diag(q_i) ⊗ 1 with real diagonal blocks i + 1 plus a ring coupling; its smallest
  // eigenvalue is checked against a dense solve of the real form.
  const int n = 20;
  std::vector<std::pair<int, int>> ring;
  for (int i = 0; i < n; ++i) ring.emplace_back(i, (i + 1) % n);
  QuaternionMatrix Q(n, ring);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(4 * n, 4 * n);
  const Quaternion c(0.1, 0.2, -0.3, 0.15);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    Q.add(Q.slot(i, i), 1.0 + i);
    R.block<4, 4>(4 * i, 4 * i) += (1.0 + i) * Eigen::Matrix4d::Identity();
    Q.add(Q.slot(i, j), c);
    Q.add(Q.slot(j, i), c.conj());
    R.block<4, 4>(4 * i, 4 * j) += left_matrix(c);
    R.block<4, 4>(4 * j, 4 * i) += left_matrix(c.conj());
  }
  const Eigen::VectorXd m = Eigen::VectorXd::Ones(2 * n);
  ComplexCholesky chol("test");
  Eigen::VectorXcd start = Eigen::VectorXcd::Zero(2 * n);
  for (int i = 0; i < n; ++i) start[2 * i] = 1;
  const EigenPair s = smallest_eigenpair(Q.complex(), m, start, chol, {}, "test");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(R);
  const Eigen::VectorXd& values = dense.eigenvalues();
  CHECK(s.value == Approx(values[0]).epsilon(1e-9));
  CHECK(s.residual < 1e-10);
  CHECK(std::isnan(s.second_value));
  // Every eigenvalue is 4-fold in the real form; ARPACK gives λ₁ and the next distinct one.
  CHECK(values[3] == Approx(values[0]).epsilon(1e-12));
  CHECK(values[4] > values[0] + 1e-3);
  EigenSolveOptions arpack;
  arpack.solver = Eigensolver::kArpack;
  const EigenPair a = smallest_eigenpair(Q.complex(), m, start, chol, arpack, "test");
  CHECK(a.value == Approx(values[0]).epsilon(1e-9));
  CHECK(a.second_value == Approx(values[4]).epsilon(1e-9));
  CHECK(a.residual < 1e-10);
  CHECK_FALSE(s.fell_back_to_arpack);
  // Inverse iteration cut off above `accept` (as where λ₂ is close to λ₁) hands over to
  // ARPACK, which ends at the same pair instead of a SolverError.
  EigenSolveOptions short_run;
  short_run.max_iterations = 2;
  const EigenPair f = smallest_eigenpair(Q.complex(), m, start, chol, short_run, "test");
  CHECK(f.fell_back_to_arpack);
  CHECK(f.value == Approx(values[0]).epsilon(1e-9));
  CHECK(f.residual < 1e-6);
}
