#pragma once
// Mesh quality figures reported in manifests (docs/design.md#metrics).
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bonnet {

struct TriangleQuality {
  double min_angle_deg = 0;             ///< smallest corner angle of the mesh
  double mean_min_angle_deg = 0;        ///< mean over triangles of their smallest angle
  double fraction_min_angle_ge_20 = 0;  ///< fraction of triangles whose smallest angle ≥ 20°
  double p01_min_angle_deg = 0;         ///< 1st percentile of the per-triangle smallest angle
  double area_log_std = 0;              ///< std of log(A_i / Ā) (area distortion)
  double max_area_ratio = 0;            ///< max A_i / min A_i
};

TriangleQuality triangle_quality(const Mesh& mesh);

/// Area of the triangle (a, b, c).
inline double triangle_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

/// Smallest corner angle of the triangle (a, b, c), in radians (atan2: exact near 0 and π).
double min_corner_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c);

/// Std of log(A_i / Ā) for areas A (the area-distortion measure used throughout).
double log_area_std(const Eigen::VectorXd& areas);

/// Deterministic surface samples: every triangle on a barycentric grid fine enough that
/// neighbouring samples are at most `spacing` apart (vertices included). #S x 3.
Eigen::MatrixXd sample_surface(const Mesh& mesh, double spacing);

struct SurfaceDistance {
  double a_to_b_max = 0;  ///< max over samples of A of the distance to surface B
  double b_to_a_max = 0;
  double a_to_b_mean = 0;
  double b_to_a_mean = 0;
  double hausdorff() const { return a_to_b_max > b_to_a_max ? a_to_b_max : b_to_a_max; }
};

/// Two-sided point-to-surface distances, samples spaced by `spacing` (absolute units).
/// No alignment: both meshes are taken where they are.
SurfaceDistance surface_distance(const Mesh& a, const Mesh& b, double spacing);

/// The faces compressed by a map, the one definition every report uses: a face is compressed
/// when its area relative to the mean on the domain is under `ratio` times its area relative
/// to the mean on the surface (same face order).
Eigen::Array<bool, Eigen::Dynamic, 1> compressed_faces(const Eigen::VectorXd& domain_areas,
                                                       const Eigen::VectorXd& surface_areas,
                                                       double ratio = 0.01);

/// The share of compressed_faces().
double compressed_face_share(const Eigen::VectorXd& domain_areas,
                             const Eigen::VectorXd& surface_areas, double ratio = 0.01);

/// Below this compressed_face_share a domain counts as limb-free: the paper's kind of shape
/// (folded surfaces, teeth). Limbs' maps compress a few per cent of the faces or more
/// (docs/design.md#spin-flow).
constexpr double kLimbFreeBelow = 0.0075;

/// Mean edge length.
double mean_edge_length(const Mesh& mesh);

}  // namespace bonnet
