#pragma once
// What a round trip's domain mesh asks of the flow, against what the surface itself has there:
// the domain mesh (a cvt output) carried onto the surface through the surface's aligned map,
// and its target h and areas compared with the placed mesh's own (docs/stages/place.md).
#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bonnet {

struct PlacementReport {
  double willmore_target = 0;   ///< W of the domain's target h
  double willmore_surface = 0;  ///< W of the placed mesh's own h
  /// r.W/W of the target h against the placed mesh's h, unsmoothed and after one round of
  /// smooth_half_density (what the flow compares for a target from a tensor)
  double relative_willmore = 0, relative_willmore_smoothed = 0;
  /// std of log(target area / placed area) over the faces, the placed areas scaled to the
  /// targets' total (0 without target areas)
  double area_log_std = 0;
  bool has_target_areas = false;
};

struct Placement {
  Mesh mesh;                  ///< the domain's connectivity on the surface
  Eigen::VectorXd surface_h;  ///< its own half-density (#F)
  PlacementReport report;
};

/// Carries `domain` (on the unit sphere or the unit disk) onto `surface` through `map` (the
/// surface's aligned map: its connectivity on the same domain) and compares. target_h (#F of
/// domain) is what the flow would be given; target_areas (#F or empty) what calibration would.
/// \throw InvalidInputError when map and surface differ in connectivity or sizes mismatch.
Placement place_on_surface(const Mesh& domain, const Eigen::VectorXd& target_h,
                           const Eigen::VectorXd& target_areas, const Mesh& map,
                           const Mesh& surface);

}  // namespace bonnet
