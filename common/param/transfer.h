#pragma once
// Points of the domain carried onto the surface through a parameterization: the inverse of
// the map, evaluated where it is piecewise linear (docs/design.md#alignment).
#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bonnet {

/// Positions on `surface` of the domain points `points` (#P × 3, on the unit sphere or in
/// the disk's plane z = 0): each point's closest face of `map` (the surface's triangles laid
/// on the domain, e.g. an aligned map), its barycentric coordinates there, applied to the
/// same face of `surface`. Points off the chordal triangles (the sphere bulges between
/// vertices) are carried from their closest point. \pre map and surface share their
/// connectivity. \throw InvalidInputError when the vertex or face counts differ.
Eigen::MatrixXd carry_to_surface(const Mesh& map, const Mesh& surface,
                                 const Eigen::MatrixXd& points);

}  // namespace bonnet
