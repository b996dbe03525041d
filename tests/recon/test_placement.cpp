#include <catch2/catch.hpp>

#include "../helpers.h"
#include "core/errors.h"
#include "geometry/curvature.h"
#include "mesh/primitives.h"
#include "param/transfer.h"
#include "recon/placement.h"

using namespace bonnet;

namespace {
// The level-3 icosphere as a map and its stretch x -> (2x, y, z/2) as the surface.
Mesh stretched(const Mesh& m) {
  Eigen::MatrixXd V = vertex_matrix(m);
  V.col(0) *= 2;
  V.col(2) *= 0.5;
  return mesh_from_matrices(V, face_matrix(m));
}
}  // namespace

TEST_CASE("place: domain points are carried through the map's faces", "[recon]") {
  const Mesh map = icosphere(3), surface = stretched(map);
  const Eigen::MatrixXd D = vertex_matrix(map), S = vertex_matrix(surface);
  const Eigen::MatrixXi F = face_matrix(map);
  // The map's own vertices land on the surface's, its face centroids on the surface's.
  CHECK((carry_to_surface(map, surface, D) - S).cwiseAbs().maxCoeff() < 1e-12);
  Eigen::MatrixXd C(F.rows(), 3), SC(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    C.row(f) = (D.row(F(f, 0)) + D.row(F(f, 1)) + D.row(F(f, 2))) / 3;
    SC.row(f) = (S.row(F(f, 0)) + S.row(F(f, 1)) + S.row(F(f, 2))) / 3;
  }
  CHECK((carry_to_surface(map, surface, C) - SC).cwiseAbs().maxCoeff() < 1e-12);
  // Points on the sphere between vertices: on the stretched chordal surface, within the
  // sphere's bulge over a level-3 face times the stretch.
  const Mesh fine = icosphere(5);
  const Eigen::MatrixXd P = carry_to_surface(map, surface, vertex_matrix(fine));
  const Eigen::ArrayXd r =
      (P.col(0).array() / 2).square() + P.col(1).array().square() + (P.col(2).array() * 2).square();
  CHECK(r.maxCoeff() < 1 + 1e-12);
  CHECK(r.minCoeff() > 0.97);
  CHECK_THROWS_AS(carry_to_surface(map, icosphere(2), D), InvalidInputError);
}

TEST_CASE("place: a target equal to the placed mesh's own h and areas reports zero", "[recon]") {
  const Mesh map = icosphere(3), surface = stretched(map), domain = icosphere(4);
  const Mesh placed = mesh_from_matrices(carry_to_surface(map, surface, vertex_matrix(domain)),
                                         face_matrix(domain));
  const Eigen::VectorXd h = mean_curvature_half_density(placed), a = face_areas(placed);
  Placement p = place_on_surface(domain, h, 3 * a, map, surface);
  CHECK(p.report.relative_willmore < 1e-24);
  CHECK(p.report.relative_willmore_smoothed < 1e-24);
  CHECK(p.report.area_log_std < 1e-12);
  CHECK(p.report.has_target_areas);
  CHECK(p.report.willmore_surface == Approx(willmore_energy(h)));
  // A target that is off by 10 % everywhere: r.W/W = 0.01, whatever the smoothing.
  p = place_on_surface(domain, 1.1 * h, Eigen::VectorXd(), map, surface);
  CHECK(p.report.relative_willmore == Approx(0.01).epsilon(1e-9));
  CHECK(p.report.relative_willmore_smoothed == Approx(0.01).epsilon(1e-9));
  CHECK_FALSE(p.report.has_target_areas);
  CHECK_THROWS_AS(place_on_surface(domain, h.head(10), Eigen::VectorXd(), map, surface),
                  InvalidInputError);
}
