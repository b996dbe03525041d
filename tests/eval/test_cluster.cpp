#include <catch2/catch.hpp>

#include "core/errors.h"
#include "eval/cluster.h"

using namespace bonnet;

TEST_CASE("silhouette: a hand-computed case, separated and mixed classes", "[eval]") {
  // 1D points 0, 1 (class 0) and 4 (class 1): s(0) = (4 - 1)/4, s(1) = (3 - 1)/3, s(4) = 0
  // (alone in its class).
  Eigen::MatrixXd X(3, 1);
  X << 0, 1, 4;
  CHECK(silhouette_score(X, {0, 0, 1}) == Approx((0.75 + 2.0 / 3.0 + 0.0) / 3).epsilon(1e-12));

  // Two tight clusters far apart score near 1; the same points with alternating labels score
  // below 0.
  Eigen::MatrixXd Y(8, 2);
  for (int i = 0; i < 4; ++i) {
    Y.row(i) << 0.01 * i, 0.02 * (i % 2);
    Y.row(4 + i) << 10 + 0.01 * i, 0.02 * (i % 3);
  }
  CHECK(silhouette_score(Y, {0, 0, 0, 0, 1, 1, 1, 1}) > 0.99);
  CHECK(silhouette_score(Y, {0, 1, 0, 1, 0, 1, 0, 1}) < 0);
  CHECK_THROWS_AS(silhouette_score(Y, {0, 0, 0, 0, 0, 0, 0, 0}), InvalidInputError);
  CHECK_THROWS_AS(silhouette_score(Y, {0, 1}), InvalidInputError);
}

TEST_CASE("separation: k-NN accuracy, linear probe and channel histograms", "[eval]") {
  // Two Gaussian-free, deterministic clusters in 3D plus one mislabelled point.
  Eigen::MatrixXd X(12, 3);
  std::vector<int> labels;
  for (int i = 0; i < 12; ++i) {
    const int c = i < 6 ? 0 : 1;
    X.row(i) << 5 * c + 0.1 * (i % 3), 0.2 * (i % 2), -0.1 * (i % 4);
    labels.push_back(c);
  }
  CHECK(knn_accuracy(X, labels, 5) == 1.0);
  CHECK(linear_probe_accuracy(X, labels) == 1.0);
  std::vector<int> wrong = labels;
  wrong[0] = 1;  // its 5 neighbours all say 0
  CHECK(knn_accuracy(X, wrong, 5) == Approx(11.0 / 12.0));
  // Labels unrelated to the points: k-NN at or below chance on alternating labels.
  std::vector<int> alternating;
  for (int i = 0; i < 12; ++i) alternating.push_back(i % 2);
  CHECK(knn_accuracy(X, alternating, 5) <= 0.5);
  // The probe separates classes along a direction k-NN's distances swamp: class by the sign of
  // a small coordinate beside a large, uninformative one.
  Eigen::MatrixXd Y(40, 2);
  std::vector<int> side;
  for (int i = 0; i < 40; ++i) {
    Y.row(i) << 100.0 * std::sin(1.7 * i), (i % 2 ? 1 : -1) * (0.5 + 0.01 * i);
    side.push_back(i % 2);
  }
  CHECK(linear_probe_accuracy(Y, side) == 1.0);
  CHECK(knn_accuracy(Y, side, 5) < 0.9);
  const Separation s = separation(X, labels, 3);
  CHECK(s.k == 3);
  CHECK(s.silhouette > 0.9);

  // Histograms: [N = 2, F = 1, C = 2, 2, 2] items; item 0 low in channel 0, item 1 high.
  const std::vector<int64_t> shape = {2, 1, 2, 2, 2};
  std::vector<float> data = {0, 0, 0, 0, 5, 5, 5, 5,   // item 0: channel 0 = 0, channel 1 = 5
                             1, 1, 1, 1, 5, 5, 5, 5};  // item 1: channel 0 = 1
  const Eigen::MatrixXd H = channel_histograms(shape, data, 1, 4);
  REQUIRE(H.rows() == 2);
  REQUIRE(H.cols() == 8);
  CHECK(H.row(0).head(4).sum() == Approx(1));
  CHECK(H(0, 0) == Approx(1));                  // the lowest bin
  CHECK(H(1, 3) == Approx(1));                  // the highest bin
  CHECK(H.row(0).tail(4) == H.row(1).tail(4));  // channel 1 equal
  CHECK_THROWS_AS(channel_histograms(shape, data, 4, 4), InvalidInputError);
}

TEST_CASE("pca_plane: the two leading directions, their shares and the sign rule", "[eval]") {
  // Points at 3 cos t, 2 sin t and ±1 along three orthonormal directions a, b, c of R^4 (plus
  // an offset the centring removes): variances 4.5 : 2 : 1, so PC1 = a and PC2 = b up to
  // sign, with shares 3/5 and 4/15.
  const Eigen::Vector4d a = Eigen::Vector4d(1, 1, 0, 0).normalized();
  const Eigen::Vector4d b = Eigen::Vector4d(1, -1, 0, 1).normalized();
  const Eigen::Vector4d c = a.cross3(b).normalized();
  const Eigen::Vector4d offset(5, -2, 7, 1);
  auto cloud = [&](int n) {
    Eigen::MatrixXd X(n, 4);
    for (int i = 0; i < n; ++i) {
      const double t = 2 * M_PI * i / n;  // coordinates with zero mean and no cross terms
      X.row(i) = (offset + 3 * std::cos(t) * a + 2 * std::sin(t) * b + (i % 2 ? 1.0 : -1.0) * c)
                     .transpose();
    }
    return X;
  };
  for (int n : {3, 8, 40}) {  // n = 3: fewer points than dimensions (the Gram side)
    INFO("n = " << n);
    const Eigen::MatrixXd X = cloud(n);
    const PcaPlane p = pca_plane(X);
    REQUIRE(p.points.rows() == n);
    REQUIRE(p.points.cols() == 2);
    const Eigen::MatrixXd C = X.rowwise() - X.colwise().mean();
    Eigen::Vector4d v1 = C.transpose() * p.points.col(0), v2 = C.transpose() * p.points.col(1);
    v1.normalize();
    v2.normalize();
    if (n > 3) {
      CHECK(std::abs(v1.dot(a)) == Approx(1).epsilon(1e-9));
      CHECK(std::abs(v2.dot(b)) == Approx(1).epsilon(1e-9));
      CHECK(p.variance[0] == Approx(3.0 / 5).epsilon(1e-9));
      CHECK(p.variance[1] == Approx(4.0 / 15).epsilon(1e-9));
    }
    // The projection keeps the distances within the plane: the points' spread along PC1 and
    // PC2 is the variance share of the whole.
    const double total = C.squaredNorm();
    CHECK(p.points.col(0).squaredNorm() / total == Approx(p.variance[0]).epsilon(1e-9));
    CHECK(p.points.col(1).squaredNorm() / total == Approx(p.variance[1]).epsilon(1e-9));
    CHECK(p.variance[0] >= p.variance[1]);
    // Sign rule: the largest |loading| of each direction is positive; v_k ∝ Cᵀ points_k.
    for (const Eigen::Vector4d& v : {v1, v2}) {
      Eigen::Index arg;
      v.cwiseAbs().maxCoeff(&arg);
      CHECK(v[arg] > 0);
    }
  }
  // One point: no spread, no direction.
  const PcaPlane one = pca_plane(Eigen::MatrixXd::Ones(1, 4));
  CHECK(one.variance == std::vector<double>{0, 0});
  CHECK(one.points.isZero());
}
