#include "geometry/curvature.h"

#include "core/errors.h"

#include <cmath>

namespace bonnet {

namespace {
Eigen::Vector3d face_cross(const Mesh& mesh, FaceHandle f) {
  auto it = mesh.cfv_begin(f);
  const Eigen::Vector3d a = to_eigen(mesh.point(*it++));
  const Eigen::Vector3d b = to_eigen(mesh.point(*it++));
  const Eigen::Vector3d c = to_eigen(mesh.point(*it));
  return (b - a).cross(c - a);
}
}  // namespace

Eigen::VectorXd face_areas(const Mesh& mesh) {
  Eigen::VectorXd A(mesh.n_faces());
  for (auto f : mesh.faces()) A[f.idx()] = 0.5 * face_cross(mesh, f).norm();
  return A;
}

double signed_volume(const Mesh& mesh) {
  double volume = 0;
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_begin(f);
    const Eigen::Vector3d a = to_eigen(mesh.point(*it++)), b = to_eigen(mesh.point(*it++)),
                          c = to_eigen(mesh.point(*it));
    volume += a.dot(b.cross(c)) / 6;
  }
  return volume;
}

Eigen::VectorXd vertex_areas(const Mesh& mesh) {
  const Eigen::VectorXd A = face_areas(mesh);
  Eigen::VectorXd a = Eigen::VectorXd::Zero(mesh.n_vertices());
  for (auto f : mesh.faces())
    for (auto v : mesh.fv_range(f)) a[v.idx()] += A[f.idx()] / 3.0;
  return a;
}

Eigen::VectorXd log_vertex_density(const Mesh& mesh) {
  const Eigen::VectorXd a = vertex_areas(mesh);
  Eigen::VectorXd log_density(a.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!(a[i] > 0)) throw InvalidInputError("zero vertex area at vertex " + std::to_string(i));
    log_density[i] = -std::log(a[i]);
  }
  return log_density;
}

Eigen::RowVector3d area_weighted_centroid(const Mesh& mesh) {
  const Eigen::VectorXd a = vertex_areas(mesh);
  return (a.asDiagonal() * vertex_matrix(mesh)).colwise().sum() / a.sum();
}

void normalize_area(Mesh& mesh, double area) {
  const Eigen::VectorXd a = vertex_areas(mesh);
  Eigen::MatrixXd X = vertex_matrix(mesh);
  const Eigen::RowVector3d c = (a.asDiagonal() * X).colwise().sum() / a.sum();
  X.rowwise() -= c;
  X /= std::sqrt(a.sum() / area);
  set_vertex_matrix(mesh, X);
}

Eigen::MatrixXd face_normals(const Mesh& mesh) {
  Eigen::MatrixXd N(mesh.n_faces(), 3);
  for (auto f : mesh.faces()) N.row(f.idx()) = face_cross(mesh, f).normalized().transpose();
  return N;
}

Eigen::VectorXd dihedral_angles(const Mesh& mesh) {
  const Eigen::MatrixXd N = face_normals(mesh);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(mesh.n_edges());
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const auto h = mesh.halfedge_handle(e, 0);
    const Eigen::Vector3d n1 = N.row(mesh.face_handle(h).idx());
    const Eigen::Vector3d n2 = N.row(mesh.face_handle(mesh.opposite_halfedge_handle(h)).idx());
    // Edge direction as seen from the face of h: the sign of (n1 × n2)·e is + where convex.
    const Eigen::Vector3d d = (to_eigen(mesh.point(mesh.to_vertex_handle(h))) -
                               to_eigen(mesh.point(mesh.from_vertex_handle(h))))
                                  .normalized();
    theta[e.idx()] = std::atan2(n1.cross(n2).dot(d), n1.dot(n2));
  }
  return theta;
}

Eigen::VectorXd edge_mean_curvature(const Mesh& mesh) {
  const Eigen::VectorXd theta = dihedral_angles(mesh);
  Eigen::VectorXd H(mesh.n_edges());
  for (auto e : mesh.edges())
    H[e.idx()] = 0.5 * mesh.calc_edge_length(e) * std::tan(0.5 * theta[e.idx()]);
  return H;
}

Eigen::VectorXd face_mean_curvature(const Mesh& mesh) {
  const Eigen::VectorXd He = edge_mean_curvature(mesh);
  Eigen::VectorXd H = Eigen::VectorXd::Zero(mesh.n_faces());
  for (auto f : mesh.faces())
    for (auto e : mesh.fe_range(f)) H[f.idx()] += He[e.idx()];
  return H;
}

Eigen::VectorXd mean_curvature_half_density(const Mesh& mesh) {
  const Eigen::VectorXd H = face_mean_curvature(mesh);
  const Eigen::VectorXd A = face_areas(mesh);
  return H.array() / A.array().sqrt();
}

}  // namespace bonnet
