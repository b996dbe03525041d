#pragma once
// What the reconstruction stages are asked to reach, and what they report: the target h and
// face areas of dirac-reconstruct and the target areas of area-calibrate, read from the input's
// face fields or from the files named by flags; the one step that turns the flow's unset
// options (-1, 0) into the values it runs with; the manifests' figures.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mesh/io.h"
#include "mesh/mesh.h"
#include "recon/area_calibration.h"
#include "recon/dirac.h"

namespace bonnet {

/// Where the target h comes from, besides the domain's own face field "h".
struct DiracTargetFiles {
  std::string target_h;
  std::string target_surface;
};

/// The flags of DiracTargetFiles with their help: the one place they are described.
template <class F>
void for_each_option(DiracTargetFiles& o, F&& f) {
  f("target-h", o.target_h, "PLY with the target as face field h (default: the domain's own)");
  f("target-surface", o.target_surface,
    "a surface with the domain's connectivity: its h (and its area) are the target");
}

/// The target of one reconstruction, resolved from the domain's fields and the files.
struct DiracTarget {
  Eigen::VectorXd h;  ///< #F
  /// #F: the domain's face field target_area (cvt), else the target surface's face areas, else
  /// empty; their sum is the total area the result gets (unless given).
  Eigen::VectorXd face_areas;
  std::vector<std::string> files;  ///< the files read besides the domain
  /// h is of this very tessellation (--target-surface), not looked up from a tensor.
  bool own_tessellation = false;
  bool closed = false;          ///< the domain has no boundary (a sphere, not a disk)
  double compressed_share = 0;  ///< the share of flow_compressed_faces() of the domain
};

/// Reads the target for `domain` (read from `domain_path` with its face `fields`). Throws
/// InvalidInputError naming the file: face counts or connectivity differ, no h anywhere,
/// non-finite values.
DiracTarget resolve_dirac_target(const Mesh& domain, const MeshFields& fields,
                                 const std::string& domain_path, const DiracTargetFiles& files);

/// `options` as the flow runs them for `target`, the one place unset values are decided:
/// curvature_smoothing -1 becomes 0 for a target of the domain's own tessellation, 2 for a
/// tensor's target on a limb-free disk, else 1; density_step -1 becomes 2 for a tensor's target
/// on a limb-free disk, else 0 (the step's own t);
/// step_length -1 becomes 0.25 unsmoothed, 0.5 after the averaging (docs/design.md#spin-flow);
/// target_area 0 becomes the sum of the target's face areas (still 0 without them: the
/// domain's area is kept); target_face_areas are the target's; tolerance -1 becomes 5e-3 for
/// a tensor's target on a closed limb-free domain (whose last steps fit what no surface on the
/// mesh has: docs/design.md#spin-flow), else 1e-3.
DiracOptions resolve_options(DiracOptions options, const DiracTarget& target);

/// Where the target areas come from when not from the surface's own face field.
struct CalibrationTargetFiles {
  std::string target_areas;
};

/// The flags of CalibrationTargetFiles with their help: the one place they are described.
template <class F>
void for_each_option(CalibrationTargetFiles& o, F&& f) {
  f("target-areas", o.target_areas,
    "mesh whose face field target_area overrides the input's own (default: the input's "
    "target_area, forwarded from cvt, else equal areas)");
}

/// The target face areas of `input` (face `fields`, `face_count` faces): the mesh
/// `target_areas`' face field target_area when given, else the input's own, else empty
/// (equal areas). Throws InvalidInputError naming the file.
Eigen::VectorXd resolve_target_areas(const MeshFields& fields, const std::string& input,
                                     size_t face_count, const std::string& target_areas);

/// One progress line for a step.
std::string describe(const DiracStepReport& step);

/// The manifest's figures: the result, its steps, and `out` (the surface written).
nlohmann::json to_json(const DiracResult& r, const DiracOptions& options,
                       const Eigen::VectorXd& target_h, const Mesh& out);

/// The manifest's figures of an area calibration.
nlohmann::json to_json(const AreaCalibrationResult& r, const AreaCalibrationOptions& options);

}  // namespace bonnet
