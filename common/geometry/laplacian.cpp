#include "geometry/laplacian.h"

#include <cmath>
#include <vector>

namespace bonnet {

Eigen::VectorXd opposite_angles(const Mesh& mesh) {
  Eigen::VectorXd angle = Eigen::VectorXd::Zero(mesh.n_halfedges());
  for (auto h : mesh.halfedges()) {
    if (mesh.is_boundary(h)) continue;
    const auto n = mesh.next_halfedge_handle(h);
    const Eigen::Vector3d o = to_eigen(mesh.point(mesh.to_vertex_handle(n)));
    const Eigen::Vector3d a = to_eigen(mesh.point(mesh.from_vertex_handle(h))) - o;
    const Eigen::Vector3d b = to_eigen(mesh.point(mesh.to_vertex_handle(h))) - o;
    angle[h.idx()] = std::atan2(a.cross(b).norm(), a.dot(b));
  }
  return angle;
}

Eigen::VectorXd cotan_weights(const Mesh& mesh) {
  const Eigen::VectorXd angle = opposite_angles(mesh);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(mesh.n_edges());
  for (auto e : mesh.edges())
    for (int s = 0; s < 2; ++s) {
      const auto h = mesh.halfedge_handle(e, s);
      if (!mesh.is_boundary(h)) w[e.idx()] += 0.5 / std::tan(angle[h.idx()]);
    }
  return w;
}

Eigen::SparseMatrix<double> cotan_laplacian(const Mesh& mesh) {
  const Eigen::VectorXd w = cotan_weights(mesh);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(4 * mesh.n_edges());
  for (auto e : mesh.edges()) {
    const int i = mesh.from_vertex_handle(mesh.halfedge_handle(e, 0)).idx();
    const int j = mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)).idx();
    t.emplace_back(i, j, -w[e.idx()]);
    t.emplace_back(j, i, -w[e.idx()]);
    t.emplace_back(i, i, w[e.idx()]);
    t.emplace_back(j, j, w[e.idx()]);
  }
  Eigen::SparseMatrix<double> L(mesh.n_vertices(), mesh.n_vertices());
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

}  // namespace bonnet
