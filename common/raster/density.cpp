#include "raster/density.h"

#include <cmath>

#include "geometry/quality.h"
#include "mesh/primitives.h"

namespace bonnet {

Eigen::MatrixXd values_on_domain(const Representation& rep, Eigen::MatrixXd P) {
  if (!is_sphere(rep))
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const double r = P.row(i).head<2>().norm();
      if (r > 1 - 1e-9) P.row(i).head<2>() *= (1 - 1e-9) / r;
      P(i, 2) = 0;
    }
  return lookup(rep, P);
}

Eigen::VectorXd log_density_on_domain(const Representation& rep, const Eigen::MatrixXd& P) {
  if (is_coords(rep))
    return Eigen::VectorXd::Constant(P.rows(), std::log(static_cast<double>(rep.vertex_count) /
                                                        (is_sphere(rep) ? 4 : 1) / M_PI));
  return values_on_domain(rep, P).col(1);
}

DensityGrid density_grid(const Representation& rep, double m) {
  using Vec3 = Eigen::Vector3d;
  const bool sphere = is_sphere(rep);
  const Mesh grid = sphere ? icosphere(5) : disk(96);
  const Eigen::MatrixXd GV = vertex_matrix(grid);
  const Eigen::MatrixXi GF = face_matrix(grid);
  Eigen::MatrixXd centres(GF.rows(), 3);
  Eigen::VectorXd area(GF.rows());
  for (Eigen::Index f = 0; f < GF.rows(); ++f) {
    const Vec3 a = GV.row(GF(f, 0)), b = GV.row(GF(f, 1)), c = GV.row(GF(f, 2));
    area[f] = triangle_area(a, b, c);
    Vec3 g = (a + b + c) / 3.0;
    centres.row(f) = (sphere ? Vec3(g.normalized()) : g).transpose();
  }
  area *= (sphere ? 4 * M_PI : M_PI) / area.sum();  // the flat faces under-cover the domain
  return {GV, GF,
          m * log_density_on_domain(rep, centres).array().exp().matrix().cwiseProduct(area)};
}

double expected_point_count(const Representation& rep, double density_scale) {
  return density_grid(rep, density_scale).expected.sum();
}

}  // namespace bonnet
