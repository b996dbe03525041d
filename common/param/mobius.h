#pragma once
// Möbius normalization of parameterizations (docs/design.md#alignment, the paper's "alignment"):
// conformal maps to the sphere / disk are unique only up to the domain's Möbius group.
#include <array>

#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bonnet {

struct CenteringOptions {
  double tolerance = 1e-10;  ///< stop when |μ| is below this
  int max_iterations = 50;
};

struct CenteringReport {
  int iterations = 0;
  double initial_mu = 0;  ///< |μ| before
  double final_mu = 0;    ///< |μ| after
};

/// Canonical Möbius centering of a spherical parameterization S (#V x 3, on the unit sphere)
/// after Baden, Crane, Kazhdan 2018: iterates μ = Σ m_T ĉ_T (ĉ_T the normalized face centre,
/// m_T the normalized weights — the ORIGINAL surface face areas), D = 2 Σ m_T (I − ĉĉᵀ),
/// c = −D⁻¹μ, c ← (c/|c|)·tanh(min(|c|, 2)), p ← (1 − |c|²)(p + c)/|p + c|² + c, until
/// |μ| < tolerance. The result is unique up to a rotation. Throws SolverError if it does not
/// converge.
CenteringReport center_sphere(const Mesh& connectivity, Eigen::MatrixXd& S,
                              const Eigen::VectorXd& face_weights,
                              const CenteringOptions& options = {});

/// Disk analogue: the disk automorphism z ↦ (z − a)/(1 − āz) that puts the area-weighted
/// centroid of the face centres at the origin (iterated to tolerance). Unique up to a rotation.
CenteringReport center_disk(const Mesh& connectivity, Eigen::MatrixXd& D,
                            const Eigen::VectorXd& face_weights,
                            const CenteringOptions& options = {});

/// The rotation canonical centering leaves free, fixed by the principal axes of a measure on
/// the domain (docs/design.md#alignment): M = Σ m_T ĉ_T ĉ_Tᵀ over the normalized face centres
/// ĉ_T (on the sphere; in the plane for the disk, z = 0) with m_T the normalized face weights:
/// the surface's face areas (the measure the centering balanced) or another per-face measure
/// such as h² (the Willmore energy). `R`'s rows are M's eigenvectors by descending eigenvalue,
/// each signed so that the third moment Σ m_T (ĉ_T·e)³ is ≥ 0; where that would make
/// det R = −1, the axis with the smallest third moment is flipped instead. X -> X·Rᵀ puts the
/// axes on x, y, z. The frame is a function of the surface (up to the centering's tolerance)
/// wherever the eigenvalues are distinct and the third moments non-zero; `eigenvalues` and
/// `third_moments` (per axis, after signing) say how well it is determined. A disk gets a
/// rotation about z only (its two in-plane axes; the third is z).
struct MomentFrame {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();    ///< descending (disk: the third 0)
  Eigen::Vector3d third_moments = Eigen::Vector3d::Zero();  ///< along the rows of R
};
MomentFrame moment_frame(const Mesh& connectivity, const Eigen::MatrixXd& X,
                         const Eigen::VectorXd& face_weights, bool sphere);

/// Where the three sphere landmarks go: equally spaced on the equator,
/// (1, 0, 0), (−½, √3/2, 0), (−½, −√3/2, 0).
std::array<Eigen::Vector3d, 3> sphere_landmark_targets();

/// The Möbius transformation of the sphere sending S.row(l[k]) to targets[k], applied to all
/// of S. Landmarks must be distinct. Computed in homogeneous coordinates, so no point is at
/// infinity.
void align_sphere_landmarks(
    Eigen::MatrixXd& S, const std::array<int, 3>& landmarks,
    const std::array<Eigen::Vector3d, 3>& targets = sphere_landmark_targets());

/// The disk automorphism f(z) = e^{iθ}(z − a)/(1 − āz) with a = landmark 1 (sent to 0) and
/// θ putting landmark 2 on the positive real axis, applied to all of D (#V x 3, z = 0).
void align_disk_landmarks(Eigen::MatrixXd& D, int first, int second);

/// Best rotation R (3x3) for S -> R·S that maximizes the correlation of two functions on the
/// sphere, each given per face of its own spherical mesh (e.g. the half-density h). Coarse
/// search over a deterministic set of rotations, then local refinement. `score` returns the
/// correlation reached.
Eigen::Matrix3d register_rotation(const Mesh& connectivity, const Eigen::MatrixXd& S,
                                  const Eigen::VectorXd& f, const Mesh& ref_connectivity,
                                  const Eigen::MatrixXd& ref_S, const Eigen::VectorXd& ref_f,
                                  double* score = nullptr);

/// The disk's analogue: the angle θ (radians) for D -> R(θ)·D, the rotation about the centre
/// that canonical disk alignment leaves free, maximizing the same correlation. Both functions
/// are sampled on an area-uniform polar grid (32 rings × 720 angles), where a rotation by a
/// multiple of 0.5° is an exact cyclic shift, so every such angle is scored.
double register_disk_rotation(const Mesh& connectivity, const Eigen::MatrixXd& D,
                              const Eigen::VectorXd& f, const Mesh& ref_connectivity,
                              const Eigen::MatrixXd& ref_D, const Eigen::VectorXd& ref_f,
                              double* score = nullptr);

}  // namespace bonnet
