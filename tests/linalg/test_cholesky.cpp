#include <dlfcn.h>

#include <filesystem>
#include <vector>

#include <catch2/catch.hpp>

#include "linalg/blas_threads.h"
#include "linalg/cholesky.h"

using namespace bonnet;

namespace {
// The grid Laplacian plus identity on an n x n grid: large enough that CHOLMOD's supernodal
// factorization reaches its OpenMP regions.
Eigen::SparseMatrix<double> grid_system(int n) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [n](int i, int j) { return i * n + j; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      t.emplace_back(id(i, j), id(i, j), 5.0);
      if (i + 1 < n) t.emplace_back(id(i + 1, j), id(i, j), -1.0);
      if (j + 1 < n) t.emplace_back(id(i, j + 1), id(i, j), -1.0);
    }
  Eigen::SparseMatrix<double> A(n * n, n * n);
  A.setFromTriplets(t.begin(), t.end());
  return A;  // lower triangle only, as the solver reads it
}

long threads_of_this_process() {
  long n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/task")) ++n;
  return n;
}
}  // namespace

TEST_CASE("cholesky: CHOLMOD factors and solves on the calling thread alone", "[linalg]") {
  using GetLevels = int (*)();
  const auto levels = reinterpret_cast<GetLevels>(dlsym(RTLD_DEFAULT, "omp_get_max_active_levels"));
  if (!levels) {
    WARN("no OpenMP runtime in this process: CHOLMOD runs without threads anyway");
    return;
  }
  const int before = levels();
  {
    const SerialOpenMP serial;
    CHECK(levels() == 0);
  }
  CHECK(levels() == before);  // restored

  const long threads = threads_of_this_process();
  const Eigen::SparseMatrix<double> A = grid_system(160);
  SparseCholesky chol("grid system", Ordering::kMetis);
  chol.compute(A);
  chol.factorize(A);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1, 1);
  const Eigen::VectorXd x = chol.solve(b);
  const Eigen::SparseMatrix<double> full =
      Eigen::SparseMatrix<double>(A.selfadjointView<Eigen::Lower>());
  CHECK((full * x - b).norm() <= 1e-12 * b.norm());
  // No OpenMP worker was started (docs/design.md#threads).
  CHECK(threads_of_this_process() == threads);
}
