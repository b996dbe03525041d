#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "../helpers.h"
#include "core/errors.h"
#include "eval/metrics.h"
#include "mesh/primitives.h"
#include "mesh/topology.h"

using namespace bonnet;

namespace {

// A folded near-sphere: the unit sphere displaced along its normal by 20 plane waves of
// wavelength 0.31 (about five edges at icosphere level 4), then stretched along z by
// `stretch`. Its second moments are equal to ~1 %, so it has no PCA frame, like the generated
// sulcal surfaces, and a 2 % stretch turns the frame arbitrarily, as a reconstruction's error
// does. `turn` rotates the icosphere before the displacement (the same surface, other
// vertices), and `renumber` reverses the vertex order, so that the connectivity differs too.
Mesh folded_sphere(const Eigen::Matrix3d& turn, bool renumber, double stretch = 1) {
  std::mt19937 gen(11);
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> phase(0, 2 * M_PI);
  Eigen::Vector3d dir[20];
  double shift[20];
  for (int i = 0; i < 20; ++i) {
    dir[i] = Eigen::Vector3d(n(gen), n(gen), n(gen)).normalized();
    shift[i] = phase(gen);
  }
  Mesh m = icosphere(4);
  for (auto v : m.vertices()) {
    const Eigen::Vector3d p = turn * to_eigen(m.point(v));
    double r = 1;
    for (int i = 0; i < 20; ++i) r += 0.012 * std::cos(20 * p.dot(dir[i]) + shift[i]);
    Eigen::Vector3d q = r * p;
    q.z() *= stretch;
    m.set_point(v, to_openmesh(q));
  }
  if (!renumber) return m;
  const Eigen::MatrixXd V = vertex_matrix(m).colwise().reverse();
  const Eigen::MatrixXi F = (static_cast<int>(V.rows()) - 1) - face_matrix(m).array();
  return mesh_from_matrices(V, F);
}

}  // namespace

TEST_CASE("evaluate: a folded near-sphere is aligned although it has no PCA frame", "[eval]") {
  // Before the uniform rotation grid, the 24 PCA-frame starts left ICP in fold-scale local
  // minima on such shapes: two of three sulcal round trips came out nearly three times worse
  // than their right alignment (docs/results.md).
  const Mesh a = folded_sphere(Eigen::Matrix3d::Identity(), false);
  const Mesh other = folded_sphere(test::random_rotation(2), true, 1.02);
  EvalOptions pca_only;
  pca_only.rotation_samples = 0;
  int pca_misses = 0;
  for (unsigned seed : {3u, 4u}) {
    const Mesh b = test::transformed(other, test::random_rotation(seed), {0.2, -0.4, 1}, 1.3);
    const ShapeMetrics m = evaluate_shapes(a, b);
    CHECK_FALSE(m.same_connectivity);
    CHECK(m.chamfer_l1 < 0.0025);  // the stretch
    CHECK(m.hausdorff < 0.01);
    if (evaluate_shapes(a, b, pca_only).chamfer_l1 > 3 * m.chamfer_l1) ++pca_misses;
  }
  CHECK(pca_misses == 2);  // the case needs the grid: the PCA starts alone miss it
}

TEST_CASE("evaluate: invariant to similarity, detects a mirror image", "[eval]") {
  const Mesh hand = test::remeshed("hand", 800);
  const Mesh moved = test::transformed(hand, test::random_rotation(3), {1, 2, 3}, 2.5);
  const ShapeMetrics same = evaluate_shapes(hand, moved);
  CHECK(same.same_connectivity);
  CHECK(same.chamfer_l1 < 1e-9);
  CHECK(same.relative_willmore < 1e-12);
  // Different connectivity: the rotation search and ICP find the rotation.
  const Mesh other =
      test::transformed(test::remeshed("hand", 600), test::random_rotation(5), {0, 1, 0}, 0.5);
  const ShapeMetrics diff = evaluate_shapes(hand, other);
  CHECK_FALSE(diff.same_connectivity);
  CHECK(diff.chamfer_l1 < 0.005);
  // A mirror image is not aligned away.
  Mesh mirror = hand;
  for (auto v : mirror.vertices()) {
    auto p = mirror.point(v);
    mirror.set_point(v, {-p[0], p[1], p[2]});
  }
  CHECK(evaluate_shapes(hand, mirror).chamfer_l1 > 0.01);
}

TEST_CASE("evaluate: the same surface tessellated unevenly evaluates as the same", "[eval]") {
  // Every face in one half of the hand split 1-to-3 at its centroid, twice: the surface is
  // exactly the same, the vertex distribution is not. With vertex-based RMS radius and PCA,
  // and 30 point-to-point ICP iterations, this pair and a cvt mesh placed on the very surface
  // it came from measured far from zero.
  const Mesh hand = test::remeshed("hand", 800);
  Eigen::MatrixXd V = vertex_matrix(hand);
  Eigen::MatrixXi F = face_matrix(hand);
  for (int round = 0; round < 2; ++round) {
    std::vector<Eigen::RowVector3i> faces;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Eigen::RowVector3d c = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
      if (c.x() < V.col(0).mean()) {
        faces.push_back(F.row(f));
        continue;
      }
      const int n = static_cast<int>(V.rows());
      V.conservativeResize(n + 1, 3);
      V.row(n) = c;
      for (int k = 0; k < 3; ++k) faces.push_back({F(f, k), F(f, (k + 1) % 3), n});
    }
    F.resize(static_cast<Eigen::Index>(faces.size()), 3);
    for (size_t f = 0; f < faces.size(); ++f) F.row(static_cast<Eigen::Index>(f)) = faces[f];
  }
  const Mesh uneven =
      test::transformed(mesh_from_matrices(V, F), test::random_rotation(7), {0.3, -1, 2}, 1.7);
  const ShapeMetrics m = evaluate_shapes(hand, uneven);
  CHECK_FALSE(m.same_connectivity);
  CHECK(m.scale == Approx(1 / 1.7).epsilon(1e-9));
  CHECK(m.chamfer_l1 < 1e-9);
  CHECK(m.hausdorff < 1e-8);
}

TEST_CASE("evaluate: options out of range are refused", "[eval]") {
  const Mesh m = icosphere(2);
  for (int k = 0; k < 3; ++k) {
    EvalOptions o;
    (k == 0 ? o.samples : k == 1 ? o.icp_iterations : o.rotation_samples) = -1;
    CHECK_THROWS_AS(evaluate_shapes(m, m, o), InvalidInputError);
  }
}
