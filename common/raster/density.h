#pragma once
// The density channel over the whole domain: the vertex count a tensor stands for and the fine
// integration mesh cvt seeds its points on (docs/design.md#cvt). Here rather than in recon/ so
// that sample, which reports each generated tensor's vertex count, need not reach up to cvt.
#include <Eigen/Core>

#include "raster/representation.h"

namespace bonnet {

/// The channels of `rep` at domain points: P is #P x 3, unit vectors on the sphere; on the disk
/// each point is pulled inside the unit circle and onto z = 0 first. Returns #P x channels.
Eigen::MatrixXd values_on_domain(const Representation& rep, Eigen::MatrixXd P);

/// log 𝔡 at domain points (#P). A coordinate tensor has no density channel: the constant of a
/// uniform density with the tensor's vertex count.
Eigen::VectorXd log_density_on_domain(const Representation& rep, const Eigen::MatrixXd& P);

/// A fine mesh of the domain (icosphere level 5, a 96-ring disk) with m·𝔡·Ã per face, the
/// number of points each face is expected to hold (Ã: the face's share of the domain's area).
struct DensityGrid {
  Eigen::MatrixXd vertices;  ///< #V x 3
  Eigen::MatrixXi faces;     ///< #F x 3
  Eigen::VectorXd expected;  ///< #F
};
DensityGrid density_grid(const Representation& rep, double density_scale = 1.0);

/// m·∫𝔡 dA over the domain: the number of points the CVT of `rep` will have (for a
/// coordinate tensor, its vertex count).
double expected_point_count(const Representation& rep, double density_scale = 1.0);

}  // namespace bonnet
