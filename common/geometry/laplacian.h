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

/// The cotan Laplacian of the intrinsic Delaunay triangulation of the mesh's metric (Bobenko &
/// Springborn 2007): edges are flipped, keeping the edge lengths' metric, until every interior
/// edge's opposite angles sum to at most π, so every interior edge's weight is ≥ 0 (on a
/// closed mesh, every weight), where the mesh's own cotan weights are negative across obtuse
/// angles and a harmonic map can fold. Same vertices, same convention as cotan_laplacian.
/// `flips`: how many edges were flipped.
Eigen::SparseMatrix<double> intrinsic_delaunay_laplacian(const Mesh& mesh, int* flips = nullptr);

}  // namespace bonnet
