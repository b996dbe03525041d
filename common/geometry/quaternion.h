#pragma once
// Quaternions q = a + bi + cj + dk (docs/design.md#quaternions). Vectors of R³ are imaginary
// quaternions.
#include <cmath>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace bonnet {

struct Quaternion {
  double a = 0, b = 0, c = 0, d = 0;

  Quaternion() = default;
  Quaternion(double a_, double b_, double c_, double d_) : a(a_), b(b_), c(c_), d(d_) {}
  /// The imaginary quaternion of a vector of R³.
  static Quaternion imaginary(const Eigen::Vector3d& v) { return {0, v[0], v[1], v[2]}; }
  static Quaternion real(double r) { return {r, 0, 0, 0}; }
  static Quaternion from_vector(const Eigen::Vector4d& v) { return {v[0], v[1], v[2], v[3]}; }

  Eigen::Vector3d im() const { return {b, c, d}; }
  Eigen::Vector4d vector() const { return {a, b, c, d}; }
  Quaternion conj() const { return {a, -b, -c, -d}; }
  double norm2() const { return a * a + b * b + c * c + d * d; }
  double norm() const { return std::sqrt(norm2()); }

  friend Quaternion operator*(const Quaternion& p, const Quaternion& q) {
    return {p.a * q.a - p.b * q.b - p.c * q.c - p.d * q.d,
            p.a * q.b + p.b * q.a + p.c * q.d - p.d * q.c,
            p.a * q.c - p.b * q.d + p.c * q.a + p.d * q.b,
            p.a * q.d + p.b * q.c - p.c * q.b + p.d * q.a};
  }
  friend Quaternion operator+(const Quaternion& p, const Quaternion& q) {
    return {p.a + q.a, p.b + q.b, p.c + q.c, p.d + q.d};
  }
  friend Quaternion operator-(const Quaternion& p, const Quaternion& q) {
    return {p.a - q.a, p.b - q.b, p.c - q.c, p.d - q.d};
  }
  friend Quaternion operator*(double s, const Quaternion& q) {
    return {s * q.a, s * q.b, s * q.c, s * q.d};
  }
};

/// Real 4x4 matrix of left multiplication, L(q)·vec(p) = vec(q·p):
///   [ a -b -c -d ]
///   [ b  a -d  c ]
///   [ c  d  a -b ]
///   [ d -c  b  a ]
/// (the paper prints +d in the first row, a typo). L(conj q) = L(q)ᵀ.
inline Eigen::Matrix4d left_matrix(const Quaternion& q) {
  Eigen::Matrix4d m;
  m << q.a, -q.b, -q.c, -q.d,  //
      q.b, q.a, -q.d, q.c,     //
      q.c, q.d, q.a, -q.b,     //
      q.d, -q.c, q.b, q.a;
  return m;
}

/// Real 4x4 matrix of right multiplication, R(q)·vec(p) = vec(p·q).
inline Eigen::Matrix4d right_matrix(const Quaternion& q) {
  Eigen::Matrix4d m;
  m << q.a, -q.b, -q.c, -q.d,  //
      q.b, q.a, q.d, -q.c,     //
      q.c, -q.d, q.a, q.b,     //
      q.d, q.c, -q.b, q.a;
  return m;
}

/// A uniform number in [0, 1) from the generator's top 53 bits: the same on every platform
/// (std's distributions are not).
inline double uniform01(std::mt19937_64& gen) {
  return static_cast<double>(gen() >> 11) * 0x1.0p-53;
}

/// A rotation drawn uniformly from SO(3): Shoemake's unit quaternion from three uniforms.
inline Eigen::Matrix3d random_rotation(std::mt19937_64& gen) {
  const double u1 = uniform01(gen), u2 = 2 * M_PI * uniform01(gen), u3 = 2 * M_PI * uniform01(gen);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3))
      .toRotationMatrix();
}

}  // namespace bonnet
