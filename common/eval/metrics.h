#pragma once
// Reconstruction metrics (docs/design.md#metrics), always after alignment: both shapes are centred
// (area-weighted), B is scaled to A's RMS radius, and B is rotated onto A — by Procrustes on
// the vertices when the connectivity matches, otherwise by ICP from the 24 axis-aligned
// rotations between the PCA frames and the best of a uniform grid of rotations, keeping the
// result with the lowest mean distance both ways. No reflections: a mirrored result is an
// orientation bug and must show as a large distance. Distances are relative to A's (the
// reference's) bounding-box diagonal.
#include <nlohmann/json.hpp>

#include "mesh/mesh.h"

namespace bonnet {

struct EvalOptions {
  int samples = 20000;
  int icp_iterations = 30;
  int rotation_samples = 2400;  ///< uniform rotations searched besides the PCA frames' 24
};

/// The flags of EvalOptions with their help: the one place they are described.
template <class F>
void for_each_option(EvalOptions& o, F&& f) {
  f("samples", o.samples, "about this many surface samples per mesh");
  f("icp-iterations", o.icp_iterations,
    "cap on the point-to-plane ICP iterations after the rotation search");
  f("rotation-samples", o.rotation_samples,
    "uniform rotations tried besides the 24 of the PCA frames (0: PCA frames only)");
}

struct ShapeMetrics {
  bool same_connectivity = false;
  std::string alignment;            ///< "procrustes" or "pca+icp"
  double chamfer_l1 = 0;            ///< ½(mean NN A→B + B→A) / diag
  double chamfer_l2 = 0;            ///< ½(mean NN² A→B + B→A) / diag²
  double hausdorff = 0;             ///< max of the directed maxima / diag
  double relative_willmore = -1;    ///< Σ(h_A − h_B)² / Σ h_A² (same connectivity), else −1
  double willmore_difference = -1;  ///< r.W = Σ(h_A − h_B)² (same connectivity), else −1
  double area_log_std_a = 0, area_log_std_b = 0;  ///< std log(A_i/Ā) of each mesh
  double willmore_a = 0, willmore_b = 0;  ///< W = Σ h² (h: mean curvature half-density) of each
  double scale = 1;                       ///< factor applied to B to match A's RMS radius
};

/// A is the reference (e.g. the remeshed input), B the reconstruction.
ShapeMetrics evaluate_shapes(const Mesh& a, const Mesh& b, const EvalOptions& options = {});

/// B's vertices (#V x 3) after the alignment evaluate_shapes uses (for pictures side by side).
Eigen::MatrixXd aligned_vertices(const Mesh& a, const Mesh& b, const EvalOptions& options = {});

nlohmann::json to_json(const ShapeMetrics& m);

}  // namespace bonnet
