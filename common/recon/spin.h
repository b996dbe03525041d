#pragma once
// The spin-transformation toolkit that the flow (recon/dirac.h) and the area calibration
// (recon/area_calibration.h) share: the pattern of per-vertex quaternion blocks, the edge
// vectors a per-vertex φ gives, and positions from edge vectors (docs/design.md#spin-flow).
#include <array>
#include <vector>

#include <Eigen/Core>

#include "linalg/cholesky.h"
#include "linalg/quaternion_matrix.h"
#include "mesh/mesh.h"

namespace bonnet {

/// The vector of halfedge h, to-vertex minus from-vertex.
Eigen::Vector3d edge_vector(const Mesh& mesh, HalfedgeHandle h);

/// Positions from per-edge vectors (#E x 3, along halfedge 0 of each edge): the least-squares
/// fit Σ w_e |x_b − x_a − ẽ_e|² with the mesh's cotan weights (clamped to a small positive
/// floor so the system stays definite), vertex 0 at the origin. `reuse` keeps the symbolic
/// factorization across calls on meshes of the same connectivity.
Eigen::MatrixXd integrate_edge_vectors(const Mesh& mesh, const Eigen::MatrixXd& edges,
                                       SparseCholesky* reuse = nullptr);

/// The pattern of per-face 3 x 3 vertex blocks (V x V quaternions: the vertex operator and the
/// area calibration) and each face's slots: slots[f][3a + b] is block (corner a, corner b),
/// corners in the face's vertex order.
struct VertexBlocks {
  QuaternionMatrix matrix;
  std::vector<std::array<int, 9>> slots;
  explicit VertexBlocks(const Mesh& mesh);
};

/// Edge vectors (#E x 3, along halfedge 0) of the spin transformation by per-vertex
/// quaternions φ (complex form, 2V; linear along each edge): Im(⅓φ̄_a e φ_a + ⅙φ̄_a e φ_b +
/// ⅙φ̄_b e φ_a + ⅓φ̄_b e φ_b). Used by the vertex operator and the area calibration.
Eigen::MatrixXd vertex_spin_edges(const Mesh& mesh, const Eigen::VectorXcd& phi);

}  // namespace bonnet
