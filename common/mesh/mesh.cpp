#include "mesh/mesh.h"

#include <limits>

namespace bonnet {

Eigen::MatrixXd vertex_matrix(const Mesh& mesh) {
  Eigen::MatrixXd V(mesh.n_vertices(), 3);
  for (auto v : mesh.vertices()) V.row(v.idx()) = to_eigen(mesh.point(v)).transpose();
  return V;
}

void set_vertex_matrix(Mesh& mesh, const Eigen::MatrixXd& X) {
  for (auto v : mesh.vertices()) mesh.set_point(v, to_openmesh(X.row(v.idx()).transpose()));
}

Eigen::MatrixXi face_matrix(const Mesh& mesh) {
  Eigen::MatrixXi F(mesh.n_faces(), 3);
  for (auto f : mesh.faces()) {
    int k = 0;
    for (auto v : mesh.fv_range(f)) F(f.idx(), k++) = v.idx();
  }
  return F;
}

Mesh mesh_from_matrices(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Mesh mesh;
  std::vector<VertexHandle> vh(V.rows());
  for (Eigen::Index i = 0; i < V.rows(); ++i) vh[i] = mesh.add_vertex({V(i, 0), V(i, 1), V(i, 2)});
  for (Eigen::Index i = 0; i < F.rows(); ++i) mesh.add_face(vh[F(i, 0)], vh[F(i, 1)], vh[F(i, 2)]);
  return mesh;
}

double bounding_box_diagonal(const Mesh& mesh) {
  if (mesh.n_vertices() == 0) return 0.0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (auto v : mesh.vertices()) {
    const Eigen::Vector3d p = to_eigen(mesh.point(v));
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

}  // namespace bonnet
