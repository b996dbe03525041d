#pragma once
// Domain meshes from a representation by density-weighted centroidal Voronoi tessellation
// (the `cvt` stage; docs/design.md#cvt, paper appendix "CVT").
//
// Points are sampled with n_i = m·𝔡_i·Ã_i per face of a fine integration mesh of the domain
// (icosphere level 5 on the sphere, a 96-ring disk), then moved by density-weighted Lloyd
// iterations (weight 𝔡, or 𝔡² with --lloyd-exponent 2: a CVT's point density goes as the
// square root of its weight in 2D, so 𝔡 itself drains the points the seeding put into small
// spots of high 𝔡; docs/design.md#cvt). Voronoi cells come from the Delaunay triangulation: the
// convex hull of the points (Qhull) on the sphere; on the disk the lower hull of the lifted points,
// with the points near the boundary reflected across the unit circle so boundary cells stay
// bounded. A cell is split into triangles (site, circumcentre, next circumcentre); each has
// weighted area (𝔡₁+𝔡₂+𝔡₃)/3·A and centroid ((2𝔡₁+𝔡₂+𝔡₃)v₁ + …)/(4Σ𝔡). The output mesh is the
// Delaunay triangulation of the final points with, per face, the target h looked up at its centroid
// (scaled by 1/√m for --density-scale m) and the face's share of the surface area.
//
// A coordinate-baseline tensor (channels x, y, z) has no density: its CVT is uniform with the
// tensor's vertex count, and CvtResult::positions holds the surface at the sites.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.h"
#include "raster/representation.h"

namespace bonnet {

struct CvtOptions {
  int iterations = 10;
  double tolerance = 1e-4;
  double density_scale = 1.0;
  double lloyd_exponent = 1.0;  ///< Lloyd weights by 𝔡^this (docs/design.md#cvt)
  uint64_t seed = 0;            ///< sampling seed (the stage's --seed)
  int64_t min_points = 100;
  int64_t max_points = 1000000;
  /// Each face's h is the tensor's mean over n² points of the face (the centres of its
  /// regular n-fold subdivision), n = this; 1: the value at the centroid; 0 (auto): 3 on the
  /// sphere, 1 on the disk (docs/design.md#cvt).
  int h_subdivision = 0;
};

/// The flags of CvtOptions with their help: the one place they are described.
template <class F>
void for_each_option(CvtOptions& o, F&& f) {
  f("iterations", o.iterations, "Lloyd iteration cap");
  f("tolerance", o.tolerance, "stop when the mean site move / mean spacing is below this");
  f("density-scale", o.density_scale, "m: multiplies the density, divides h by sqrt(m)");
  f("lloyd-exponent", o.lloyd_exponent,
    "Lloyd weights by density^this (in [0, 4]): 1 is the paper's formula; 2 keeps the point "
    "density the seeding drew (a CVT's points go as the square root of its weight)");
  f("min-points", o.min_points, "fewer expected points is an invalid input");
  f("max-points", o.max_points, "more expected points is an invalid input");
  f("h-subdivision", o.h_subdivision,
    "a face's h is the tensor's mean over n^2 points of it (its n-fold subdivision's centres); "
    "1: the value at the centroid; 0 (auto): 3 on the sphere, 1 on the disk");
}

struct CvtResult {
  Mesh mesh;                    ///< on the unit sphere or in the unit disk (z = 0)
  Eigen::VectorXd target_h;     ///< #F, from the tensor
  Eigen::VectorXd target_area;  ///< #F, the surface area each face stands for (sums to it)
  Eigen::MatrixXd positions;    ///< coordinate tensors only: #V x 3 surface positions
  int iterations = 0;           ///< Lloyd iterations done
  double last_move = 0;         ///< mean site move / mean spacing of the last iteration
  bool converged = false;       ///< last_move <= tolerance
  double expected_points = 0;   ///< m·∫𝔡 dA
  double min_angle_deg = 0, fraction_min_angle_ge_25 = 0;
};

/// Throws InvalidInputError (point count out of range, bad options), SolverError (Qhull).
CvtResult cvt_from_representation(const Representation& rep, const CvtOptions& options);

/// Delaunay triangles of points on the unit sphere (#N x 3): the convex hull, oriented outward.
/// Throws SolverError if Qhull fails.
Eigen::MatrixXi spherical_delaunay(const Eigen::MatrixXd& points);

/// Delaunay triangles of planar points (#N x 2), counter-clockwise.
Eigen::MatrixXi planar_delaunay(const Eigen::MatrixXd& points);

}  // namespace bonnet
