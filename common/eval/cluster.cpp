#include "eval/cluster.h"

#include <algorithm>
#include <limits>
#include <set>
#include <string>

#include <Eigen/Dense>

#include "core/errors.h"

namespace bonnet {

double silhouette_score(const Eigen::MatrixXd& X, const std::vector<int>& labels) {
  const Eigen::Index n = X.rows();
  if (static_cast<Eigen::Index>(labels.size()) != n)
    throw InvalidInputError("silhouette: " + std::to_string(labels.size()) + " labels for " +
                            std::to_string(n) + " points");
  const std::set<int> classes(labels.begin(), labels.end());
  if (classes.size() < 2) throw InvalidInputError("silhouette: needs at least two classes");
  const int k_max = *classes.rbegin() + 1;
  std::vector<int> size(static_cast<size_t>(k_max), 0);
  for (int l : labels) ++size[static_cast<size_t>(l)];

  double total = 0;
  std::vector<double> sum(static_cast<size_t>(k_max));
  for (Eigen::Index i = 0; i < n; ++i) {
    std::fill(sum.begin(), sum.end(), 0.0);
    for (Eigen::Index j = 0; j < n; ++j)
      if (j != i) sum[static_cast<size_t>(labels[j])] += (X.row(i) - X.row(j)).norm();
    const int own = labels[static_cast<size_t>(i)];
    if (size[static_cast<size_t>(own)] < 2) continue;  // s(i) = 0
    const double a = sum[static_cast<size_t>(own)] / (size[static_cast<size_t>(own)] - 1);
    double b = std::numeric_limits<double>::infinity();
    for (int k = 0; k < k_max; ++k)
      if (k != own && size[static_cast<size_t>(k)] > 0)
        b = std::min(b, sum[static_cast<size_t>(k)] / size[static_cast<size_t>(k)]);
    const double m = std::max(a, b);
    total += m > 0 ? (b - a) / m : 0.0;
  }
  return total / static_cast<double>(n);
}

PcaPlane pca_plane(const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd C = X.rowwise() - X.colwise().mean();
  Eigen::BDCSVD<Eigen::MatrixXd> svd(C, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  const double total = sv.squaredNorm();
  PcaPlane out;
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(X.cols(), 2);
  for (int k = 0; k < 2; ++k) {
    out.variance.push_back(k < sv.size() && total > 0 ? sv[k] * sv[k] / total : 0.0);
    if (k >= svd.matrixV().cols()) continue;
    V.col(k) = svd.matrixV().col(k);
    Eigen::Index arg;
    V.col(k).cwiseAbs().maxCoeff(&arg);
    if (V(arg, k) < 0) V.col(k) *= -1;
  }
  out.points = C * V;
  return out;
}

}  // namespace bonnet
