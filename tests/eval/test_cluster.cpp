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
