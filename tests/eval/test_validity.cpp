#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "eval/validity.h"
#include "mesh/primitives.h"
#include "mesh/topology.h"

using namespace bonnet;

TEST_CASE("validity: a sphere and a disk pass; each broken property fails by name", "[eval]") {
  const Mesh sphere = icosphere(3);
  const MeshValidity s = check_validity(sphere);
  CHECK(s.valid);
  CHECK(s.reason.empty());
  CHECK(s.self_intersections == 0);
  // Volume of the inscribed polyhedron over diag³ = (4π/3) / (2√3)³, to its faceting.
  CHECK(s.volume == Approx(4 * M_PI / 3 / std::pow(2 * std::sqrt(3.0), 3)).epsilon(0.02));

  const MeshValidity d = check_validity(disk(6));
  CHECK(d.valid);
  CHECK(d.boundary_loops == 1);
  CHECK_FALSE(check_validity(disk(6), 0).valid);
  CHECK(check_validity(disk(6), 0).reason == "1 boundary loops");

  // One vertex pushed through the far side: its faces cross the opposite ones.
  Mesh poked = sphere;
  const auto v0 = *poked.vertices_begin();
  poked.set_point(v0, -1.5 * poked.point(v0));
  const MeshValidity p = check_validity(poked);
  CHECK_FALSE(p.valid);
  CHECK(p.self_intersections > 0);
  CHECK(p.reason.find("self-intersecting") != std::string::npos);

  // Faces turned inside out: the volume is negative, nothing crosses.
  Eigen::MatrixXi F = face_matrix(sphere);
  F.col(1).swap(F.col(2));
  const MeshValidity inv = check_validity(mesh_from_matrices(vertex_matrix(sphere), F));
  CHECK(inv.self_intersections == 0);
  CHECK(inv.volume < 0);
  CHECK(inv.reason == "non-positive volume (inside out?)");

  Mesh nan = sphere;
  nan.set_point(v0, {std::numeric_limits<double>::quiet_NaN(), 0, 0});
  CHECK(check_validity(nan).reason == "non-finite coordinates");

  const MeshValidity t = check_validity(torus(24, 12));
  CHECK(t.genus == 1);
  CHECK(t.reason == "genus 1");
}
