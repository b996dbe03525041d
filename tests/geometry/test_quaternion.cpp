#include <catch2/catch.hpp>

#include <random>

#include "../helpers.h"
#include "geometry/quaternion.h"

using namespace bonnet;

using test::random_quaternion;

TEST_CASE("quaternion: Hamilton product rules", "[geometry]") {
  const Quaternion i(0, 1, 0, 0), j(0, 0, 1, 0), k(0, 0, 0, 1);
  CHECK((i * j).vector().isApprox(k.vector()));
  CHECK((j * k).vector().isApprox(i.vector()));
  CHECK((k * i).vector().isApprox(j.vector()));
  CHECK((i * i).vector().isApprox(Quaternion(-1, 0, 0, 0).vector()));
  CHECK((i * j * k).vector().isApprox(Quaternion(-1, 0, 0, 0).vector()));
}

TEST_CASE("quaternion: L(q)L(p) = L(qp), conj <-> transpose, L(q)p = qp", "[geometry]") {
  std::mt19937 g(7);
  for (int t = 0; t < 20; ++t) {
    const Quaternion q = random_quaternion(g), p = random_quaternion(g);
    CHECK((left_matrix(q) * left_matrix(p) - left_matrix(q * p)).norm() < 1e-12);
    CHECK((left_matrix(q.conj()) - left_matrix(q).transpose()).norm() < 1e-15);
    CHECK((left_matrix(q) * p.vector() - (q * p).vector()).norm() < 1e-12);
    CHECK((right_matrix(q) * p.vector() - (p * q).vector()).norm() < 1e-12);
    CHECK((right_matrix(q.conj()) - right_matrix(q).transpose()).norm() < 1e-15);
    // |q|² I = L(q)ᵀ L(q): left multiplication is a scaled rotation of R⁴.
    CHECK((left_matrix(q).transpose() * left_matrix(q) - q.norm2() * Eigen::Matrix4d::Identity())
              .norm() < 1e-12);
  }
}

TEST_CASE("quaternion: conjugation by a unit quaternion rotates imaginary vectors", "[geometry]") {
  const double a = 0.7;
  const Quaternion q(std::cos(a / 2), 0, 0, std::sin(a / 2));  // rotation by a about z
  const Quaternion v = Quaternion::imaginary({1, 0, 0});
  const Quaternion w = q * v * q.conj();
  CHECK(std::abs(w.a) < 1e-15);
  CHECK((w.im() - Eigen::Vector3d(std::cos(a), std::sin(a), 0)).norm() < 1e-15);
}
