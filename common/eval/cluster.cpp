#include "eval/cluster.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <string>

#include <Eigen/Dense>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "io/hdf5.h"

namespace bonnet {

std::string class_from_name(const std::string& name) {
  size_t end = name.size();
  while (end > 0 && (std::isdigit(static_cast<unsigned char>(name[end - 1])) ||
                     name[end - 1] == '_' || name[end - 1] == '-'))
    --end;
  return end == 0 ? name : name.substr(0, end);
}

std::map<std::string, std::string> read_class_map(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInputError(file_message(path, "cannot open the class map"));
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    return j.get<std::map<std::string, std::string>>();
  } catch (const nlohmann::json::exception&) {
    throw InvalidInputError(
        file_message(path, "not a class map (expected {\"shape name\": \"class\", ...})"));
  }
}

ShapeClasses::ShapeClasses(const std::string& map_path) : path_(map_path) {
  if (!path_.empty()) map_ = read_class_map(path_);
}

std::string ShapeClasses::operator()(const std::string& name) const {
  if (path_.empty()) return class_from_name(name);
  const auto it = map_.find(name);
  if (it == map_.end())
    throw InvalidInputError(file_message(path_, "shape '" + name + "' is not in the class map"));
  return it->second;
}

LatentCodes read_latent_codes(const std::string& path) {
  LatentCodes f;
  {
    const H5File h = H5File::open(path);
    if (!h.has("mu") || !h.has("names"))
      throw InvalidInputError(file_message(path,
                                           "no /mu and /names: not a latent file of "
                                           "bonnet-sample --mode encode"));
    const Tensor mu = h.read_tensor("mu");
    f.names = h.read_strings("names");
    if (mu.shape.size() != 2 || mu.shape[0] != static_cast<int64_t>(f.names.size()))
      throw InvalidInputError(file_message(path, "/mu is " + mu.shape_string() + " for " +
                                                     std::to_string(f.names.size()) + " names"));
    f.mu.resize(mu.shape[0], mu.shape[1]);
    for (int64_t i = 0; i < mu.shape[0]; ++i)
      for (int64_t k = 0; k < mu.shape[1]; ++k) {
        const double v = mu.data[static_cast<size_t>(i * mu.shape[1] + k)];
        if (!std::isfinite(v))
          throw InvalidInputError(file_message(path, "non-finite latent mean"));
        f.mu(i, k) = v;
      }
  }
  if (f.mu.rows() < 3) throw InvalidInputError(file_message(path, "fewer than 3 latent means"));
  return f;
}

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
  // The components are the eigenvectors of the smaller of CᵀC and CCᵀ (for the latter
  // v = Cᵀu / |Cᵀu|), not an SVD of C: the same two directions for a plot, and Eigen's
  // dense SVD costs this file most of its compile time.
  const bool gram = C.rows() < C.cols();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
      gram ? Eigen::MatrixXd(C * C.transpose()) : Eigen::MatrixXd(C.transpose() * C));
  const Eigen::VectorXd& lambda = eig.eigenvalues();  // ascending
  const double total = lambda.cwiseMax(0.0).sum();
  PcaPlane out;
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(X.cols(), 2);
  for (int k = 0; k < 2; ++k) {
    const Eigen::Index j = lambda.size() - 1 - k;
    const double l = j >= 0 ? std::max(0.0, lambda[j]) : 0.0;
    out.variance.push_back(total > 0 ? l / total : 0.0);
    if (j < 0 || !(l > 0)) continue;
    V.col(k) = gram ? Eigen::VectorXd((C.transpose() * eig.eigenvectors().col(j)).normalized())
                    : Eigen::VectorXd(eig.eigenvectors().col(j));
    Eigen::Index arg;
    V.col(k).cwiseAbs().maxCoeff(&arg);
    if (V(arg, k) < 0) V.col(k) *= -1;
  }
  out.points = C * V;
  return out;
}

double knn_accuracy(const Eigen::MatrixXd& X, const std::vector<int>& labels, int k) {
  const Eigen::Index n = X.rows();
  if (static_cast<Eigen::Index>(labels.size()) != n || n < 2 || k < 1)
    throw InvalidInputError("knn: needs one label per point, two points and k >= 1");
  const int kk = static_cast<int>(std::min<Eigen::Index>(k, n - 1));
  const int k_max = *std::max_element(labels.begin(), labels.end()) + 1;
  int right = 0;
  std::vector<std::pair<double, Eigen::Index>> d(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j)
      d[static_cast<size_t>(j)] = {
          j == i ? std::numeric_limits<double>::infinity() : (X.row(i) - X.row(j)).squaredNorm(),
          j};
    std::partial_sort(d.begin(), d.begin() + kk, d.end());
    std::vector<int> votes(static_cast<size_t>(k_max), 0);
    for (int r = 0; r < kk; ++r) ++votes[static_cast<size_t>(labels[d[r].second])];
    const int top = *std::max_element(votes.begin(), votes.end());
    int vote = -1;
    for (int r = 0; r < kk && vote < 0; ++r)  // the nearest member of a tied class
      if (votes[static_cast<size_t>(labels[d[r].second])] == top) vote = labels[d[r].second];
    right += vote == labels[static_cast<size_t>(i)];
  }
  return static_cast<double>(right) / static_cast<double>(n);
}

double linear_probe_accuracy(const Eigen::MatrixXd& X, const std::vector<int>& labels,
                             double ridge) {
  const Eigen::Index n = X.rows();
  if (static_cast<Eigen::Index>(labels.size()) != n || n < 3)
    throw InvalidInputError("linear probe: needs one label per point and three points");
  const int k_max = *std::max_element(labels.begin(), labels.end()) + 1;
  Eigen::MatrixXd Z = X.rowwise() - X.colwise().mean();
  for (Eigen::Index c = 0; c < Z.cols(); ++c) {
    const double sd = std::sqrt(Z.col(c).squaredNorm() / static_cast<double>(n));
    if (sd > 0) Z.col(c) /= sd;
  }
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(n, k_max);
  for (Eigen::Index i = 0; i < n; ++i) Y(i, labels[static_cast<size_t>(i)]) = 1;
  // Kernel form (n x n, whatever the dimension): H = K (K + λI)⁻¹ on the centred targets, the
  // intercept (the mean) being a separate, unpenalized term: H_full = H + 11ᵀ/n.
  const Eigen::MatrixXd K = Z * Z.transpose();
  const double lambda = std::max(1e-12, ridge * K.trace() / static_cast<double>(n));
  const Eigen::MatrixXd A = K + lambda * Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd H = K * A.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
  H.array() += 1.0 / static_cast<double>(n);
  const Eigen::MatrixXd fit = H * Y;
  int right = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double h = H(i, i);
    const Eigen::RowVectorXd loo = (fit.row(i) - h * Y.row(i)) / std::max(1e-12, 1 - h);
    Eigen::Index arg;
    loo.maxCoeff(&arg);
    right += arg == labels[static_cast<size_t>(i)];
  }
  return static_cast<double>(right) / static_cast<double>(n);
}

Separation separation(const Eigen::MatrixXd& X, const std::vector<int>& labels, int k) {
  Separation s;
  s.k = k;
  s.silhouette = silhouette_score(X, labels);
  s.knn_accuracy = knn_accuracy(X, labels, k);
  s.probe_accuracy = linear_probe_accuracy(X, labels);
  return s;
}

Eigen::MatrixXd channel_histograms(const std::vector<int64_t>& shape,
                                   const std::vector<float>& data, int channel_axis, int bins) {
  if (shape.size() < 2 || channel_axis < 0 || channel_axis + 1 >= static_cast<int>(shape.size()) ||
      bins < 1)
    throw InvalidInputError("histograms: bad tensor shape or channel axis");
  const int64_t N = shape[0], C = shape[static_cast<size_t>(channel_axis) + 1];
  int64_t outer = 1, inner = 1;  // item = [outer, C, inner]
  for (int a = 1; a <= channel_axis; ++a) outer *= shape[static_cast<size_t>(a)];
  for (size_t a = static_cast<size_t>(channel_axis) + 2; a < shape.size(); ++a) inner *= shape[a];
  const int64_t item = outer * C * inner;
  if (static_cast<int64_t>(data.size()) != N * item)
    throw InvalidInputError("histograms: data does not match the shape");
  auto at = [&](int64_t n, int64_t o, int64_t c, int64_t i) {
    return data[static_cast<size_t>(n * item + (o * C + c) * inner + i)];
  };
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(N, C * bins);
  for (int64_t c = 0; c < C; ++c) {
    std::vector<float> v;
    for (int64_t n = 0; n < N; ++n)
      for (int64_t o = 0; o < outer; o += std::max<int64_t>(1, outer / 64))
        for (int64_t i = 0; i < inner; i += 7) v.push_back(at(n, o, c, i));
    std::sort(v.begin(), v.end());
    const double lo = v[v.size() / 100], hi = v[v.size() * 99 / 100];
    const double width = hi > lo ? (hi - lo) / bins : 1;
    for (int64_t n = 0; n < N; ++n) {
      for (int64_t o = 0; o < outer; ++o)
        for (int64_t i = 0; i < inner; ++i) {
          const int b = static_cast<int>(
              std::clamp((static_cast<double>(at(n, o, c, i)) - lo) / width, 0.0, bins - 1.0));
          H(n, c * bins + b) += 1;
        }
      H.block(n, c * bins, 1, bins) /= static_cast<double>(outer * inner);
    }
  }
  return H;
}

}  // namespace bonnet
