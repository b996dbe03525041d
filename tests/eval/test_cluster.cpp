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
