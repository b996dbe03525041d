#include "param/transfer.h"

#include <algorithm>

#include <Eigen/Dense>

#include "core/errors.h"
#include "geometry/triangle_tree.h"

namespace bonnet {

Eigen::MatrixXd carry_to_surface(const Mesh& map, const Mesh& surface,
                                 const Eigen::MatrixXd& points) {
  if (map.n_vertices() != surface.n_vertices() || map.n_faces() != surface.n_faces())
    throw InvalidInputError("carry_to_surface: the map and the surface differ in connectivity");
  const Eigen::MatrixXd D = vertex_matrix(map), S = vertex_matrix(surface);
  const Eigen::MatrixXi F = face_matrix(map);
  if (face_matrix(surface) != F)
    throw InvalidInputError("carry_to_surface: the map and the surface differ in connectivity");
  const TriangleTree tree(D, F);
  Eigen::MatrixXd out(points.rows(), 3);
  for (Eigen::Index p = 0; p < points.rows(); ++p) {
    const TriangleTree::Hit hit = tree.closest(points.row(p).transpose());
    const Eigen::Vector3i f = F.row(hit.face).transpose();
    const Eigen::Vector3d a = D.row(f[0]), b = D.row(f[1]), c = D.row(f[2]);
    // Barycentric coordinates of the hit (in the triangle's plane) by least squares on the
    // two edge vectors; clamped, since the hit lies in the closed triangle.
    Eigen::Matrix<double, 3, 2> E;
    E << b - a, c - a;
    const Eigen::Vector2d uv = E.colPivHouseholderQr().solve(hit.point - a);
    const double u = std::clamp(uv[0], 0.0, 1.0), v = std::clamp(uv[1], 0.0, 1.0 - u);
    out.row(p) = (1 - u - v) * S.row(f[0]) + u * S.row(f[1]) + v * S.row(f[2]);
  }
  return out;
}

}  // namespace bonnet
