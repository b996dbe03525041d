#include "recon/spin.h"

#include <algorithm>
#include <vector>

#include <Eigen/Sparse>

#include "geometry/laplacian.h"
#include "geometry/quaternion.h"

namespace bonnet {

Eigen::Vector3d edge_vector(const Mesh& mesh, HalfedgeHandle h) {
  return to_eigen(mesh.point(mesh.to_vertex_handle(h))) -
         to_eigen(mesh.point(mesh.from_vertex_handle(h)));
}

VertexBlocks::VertexBlocks(const Mesh& mesh)
    : matrix(static_cast<int>(mesh.n_vertices()), [&] {
        std::vector<std::pair<int, int>> p;
        for (auto e : mesh.edges()) {
          const auto h = mesh.halfedge_handle(e, 0);
          p.emplace_back(mesh.from_vertex_handle(h).idx(), mesh.to_vertex_handle(h).idx());
        }
        return p;
      }()) {
  slots.resize(mesh.n_faces());
  for (auto f : mesh.faces()) {
    int v[3], k = 0;
    for (auto w : mesh.fv_range(f)) v[k++] = w.idx();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) slots[f.idx()][3 * a + b] = matrix.slot(v[a], v[b]);
  }
}

Eigen::MatrixXd vertex_spin_edges(const Mesh& mesh, const Eigen::VectorXcd& phi) {
  Eigen::MatrixXd target(mesh.n_edges(), 3);
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    const Quaternion a = quaternion_at(phi, mesh.from_vertex_handle(h).idx());
    const Quaternion b = quaternion_at(phi, mesh.to_vertex_handle(h).idx());
    const Quaternion x = Quaternion::imaginary(edge_vector(mesh, h));
    const Quaternion q = (1.0 / 3.0) * (a.conj() * x * a) + (1.0 / 6.0) * (a.conj() * x * b) +
                         (1.0 / 6.0) * (b.conj() * x * a) + (1.0 / 3.0) * (b.conj() * x * b);
    target.row(e.idx()) = q.im().transpose();
  }
  return target;
}

Eigen::MatrixXd integrate_edge_vectors(const Mesh& mesh, const Eigen::MatrixXd& target,
                                       SparseCholesky* reuse) {
  const int n = static_cast<int>(mesh.n_vertices());
  const Eigen::VectorXd w = cotan_weights(mesh);
  const double floor = 1e-3 * w.cwiseAbs().mean();
  std::vector<Eigen::Triplet<double>> t;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, 3);
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
    const double we = std::max(w[e.idx()], floor);
    t.emplace_back(a, a, we);
    t.emplace_back(b, b, we);
    t.emplace_back(a, b, -we);
    t.emplace_back(b, a, -we);
    B.row(a) -= we * target.row(e.idx());
    B.row(b) += we * target.row(e.idx());
  }
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  // Fix vertex 0: drop its row and column.
  const Eigen::SparseMatrix<double> Lr = L.bottomRightCorner(n - 1, n - 1);
  SparseCholesky own("dirac: Poisson solve");
  SparseCholesky& chol = reuse ? *reuse : own;
  chol.factorize(Lr);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(n, 3);
  X.bottomRows(n - 1) = chol.solve(B.bottomRows(n - 1));
  return X;
}

}  // namespace bonnet
