#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "../helpers.h"
#include "core/errors.h"
#include "eval/generation.h"
#include "mesh/primitives.h"

using namespace bonnet;

namespace {

// `m` turned by `R`, scaled by s and moved by t: the same surface in another pose.
Mesh posed(const Mesh& m, const Eigen::Matrix3d& R, double s, const Eigen::RowVector3d& t) {
  const Eigen::MatrixXd V = (vertex_matrix(m) * R.transpose() * s).rowwise() + t;
  return mesh_from_matrices(V, face_matrix(m));
}

// Points on a line: distances |x_i − x_j| as a stand-in for shape distances.
Eigen::MatrixXd line_distances(const std::vector<double>& a, const std::vector<double>& b) {
  Eigen::MatrixXd D(static_cast<Eigen::Index>(a.size()), static_cast<Eigen::Index>(b.size()));
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j)
      D(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = std::abs(a[i] - b[j]);
  return D;
}

}  // namespace

TEST_CASE("generation scores: a copy of the reference covers it, one shape does not", "[eval]") {
  // Two classes on a line: a near 0, b near 10.
  const std::vector<double> ref = {0, 0.1, 0.2, 0.3, 10, 10.1, 10.2, 10.3};
  const std::vector<int> labels = {0, 0, 0, 0, 1, 1, 1, 1};
  const std::vector<std::string> classes = {"a", "b"};
  std::vector<double> near_copy;
  for (double x : ref) near_copy.push_back(x + 0.01);
  const GenerationScores good =
      judge_generation(line_distances(near_copy, ref), line_distances(ref, ref),
                       line_distances(near_copy, near_copy), labels, classes, 3);
  CHECK(good.coverage == 1);
  CHECK(good.mmd == Approx(0.01));
  CHECK(good.class_mix.at("a") == Approx(0.5));
  CHECK(good.one_nna <= 0.5);  // each shape's nearest is its twin from the other set
  const std::vector<double> collapsed(8, 20);  // every sample one shape, beyond class b
  const GenerationScores bad =
      judge_generation(line_distances(collapsed, ref), line_distances(ref, ref),
                       line_distances(collapsed, collapsed), labels, classes, 3);
  CHECK(bad.coverage == Approx(1.0 / 8));
  CHECK(bad.class_mix.at("b") == Approx(1));
  CHECK(bad.one_nna == 1);  // the samples are each other's nearest, the references likewise
  CHECK(bad.mmd > 5);
}

TEST_CASE("pairwise Chamfer: pose-free, symmetric, deterministic for any thread count",
          "[eval][real]") {
  const Mesh cow = read_mesh(test::mesh_path("cow")), bull = read_mesh(test::mesh_path("bull"));
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const std::vector<Mesh> meshes = {cow, posed(cow, R, 3.5, {1, -2, 0.5}), bull, icosphere(3)};
  SetChamferOptions o;
  o.threads = 1;
  const Eigen::MatrixXd D = pairwise_chamfer(meshes, o);
  o.threads = 3;
  CHECK(pairwise_chamfer(meshes, o) == D);
  CHECK(D.isApprox(D.transpose()));
  CHECK(D.diagonal().isZero());
  // Units of the RMS radius: the same surface in another pose is (nearly) at distance 0, cow
  // from bull and both from a sphere much farther.
  CHECK(D(0, 1) < 1e-3);
  CHECK(D(0, 2) > 0.05);
  CHECK(D(0, 3) > D(0, 2));
  CHECK(D(2, 3) > D(0, 2));
  // The cross distances are the same pairs, aligned the same way round.
  const Eigen::MatrixXd C = cross_chamfer({meshes[0], meshes[1]}, {meshes[2], meshes[3]}, o);
  CHECK(C == D.topRightCorner(2, 2));
}

TEST_CASE("generated meshes: the references' classes by name, too few refused", "[eval]") {
  const Mesh s = icosphere(2);
  SetChamferOptions o;
  CHECK_THROWS_AS(judge_generated_meshes({s}, {s, s}, {"a_000", "b_000"}, o), InvalidInputError);
  CHECK_THROWS_AS(judge_generated_meshes({s, s}, {s, s}, {"a_000", "a_001"}, o), InvalidInputError);
}
