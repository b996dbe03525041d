#include <catch2/catch.hpp>

#include <cmath>

#include "../helpers.h"
#include "geometry/curvature.h"
#include "mesh/primitives.h"
#include "mesh/topology.h"

using namespace bonnet;

TEST_CASE("curvature: fine icosphere has W within 1% of 4π and h > 0", "[geometry]") {
  const Mesh m = icosphere(5);  // 10242 vertices
  const Eigen::VectorXd h = mean_curvature_half_density(m);
  CHECK(h.minCoeff() > 0);
  CHECK(willmore_energy(h) == Approx(4 * M_PI).epsilon(0.01));
  // Σ_i H_i = 2·Σ_e H_e ≈ ∫ H dA with H = 1/r: 4πr for a sphere of radius r.
  const Mesh big = icosphere(5, 3.0);
  CHECK(face_mean_curvature(big).sum() == Approx(4 * M_PI * 3.0).epsilon(0.01));
}

TEST_CASE("curvature: areas of the unit icosphere sum to about 4π", "[geometry]") {
  const Mesh m = icosphere(5);
  CHECK(face_areas(m).sum() == Approx(4 * M_PI).epsilon(0.002));
  CHECK(vertex_areas(m).sum() == Approx(face_areas(m).sum()).epsilon(1e-12));
}

TEST_CASE("curvature: h is invariant under rotation, translation and uniform scaling",
          "[geometry]") {
  const Mesh cow = read_mesh(test::mesh_path("cow"));
  const Eigen::VectorXd h = mean_curvature_half_density(cow);
  for (unsigned seed : {1u, 2u, 3u}) {
    const Mesh moved = test::transformed(cow, test::random_rotation(seed),
                                         Eigen::Vector3d(seed, -2.0 * seed, 0.5), 0.1 + seed * 1.7);
    const Eigen::VectorXd h2 = mean_curvature_half_density(moved);
    CHECK((h2 - h).cwiseAbs().maxCoeff() < 1e-9 * (1 + h.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("curvature: h of a sphere does not depend on its radius, scales 1/√m with density",
          "[geometry]") {
  const Eigen::VectorXd h1 = mean_curvature_half_density(icosphere(4, 1.0));
  const Eigen::VectorXd h5 = mean_curvature_half_density(icosphere(4, 5.0));
  CHECK((h1 - h5).cwiseAbs().maxCoeff() < 1e-12);
  // One more subdivision multiplies the vertex density by m ≈ 4: h_i ≈ √A_i / r halves.
  const Eigen::VectorXd h_fine = mean_curvature_half_density(icosphere(5, 1.0));
  CHECK(h_fine.mean() / h1.mean() == Approx(0.5).epsilon(0.01));
  // W itself is resolution independent.
  CHECK(willmore_energy(h_fine) == Approx(willmore_energy(h1)).epsilon(0.01));
}

TEST_CASE("curvature: dihedral angle sign is positive where convex, negative where concave",
          "[geometry]") {
  // Fat torus (r > R/2): the outer equator is convex, the inner equator has H < 0 because
  // the concave curvature around the hole, 1/(R − r), beats the tube's 1/r.
  const Mesh t = torus(96, 48, 1.0, 0.7);
  const Eigen::VectorXd H = face_mean_curvature(t);
  double outer = 0, inner = 0;
  for (auto f : t.faces()) {
    const Eigen::Vector3d c = to_eigen(t.calc_face_centroid(f));
    const double rho = std::hypot(c[0], c[1]);
    if (rho > 1.6) outer += H[f.idx()];
    if (rho < 0.35) inner += H[f.idx()];
  }
  CHECK(outer > 0);
  CHECK(inner < 0);
  // ∫ H dA = 2π²R for a torus (H = (κ₁ + κ₂)/2).
  CHECK(H.sum() == Approx(2 * M_PI * M_PI * 1.0).epsilon(0.01));
}
