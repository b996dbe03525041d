#pragma once
// Cotangent Laplacian and lumped mass (Pinkall–Polthier; MacNeal).
#include <Eigen/Sparse>

#include "mesh/mesh.h"

namespace bonnet {

/// Cotan weight of every edge, w_ij = ½(cot α + cot β) (one term on the boundary), #E.
/// Intrinsic: uses edge lengths only, so it is invariant under isometries.
Eigen::VectorXd cotan_weights(const Mesh& mesh);

/// Positive semi-definite cotan Laplacian, #V x #V: (L x)_i = Σ_j w_ij (x_i − x_j).
/// Constants span its kernel on a connected mesh.
Eigen::SparseMatrix<double> cotan_laplacian(const Mesh& mesh);

/// Corner angles: for each halfedge h, the angle of face(h) at the vertex opposite h,
/// indexed by halfedge; 0 for boundary halfedges.
Eigen::VectorXd opposite_angles(const Mesh& mesh);

}  // namespace bonnet
