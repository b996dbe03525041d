#pragma once
// Stage-level entry points of `conformal-map` and `align`: options, validation of the
// inputs, and the figures their manifests report.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mesh/mesh.h"
#include "param/conformal_map.h"
#include "param/mobius.h"

namespace bonnet {

struct ParameterizeOptions {
  std::string domain = "auto";
  std::string method = "flash";
  std::string fallback = "cmcf,mean-value";
  SphereMapOptions sphere;
  DiskMapOptions disk;
  int cmcf_steps = 40;
  double cmcf_step = 0.1;
};

/// The flags of ParameterizeOptions with their help: the one place they are described.
template <class F>
void for_each_option(ParameterizeOptions& o, F&& f) {
  f("domain", o.domain, "auto | sphere | disk (auto: from the topology)");
  f("method", o.method, "sphere: flash | cmcf | mean-value; disk: bff");
  f("fallback", o.fallback,
    "sphere: the methods tried in turn when the first fails (comma-separated cmcf, "
    "mean-value; none)");
  f("laplacian", o.sphere.laplacian,
    "sphere (flash, mean-value): intrinsic-delaunay (weights >= 0) | cotan (the mesh's own)");
  f("correction-passes", o.sphere.correction_passes,
    "flash: hemisphere re-solves after the punctured solve (alternating)");
  f("overlap", o.sphere.overlap,
    "flash: each re-solved cap is {s z > -overlap}, so the alternating corrections converge");
  f("disk-iterations", o.disk.max_iterations, "bff: boundary-curvature fixed-point iterations");
  f("cmcf-steps", o.cmcf_steps, "cmcf: implicit flow steps");
  f("cmcf-step", o.cmcf_step, "cmcf: time step (surface normalized to area 4 pi)");
}

struct Parameterization {
  Domain domain = Domain::kSphere;
  Eigen::MatrixXd uv;  ///< #V x 3
  ConformalSolveReport solve;
  ConformalQuality quality;
  std::string method;           ///< the method that produced uv
  std::string fallback_reason;  ///< why the requested method(s) failed ("; "-joined), or empty
};

/// Conformal map of `mesh` onto its canonical domain. `path` names the input in errors.
/// Throws TopologyError for genus ≠ 0 or several boundary loops, InvalidInputError for a
/// domain that contradicts the topology or an unknown method, SolverError on solver failure.
Parameterization parameterize(const Mesh& mesh, const ParameterizeOptions& options,
                              const std::string& path);

/// Conformalized mean curvature flow (Kazhdan, Solomon, Ben-Chen 2012) then projection to the
/// sphere: (M_t + δ L₀) x_{t+1} = M_t x_t with the initial cotan stiffness L₀.
Eigen::MatrixXd cmcf_spherical_map(const Mesh& mesh, int steps, double step,
                                   ConformalSolveReport* report);

nlohmann::json to_json(const ConformalQuality& q);

// ---- align ----------------------------------------------------------------------------

/// What fixes the rotation canonical centering leaves free: nothing, or the moment frame
/// (moment_frame in param/mobius.h) of the surface's area or of its Willmore energy.
enum class AlignRotation { kFree, kMoments, kWillmore };
NLOHMANN_JSON_SERIALIZE_ENUM(AlignRotation, {{AlignRotation::kFree, "free"},
                                             {AlignRotation::kMoments, "moments"},
                                             {AlignRotation::kWillmore, "willmore"}})

struct AlignOptions {
  std::string mode = "canonical";
  std::string landmarks;
  std::string reference;
  AlignRotation rotation = AlignRotation::kFree;
  CenteringOptions centering;
};

/// The flags of AlignOptions with their help: the one place they are described.
template <class F>
void for_each_option(AlignOptions& o, F&& f) {
  f("mode", o.mode, "canonical | landmarks | none");
  f("landmarks", o.landmarks, "landmarks: JSON file (schemas/landmarks.schema.json)");
  f("reference", o.reference,
    "canonical: aligned reference PLY (face field h) to register the rotation to");
  f("rotation", o.rotation,
    "canonical: free (left as the map has it) | moments (the principal axes of the surface's "
    "area on the domain, signed by its third moments) | willmore (the same for its Willmore "
    "energy H²dA)");
  f("tolerance", o.centering.tolerance, "canonical: stop centering when |mu| is below this");
}

/// Landmarks from JSON: {"vertices": [i, j, k]} or {"points": [[x, y, z], ...]} (points on
/// the surface, snapped to the nearest surface vertex). See schemas/landmarks.schema.json.
std::vector<int> read_landmarks(const std::string& path, const Mesh& surface);

/// Checks that `param` is a parameterization of `surface` (same connectivity) lying on the
/// unit sphere / in the unit disk; returns its domain. Throws InvalidInputError naming the file.
Domain check_parameterization(const Mesh& param, const Mesh& surface, const std::string& param_path,
                              const std::string& surface_path);

struct AlignResult {
  Eigen::MatrixXd uv;
  Eigen::VectorXd h;  ///< half-density of the surface per face (written beside the result)
  nlohmann::json report;
};

AlignResult align_parameterization(const Mesh& param, const Mesh& surface, Domain domain,
                                   const AlignOptions& options);

}  // namespace bonnet
