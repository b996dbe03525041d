#include <catch2/catch.hpp>

#include <random>

#include "../helpers.h"
#include "core/errors.h"
#include "geometry/quality.h"
#include "geometry/triangle_tree.h"
#include "mesh/primitives.h"
#include "mesh/topology.h"

using namespace bonnet;

TEST_CASE("triangle tree: closest point equals brute force on a real mesh", "[geometry]") {
  const Mesh cow = read_mesh(test::mesh_path("cow"));
  const Eigen::MatrixXd V = vertex_matrix(cow);
  const Eigen::MatrixXi F = face_matrix(cow);
  const TriangleTree tree(V, F);
  std::mt19937 g(3);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (int t = 0; t < 200; ++t) {
    const Eigen::Vector3d p(u(g), u(g), u(g));
    double best = 1e300;
    for (int f = 0; f < F.rows(); ++f)
      best = std::min(
          best, (closest_point_on_triangle(p, V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))) - p)
                    .squaredNorm());
    CHECK(tree.closest(p).squared_distance == Approx(best).margin(1e-15));
  }
}

TEST_CASE("surface distance: concentric spheres are their radius difference apart", "[geometry]") {
  const Mesh a = icosphere(4, 1.0), b = icosphere(4, 1.1);
  const SurfaceDistance d = surface_distance(a, b, 0.05);
  // Flat faces sit inside the sphere by at most the sagitta; the distance is ~0.1.
  CHECK(d.hausdorff() == Approx(0.1).margin(0.005));
  CHECK(d.a_to_b_mean == Approx(0.1).margin(0.005));
}

TEST_CASE("compressed face share: faces whose domain share is under 1 % of their surface share",
          "[geometry]") {
  // Relative to the means: ten faces of equal surface area, one of them 1000x smaller on the
  // domain (1e-3 / mean 0.8021), one 50x (0.02 / 0.8021 = 2.5 % of its surface share).
  Eigen::VectorXd surface = Eigen::VectorXd::Ones(10), domain = Eigen::VectorXd::Ones(10);
  domain[3] = 1e-3;
  domain[7] = 0.02;
  CHECK(compressed_face_share(domain, surface) == Approx(0.1));
  CHECK(compressed_face_share(domain, surface, 0.05) == Approx(0.2));
  CHECK(compressed_face_share(surface, surface) == 0);
  CHECK_THROWS_AS(compressed_face_share(domain, Eigen::VectorXd::Ones(9)), InvalidInputError);
}
