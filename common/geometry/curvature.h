#pragma once
// Discrete curvature quantities of docs/design.md#curvature (face based, Ye et al. 2018).
//
// Conventions: faces are counter-clockwise seen from outside (outward normals). The bending
// angle θ_e of an interior edge is the signed angle between the two face normals, positive
// where the surface is convex (a sphere with outward normals has θ > 0 everywhere).
// Boundary edges do not bend: θ = 0, H = 0.
#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bonnet {

/// Triangle areas, #F.
Eigen::VectorXd face_areas(const Mesh& mesh);

/// Σ over faces of the signed volume of the tetrahedron to the origin: the enclosed volume of
/// a closed mesh, positive when its faces are oriented outward.
double signed_volume(const Mesh& mesh);

/// Barycentric vertex areas (one third of the adjacent triangle areas), #V.
Eigen::VectorXd vertex_areas(const Mesh& mesh);

/// Centroid weighted by the vertex areas (the surface's centre of area, up to O(h²)).
Eigen::RowVector3d area_weighted_centroid(const Mesh& mesh);

/// Moves the mesh so its area-weighted centroid is at the origin and scales it to total
/// area `area`.
void normalize_area(Mesh& mesh, double area);

/// Unit face normals, #F x 3.
Eigen::MatrixXd face_normals(const Mesh& mesh);

/// Signed bending angle θ_e in radians per edge, #E, in (-π, π); 0 on the boundary.
Eigen::VectorXd dihedral_angles(const Mesh& mesh);

/// Integrated mean curvature of each edge, H_e = ½|e| tan(θ_e/2), #E (length units).
Eigen::VectorXd edge_mean_curvature(const Mesh& mesh);

/// H_i = Σ_{e ∈ ∂T_i} H_e per face, #F (length units).
Eigen::VectorXd face_mean_curvature(const Mesh& mesh);

/// Mean curvature half-density h_i = H_i / √A_i per face, #F (dimensionless), (P:dis_mchd).
/// Invariant under rigid motion and uniform scaling; W = Σ h_i² ≈ 4π on a fine round sphere.
Eigen::VectorXd mean_curvature_half_density(const Mesh& mesh);

/// Discrete Willmore-type energy W = Σ h_i².
inline double willmore_energy(const Eigen::VectorXd& h) {
  return h.squaredNorm();
}

/// r.W / W = Σ (h_i − h*_i)² / Σ h*_i², the curvature error relative to the target's energy
/// (the figure every reconstruction reports).
inline double relative_willmore(const Eigen::VectorXd& h, const Eigen::VectorXd& target_h) {
  return (h - target_h).squaredNorm() / target_h.squaredNorm();
}

/// log 𝔡_v = −log(vertex area), #V: the vertex density of the representation (𝔡 integrates
/// to the vertex count). Throws InvalidInputError at a vertex of zero area.
Eigen::VectorXd log_vertex_density(const Mesh& mesh);

}  // namespace bonnet
