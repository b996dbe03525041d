#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>

#include "../helpers.h"
#include "geometry/curvature.h"
#include "mesh/primitives.h"
#include "mesh/topology.h"
#include "remesh/remesh.h"

using namespace bonnet;

namespace {
void check_acceptance(const std::string& name, int target) {
  INFO(name);
  const Mesh input = read_mesh(test::mesh_path(name));
  RemeshOptions opt;
  opt.target_vertices = target;
  const Mesh out = remesh(input, opt);
  const RemeshQuality q = evaluate_remesh(input, out);
  CHECK(std::abs(q.output_topology.vertices - target) <= 0.05 * target);
  CHECK(q.output_topology.genus == q.input_topology.genus);
  CHECK(q.output_topology.boundary_loops == q.input_topology.boundary_loops);
  CHECK(q.output_topology.components == 1);
  CHECK(q.triangles.fraction_min_angle_ge_20 >= 0.985);  // camel is the lowest (fold guard)
  CHECK(q.triangles.area_log_std <= 0.36);  // camel the highest: the fold guard costs uniformity
  CHECK(q.hausdorff_relative <= 0.012);
  // No new folds: edges bending more than 2.5 rad (tan θ/2 > 3) make h explode.
  auto sharp = [](const Mesh& m) {
    const Eigen::VectorXd t = dihedral_angles(m);
    return (t.array().abs() > 2.5).count();
  };
  CHECK(sharp(out) <= sharp(input));
}
}  // namespace

TEST_CASE("remesh: icosphere to a target count keeps the sphere", "[remesh]") {
  const Mesh in = icosphere(4, 2.0);
  RemeshOptions opt;
  opt.target_vertices = 1000;
  const Mesh out = remesh(in, opt);
  const RemeshQuality q = evaluate_remesh(in, out);
  CHECK(q.output_topology.vertices == 1000);
  CHECK(q.output_topology.genus == 0);
  CHECK(q.triangles.area_log_std < 0.1);
  CHECK(q.triangles.fraction_min_angle_ge_20 >= 0.99);
  for (auto v : out.vertices()) CHECK(out.point(v).norm() == Approx(2.0).epsilon(0.01));
}

TEST_CASE("remesh: deterministic", "[remesh]") {
  const Mesh in = read_mesh(test::mesh_path("hand"));
  RemeshOptions opt;
  opt.target_vertices = 600;
  const Mesh a = remesh(in, opt), b = remesh(in, opt);
  CHECK(vertex_matrix(a) == vertex_matrix(b));
  CHECK(face_matrix(a) == face_matrix(b));
}

TEST_CASE("remesh: rejects bad options", "[remesh]") {
  RemeshOptions opt;
  opt.target_vertices = 2;
  CHECK_THROWS(remesh(icosphere(1), opt));
}

TEST_CASE("remesh: higher genus keeps its genus (elephant, genus 3)", "[remesh][real]") {
  check_acceptance("elephant", 5000);
}

TEST_CASE("remesh: CAD models with straight creases leave no zero-area face", "[remesh][real]") {
  // Before the degenerate-face repair these four each had a face of zero area at these sizes,
  // which conformal-map (like every stage) refuses.
  for (const auto& [name, n] : std::vector<std::pair<std::string, int>>{
           {"cube_poly", 5000}, {"fandisk_large", 1000}, {"prim", 5000}, {"spool", 1000}}) {
    INFO(name << " at " << n);
    const Mesh& m = test::remeshed(name, n);
    const Eigen::MatrixXd V = vertex_matrix(m);
    const double diag = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
    const double smallest = face_areas(m).minCoeff();
    CHECK(smallest > 1e-12 * diag * diag);
    CHECK(topology(m).genus == topology(read_mesh(test::mesh_path(name))).genus);
  }
}

TEST_CASE("remesh: acceptance on CGAL real meshes at N = 5000", "[remesh][real]") {
  for (const char* name : {"cow", "bull", "camel", "homer", "armadillo", "hand", "triceratops",
                           "mushroom", "nefertiti"})
    check_acceptance(name, 5000);
}

TEST_CASE(
    "remesh: --pin-min-slot refuses pins in slots narrower than an edge, on closed "
    "surfaces only",
    "[remesh][real]") {
  // hand's pins between its fingers sit in slots narrower than an edge: refused, they leave
  // no sliver (the pinned remesh's smallest angle is under 5 degrees), at a bounded cost in
  // Hausdorff distance. A disk has no outside to test: its remesh is unchanged.
  RemeshOptions slot;
  slot.target_vertices = 5000;
  slot.pin_min_slot = 1;
  const Mesh hand = read_mesh(test::mesh_path("hand"));
  const RemeshQuality pinned = evaluate_remesh(hand, test::remeshed("hand", 5000));
  const RemeshQuality q = evaluate_remesh(hand, remesh(hand, slot));
  CHECK(pinned.triangles.min_angle_deg < 5);
  CHECK(q.triangles.min_angle_deg > 10);
  CHECK(q.hausdorff_relative <= 0.0125);
  CHECK(q.output_topology.vertices == 5000);
  const Mesh mushroom = read_mesh(test::mesh_path("mushroom"));
  slot.target_vertices = 1000;
  const Mesh a = remesh(mushroom, slot);
  slot.pin_min_slot = 0;
  CHECK(vertex_matrix(a) == vertex_matrix(remesh(mushroom, slot)));
}

namespace {
int count_ears(const Mesh& m) {
  int ears = 0;
  for (auto f : m.faces()) {
    int boundary_edges = 0;
    for (auto e : m.fe_range(f)) boundary_edges += m.is_boundary(e) ? 1 : 0;
    ears += boundary_edges >= 2 ? 1 : 0;
  }
  return ears;
}
}  // namespace

TEST_CASE("remesh: disks leave no ear (a face with two boundary edges)", "[remesh][real]") {
  // An ear's corners are consecutive boundary vertices, which the disk map puts on the
  // circle: a sliver where the flow's h blows up. Before the ear removal some teeth had one
  // or two at 5k, and their direct reconstruction was far off (docs/notes.md).
  std::vector<std::pair<std::string, int>> cases = {{test::mesh_path("mushroom"), 1000},
                                                    {test::mesh_path("nefertiti"), 3000}};
  const char* env = std::getenv("BONNET_TEETH");
  const std::string teeth = std::string(env ? env : BONNET_TEETH_DIR) + "/pnas/";
  if (std::filesystem::is_directory(teeth))
    for (const char* name : {"x03", "V09", "j14", "k17"})
      cases.push_back({teeth + name + ".off", 5000});
  else
    WARN("no teeth at " << teeth << " (set BONNET_TEETH to the teeth folder): only CGAL disks");
  for (const auto& [path, target] : cases) {
    INFO(path << " at " << target);
    RemeshOptions opt;
    opt.target_vertices = target;
    const Mesh out = remesh(read_mesh(path), opt);
    CHECK(count_ears(out) == 0);
    CHECK(topology(out).boundary_loops == 1);
    CHECK(std::abs(static_cast<int>(out.n_vertices()) - target) <= 0.05 * target);
  }
}
