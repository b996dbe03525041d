#include "recon/placement.h"

#include <cmath>

#include "core/errors.h"
#include "geometry/curvature.h"
#include "param/transfer.h"
#include "recon/dirac.h"

namespace bonnet {

Placement place_on_surface(const Mesh& domain, const Eigen::VectorXd& target_h,
                           const Eigen::VectorXd& target_areas, const Mesh& map,
                           const Mesh& surface) {
  const Eigen::Index F = static_cast<Eigen::Index>(domain.n_faces());
  if (target_h.size() != F || (target_areas.size() != 0 && target_areas.size() != F))
    throw InvalidInputError("place: the target h or areas do not match the domain's faces");
  Placement p;
  p.mesh = domain;
  set_vertex_matrix(p.mesh, carry_to_surface(map, surface, vertex_matrix(domain)));
  p.surface_h = mean_curvature_half_density(p.mesh);
  PlacementReport& r = p.report;
  r.willmore_target = willmore_energy(target_h);
  r.willmore_surface = willmore_energy(p.surface_h);
  r.relative_willmore = relative_willmore(target_h, p.surface_h);
  r.relative_willmore_smoothed = relative_willmore(smooth_half_density(p.mesh, target_h, 1),
                                                   smooth_half_density(p.mesh, p.surface_h, 1));
  if (target_areas.size() == F && target_areas.minCoeff() > 0) {
    const Eigen::VectorXd a = face_areas(p.mesh);
    const Eigen::ArrayXd l =
        (target_areas.array() / (a.array() * target_areas.sum() / a.sum())).log();
    r.area_log_std = std::sqrt((l - l.mean()).square().mean());
    r.has_target_areas = true;
  }
  return p;
}

}  // namespace bonnet
