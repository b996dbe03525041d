#include "eval/rigid.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace bonnet {

using Vec3 = Eigen::Vector3d;

// ∫ x xᵀ dA / ∫ dA over the triangles (X centred), exact per triangle:
// ∫_T x xᵀ dA = A/12 (s sᵀ + a aᵀ + b bᵀ + c cᵀ), s = a + b + c. Surface integrals rather
// than vertex sums, so that the scale and the PCA frame do not depend on how the surface is
// tessellated (a cvt mesh has other vertex densities than the remesh it is compared with).
Eigen::Matrix3d surface_second_moment(const Eigen::MatrixXd& X, const Eigen::MatrixXi& F) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  double area = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Vec3 a = X.row(F(f, 0)), b = X.row(F(f, 1)), c = X.row(F(f, 2));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    const Vec3 s = a + b + c;
    M += A / 12 * (s * s.transpose() + a * a.transpose() + b * b.transpose() + c * c.transpose());
    area += A;
  }
  return M / area;
}

// Rotation R (no reflection) minimizing Σ |R x_i − y_i|².
Eigen::Matrix3d best_rotation(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(Y.transpose() * X,
                                        Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

namespace {
Eigen::Matrix3d pca_frame(const Eigen::Matrix3d& second_moment) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(second_moment);
  Eigen::Matrix3d E = es.eigenvectors();
  if (E.determinant() < 0) E.col(0) *= -1;
  return E;
}
}  // namespace

std::vector<Eigen::Matrix3d> pca_frame_rotations(const Eigen::Matrix3d& MA,
                                                 const Eigen::Matrix3d& MB) {
  std::vector<Eigen::Matrix3d> out;
  const Eigen::Matrix3d FA = pca_frame(MA), FB = pca_frame(MB);
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
      for (int k = 0; k < 3; ++k) P(p[k], k) = (signs >> k & 1) ? -1 : 1;
      if (P.determinant() > 0) out.push_back(FA * P * FB.transpose());
    }
  return out;
}

// n rotations spread uniformly over SO(3): the super-Fibonacci spiral on the unit quaternions
// (Alexa, "Super-Fibonacci spirals", CVPR 2022). Deterministic, no seed.
std::vector<Eigen::Matrix3d> uniform_rotations(int n) {
  const double phi = std::sqrt(2.0), psi = 1.533751168755204288118041;  // ψ⁴ = ψ + 4
  std::vector<Eigen::Matrix3d> out;
  out.reserve(static_cast<size_t>(std::max(0, n)));
  for (int i = 0; i < n; ++i) {
    const double s = i + 0.5, r = std::sqrt(s / n), R = std::sqrt(1 - s / n);
    const double alpha = 2 * M_PI * s / phi, beta = 2 * M_PI * s / psi;
    out.push_back(Eigen::Quaterniond(r * std::sin(alpha), r * std::cos(alpha), R * std::sin(beta),
                                     R * std::cos(beta))
                      .normalized()
                      .toRotationMatrix());
  }
  return out;
}

// Every `count`-th row of P, about `count` of them.
Eigen::MatrixXd subsample(const Eigen::MatrixXd& P, Eigen::Index count) {
  const Eigen::Index stride =
      std::max<Eigen::Index>(1, P.rows() / std::max<Eigen::Index>(1, count));
  Eigen::MatrixXd S((P.rows() + stride - 1) / stride, 3);
  for (Eigen::Index i = 0, k = 0; i < P.rows(); i += stride) S.row(k++) = P.row(i);
  return S;
}

}  // namespace bonnet
