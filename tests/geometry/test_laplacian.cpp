#include <catch2/catch.hpp>

#include <cmath>

#include "../helpers.h"
#include "geometry/curvature.h"
#include "geometry/laplacian.h"
#include "mesh/primitives.h"

using namespace bonnet;

namespace {
// The largest off-diagonal entry (> 0 where an edge's cotan weight is negative), over the
// pairs not both on the boundary: a boundary edge has one angle and no flip.
double max_off_diagonal(const Mesh& mesh, const Eigen::SparseMatrix<double>& L) {
  double m = -1e300;
  for (int k = 0; k < L.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, k); it; ++it)
      if (it.row() != it.col() &&
          !(mesh.is_boundary(VertexHandle(static_cast<int>(it.row()))) &&
            mesh.is_boundary(VertexHandle(static_cast<int>(it.col())))))
        m = std::max(m, it.value());
  return m;
}
}  // namespace

TEST_CASE("intrinsic Delaunay Laplacian: weights >= 0, same metric, same linear functions",
          "[geometry]") {
  // A flat disk stretched 4x along x: its triangles turn obtuse and the cotan weights of the
  // long diagonals negative. Interior edges become Delaunay; a boundary edge has one angle
  // and cannot flip, so its weight may stay negative.
  Mesh m = disk(8);
  for (auto v : m.vertices()) {
    auto p = m.point(v);
    m.set_point(v, {4 * p[0], p[1], 0});
  }
  const Eigen::SparseMatrix<double> C = cotan_laplacian(m);
  int flips = 0;
  const Eigen::SparseMatrix<double> L = intrinsic_delaunay_laplacian(m, &flips);
  REQUIRE(max_off_diagonal(m, C) > 0.1);
  CHECK(flips > 50);
  CHECK(max_off_diagonal(m, L) < 1e-12);
  CHECK((Eigen::SparseMatrix<double>(L.transpose()) - L).norm() < 1e-12 * L.norm());
  // The same flat metric: a linear function stays harmonic inside and keeps its Dirichlet
  // energy (the area times |grad|^2 = 1).
  const Eigen::VectorXd x = vertex_matrix(m).col(0);
  const Eigen::VectorXd Lx = L * x;
  for (auto v : m.vertices())
    if (!m.is_boundary(v)) CHECK(std::abs(Lx[v.idx()]) < 1e-9);
  const double area = face_areas(m).sum();
  CHECK(x.dot(L * x) == Approx(area).epsilon(1e-10));
  CHECK(x.dot(C * x) == Approx(area).epsilon(1e-10));
  CHECK((L * Eigen::VectorXd::Ones(x.size())).norm() < 1e-9);

  // A triangulation that is already Delaunay is left alone.
  const Mesh ico = icosphere(3);
  int ico_flips = -1;
  const Eigen::SparseMatrix<double> Li = intrinsic_delaunay_laplacian(ico, &ico_flips);
  CHECK(ico_flips == 0);
  CHECK((Li - cotan_laplacian(ico)).norm() < 1e-12 * Li.norm());

  // A real mesh as scanned (CGAL's cow, obtuse slivers): every weight ≥ 0 after the flips.
  const Mesh cow = read_mesh(test::mesh_path("cow"));
  int cow_flips = 0;
  const Eigen::SparseMatrix<double> Lc = intrinsic_delaunay_laplacian(cow, &cow_flips);
  CHECK(max_off_diagonal(cow, cotan_laplacian(cow)) > 0);
  CHECK(cow_flips > 0);
  CHECK(max_off_diagonal(cow, Lc) < 1e-12);
  CHECK((Lc * Eigen::VectorXd::Ones(cow.n_vertices())).norm() < 1e-9);
}
