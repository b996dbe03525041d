#pragma once
// Conformal parameterizations onto the canonical domains (docs/design.md#conformal-maps).
//
// Sphere (closed, genus 0): a FLASH-style map (Choi, Lam, Lui 2015). One Laplace solve
// with a puncture triangle fixed to its own (mirrored) shape maps the mesh into the plane;
// inverse stereographic projection takes it to the sphere. The map is least conformal around
// the puncture, so each correction pass re-solves the harmonic map of one hemisphere in
// stereographic coordinates with the other hemisphere as Dirichlet data (the role FLASH's
// Beltrami correction plays): a harmonic extension of conformal boundary data is conformal.
//
// Disk (genus 0, one boundary loop): boundary-first flattening (Sawhney & Crane 2017) with a
// circle as target: conformal scale factors u solve the cotan Yamabe/Neumann problem with the
// target boundary curvature k̃ of a circle, iterated because k̃ depends on the new boundary
// lengths; boundary vertices are placed on the unit circle by their conformal arc length and
// the interior by harmonic extension. A fixed arc-length boundary (Tutte / harmonic) would not
// be conformal.
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mesh/mesh.h"

namespace bonnet {

enum class Domain { kSphere, kDisk };

/// "sphere" / "disk".
std::string domain_name(Domain d);

/// Sphere for closed genus 0, disk for genus 0 with one boundary loop. Throws TopologyError
/// naming the genus and boundary count otherwise. `path` is used in the message.
Domain detect_domain(const Mesh& mesh, const std::string& path);

/// The Laplacian of the sphere map's solves.
enum class SphereLaplacian {
  kIntrinsicDelaunay,  ///< of the intrinsic Delaunay triangulation: weights ≥ 0
  kCotan               ///< the mesh's own cotan weights (negative across obtuse angles)
};

NLOHMANN_JSON_SERIALIZE_ENUM(SphereLaplacian,
                             {{SphereLaplacian::kIntrinsicDelaunay, "intrinsic-delaunay"},
                              {SphereLaplacian::kCotan, "cotan"}})

struct SphereMapOptions {
  // intrinsic-delaunay: FLASH maps CGAL's man at 10k, where the cotan weights fold it and
  // the chain ended at the mean value map (8.8° -> 6.5° mean angle error); of the other CGAL
  // sphere maps 22 better (cow at 5k 6.06 -> 5.84°), 2 worse by at most 0.12°
  // (docs/results.md#conformal-map-on-every-cgal-mesh).
  SphereLaplacian laplacian = SphereLaplacian::kIntrinsicDelaunay;
  int correction_passes = 4;  ///< hemisphere re-solves after the punctured solve (alternating)
  double overlap = 0.5;       ///< each re-solved cap is {s·z > −overlap}: overlapping caps let
                              ///< the alternating (Schwarz) corrections converge
};

struct DiskMapOptions {
  // The fixed point is only defined up to the disk's Möbius automorphisms, along which the
  // iteration drifts slowly without changing conformality; `align` fixes that freedom.
  int max_iterations = 30;  ///< boundary-curvature fixed-point iterations
  double tolerance = 1e-4;  ///< stop when the boundary lengths change less than this (relative)
};

/// Solver figures for the manifest.
struct ConformalSolveReport {
  int puncture_face = -1;         ///< sphere: the fixed triangle
  int iterations = 0;             ///< disk: fixed-point iterations used
  double fixed_point_change = 0;  ///< disk: last relative change of boundary lengths
  double max_residual = 0;        ///< max relative residual of the linear solves
  int untangled_vertices = 0;     ///< vertices re-placed by untangle()
  int relaxation_sweeps = 0;      ///< mean value fallback: flip-free relaxation sweeps run
  double harmonic_share = 0;      ///< disk mean value fallback: how far toward the harmonic map
  int intrinsic_flips = 0;        ///< sphere: edges flipped to the intrinsic Delaunay triangulation
  double boundary_floor = 0;      ///< disk mean value fallback: least boundary share kept (1 = arc
                                  ///< length)
};

/// #V x 3 positions on the unit sphere, same vertex order. Throws TopologyError if the mesh is
/// not closed genus 0, SolverError if a solve fails.
Eigen::MatrixXd spherical_conformal_map(const Mesh& mesh, const SphereMapOptions& options = {},
                                        ConformalSolveReport* report = nullptr);

/// The last resort for closed genus 0: the punctured mesh embedded in the plane with Floater's
/// mean value weights (positive, so the map is a bijection in exact arithmetic even where
/// FLASH's cotan weights fold it), then FLASH's hemisphere corrections, each kept only if it
/// flips nothing (report->iterations counts the kept ones), then a flip-free relaxation that
/// inflates the faces limbs shrink to below double precision. Less conformal than FLASH.
Eigen::MatrixXd mean_value_spherical_map(const Mesh& mesh, const SphereMapOptions& options = {},
                                         ConformalSolveReport* report = nullptr);

/// The disk's fallback: Floater's mean value embedding with the boundary on the unit circle where
/// boundary-first flattening puts it (no boundary edge below report->boundary_floor of its
/// share by arc length: 0, 0.01, 0.1 or 1, the least that maps without flips), then moved
/// toward the harmonic extension of the same boundary (all the way, 1/2, 1/4 or 1/8:
/// report->harmonic_share) as far as no face flips. A bijection, less conformal than
/// boundary-first flattening where that does not fold.
Eigen::MatrixXd mean_value_disk_map(const Mesh& mesh, const DiskMapOptions& options = {},
                                    ConformalSolveReport* report = nullptr);

/// #V x 3 positions in the unit disk (z = 0), boundary on the unit circle.
Eigen::MatrixXd disk_conformal_map(const Mesh& mesh, const DiskMapOptions& options = {},
                                   ConformalSolveReport* report = nullptr);

/// Conformal quality of a parameterization `uv` (#V x 3, same connectivity) of `mesh`.
struct ConformalQuality {
  double mean_angle_error_deg = 0;  ///< mean |corner angle error|
  double p99_angle_error_deg = 0;   ///< 99th percentile
  double max_angle_error_deg = 0;
  int flipped_triangles = 0;    ///< orientation reversed (sphere: w.r.t. the outward normal)
  double mean_dilatation = 0;   ///< area-weighted quasi-conformal dilatation K = σ₁/σ₂ ≥ 1
  double area_log_std = 0;      ///< std of log(A_uv / A_mesh) after normalizing totals
  double max_radius_error = 0;  ///< sphere: max |‖v‖ − 1|; disk: boundary max ||v| − 1|
};

ConformalQuality conformal_quality(const Mesh& mesh, const Eigen::MatrixXd& uv, Domain domain);

/// Repairs flipped or numerically degenerate triangles: conformal maps of shapes with long
/// protrusions shrink their tips by factors double precision cannot hold (a tail's tip by
/// e^(−length/radius)), which folds triangles there. Each folded spot, grown by rings, is
/// re-embedded by a Tutte (uniform-weight) solve in a local chart with its rim fixed; that
/// gives up conformality only where it was already lost. `flipped_only`: spots are the
/// flipped faces alone, not the tiny ones too. Returns the vertices moved.
int untangle(const Mesh& mesh, Eigen::MatrixXd& uv, Domain domain, int max_rings = 12,
             bool flipped_only = false);

/// The last step of every map: throws SolverError (naming `what`) on non-finite positions,
/// untangles, and throws if flipped triangles remain. Returns the vertices untangle() moved.
int finish_embedding(const Mesh& mesh, Eigen::MatrixXd& uv, Domain domain, const std::string& what);

/// Signed orientation test per face: true if the face of uv is flipped.
int count_flips(const Mesh& mesh, const Eigen::MatrixXd& uv, Domain domain);

}  // namespace bonnet
