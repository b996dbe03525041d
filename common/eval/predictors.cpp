#include "eval/predictors.h"

#include <algorithm>
#include <map>

#include <Eigen/Dense>

#include "core/errors.h"
#include "eval/cluster.h"
#include "raster/representation.h"

namespace bonnet {

namespace {

using Matrix = Eigen::MatrixXf;

// Items as rows, N x D (the stored values).
Matrix rows_of(const RepresentationStack& s) {
  const Eigen::Index n = s.count(), d = static_cast<Eigen::Index>(s.data.data.size()) / n;
  return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      s.data.data.data(), n, d);
}

// The channel of each element of an item: the sphere's items are [F, C, P, P], the disk's
// [C, n, n].
std::vector<int> element_channels(const RepresentationStack& s) {
  const std::vector<int64_t>& shape = s.grid.tensor.shape;
  const size_t axis = channel_axis(s.grid);
  int64_t inner = 1, total = 1;
  for (size_t a = 0; a < shape.size(); ++a) {
    total *= shape[a];
    if (a > axis) inner *= shape[a];
  }
  std::vector<int> c(static_cast<size_t>(total));
  for (int64_t i = 0; i < total; ++i)
    c[static_cast<size_t>(i)] = static_cast<int>((i / inner) % shape[axis]);
  return c;
}

}  // namespace

PredictorReport reference_predictors(const std::string& train_path, const std::string& test_path,
                                     const PredictorOptions& o) {
  const RepresentationStack train = read_representation_stack(train_path),
                            test = read_representation_stack(test_path);
  if (!same_grid(train.grid, test.grid))
    throw InvalidInputError(file_message(test_path, "its grid differs from " + train_path));
  if (train.count() < 2)
    throw InvalidInputError(file_message(train_path, "fewer than 2 training items"));
  const ShapeClasses class_of(o.classes);

  // Normalized as train-vae normalizes: each channel by its training mean and deviation.
  const std::vector<int> channel = element_channels(train);
  const size_t C = train.grid.channels.size();
  Matrix X = rows_of(train), T = rows_of(test);
  std::vector<double> mean(C, 0), m2(C, 0), count(C, 0);
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    const size_t c = static_cast<size_t>(channel[static_cast<size_t>(j)]);
    mean[c] += X.col(j).cast<double>().sum();
    count[c] += static_cast<double>(X.rows());
  }
  for (size_t c = 0; c < C; ++c) mean[c] /= count[c];
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    const size_t c = static_cast<size_t>(channel[static_cast<size_t>(j)]);
    m2[c] += (X.col(j).cast<double>().array() - mean[c]).square().sum();
  }
  std::vector<float> scale(C);
  for (size_t c = 0; c < C; ++c)
    scale[c] = static_cast<float>(std::max(std::sqrt(m2[c] / count[c]), 1e-8));
  auto normalize = [&](Matrix& M) {
    for (Eigen::Index j = 0; j < M.cols(); ++j) {
      const size_t c = static_cast<size_t>(channel[static_cast<size_t>(j)]);
      M.col(j) = (M.col(j).array() - static_cast<float>(mean[c])) / scale[c];
    }
  };
  normalize(X);
  normalize(T);

  PredictorReport r;
  r.channels = train.grid.channels;
  r.train_count = train.count();
  r.test_count = test.count();
  std::vector<std::string> test_class;
  for (const auto& n : test.names) test_class.push_back(class_of(n));
  auto score = [&](const std::string& name, const Matrix& P) {
    PredictorErrors e{name, std::vector<double>(C, 0), {}};
    std::vector<double> n(C, 0);
    std::map<std::string, std::vector<double>> n_class;
    for (Eigen::Index i = 0; i < T.rows(); ++i) {
      auto& mine = e.by_class[test_class[static_cast<size_t>(i)]];
      auto& count = n_class[test_class[static_cast<size_t>(i)]];
      mine.resize(C, 0);
      count.resize(C, 0);
      for (Eigen::Index j = 0; j < T.cols(); ++j) {
        const size_t c = static_cast<size_t>(channel[static_cast<size_t>(j)]);
        const double d = static_cast<double>(P(i, j) - T(i, j));
        mine[c] += d * d;
        e.mse[c] += d * d;
        ++count[c];
        ++n[c];
      }
    }
    for (size_t c = 0; c < C; ++c) e.mse[c] /= n[c];
    for (auto& [k, v] : e.by_class)
      for (size_t c = 0; c < C; ++c) v[c] /= n_class[k][c];
    r.rows.push_back(e);
  };

  const Eigen::RowVectorXf mu = X.colwise().mean();
  score("training mean", mu.replicate(T.rows(), 1));

  std::map<std::string, std::pair<Eigen::RowVectorXf, int>> class_sum;
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    auto& [sum, n] = class_sum[class_of(train.names[static_cast<size_t>(i)])];
    if (n == 0) sum = Eigen::RowVectorXf::Zero(X.cols());
    sum += X.row(i);
    ++n;
  }
  Matrix P(T.rows(), T.cols());
  for (Eigen::Index i = 0; i < T.rows(); ++i) {
    const std::string& c = test_class[static_cast<size_t>(i)];
    const auto it = class_sum.find(c);
    if (it == class_sum.end())
      throw InvalidInputError(
          file_message(train_path, "has no item of the held-out class '" + c + "'"));
    P.row(i) = it->second.first / static_cast<float>(it->second.second);
  }
  score("class mean", P);

  for (const auto& path : o.compare) {
    const RepresentationStack other = read_representation_stack(path);
    if (!same_grid(other.grid, test.grid))
      throw InvalidInputError(file_message(path, "its grid differs from " + test_path));
    const Matrix O = rows_of(other);
    for (Eigen::Index i = 0; i < T.rows(); ++i) {
      const auto it =
          std::find(other.names.begin(), other.names.end(), test.names[static_cast<size_t>(i)]);
      if (it == other.names.end())
        throw InvalidInputError(
            file_message(path, "has no item '" + test.names[static_cast<size_t>(i)] + "'"));
      P.row(i) = O.row(it - other.names.begin());
    }
    normalize(P);
    score(path, P);
  }

  // Per channel, so that the channel of larger variance does not take every direction. The
  // principal directions come from the Gram matrix of the centred training rows (N x N,
  // N << D): Xc = U S Vᵀ, so V_k = Xcᵀ U_k S_k⁻¹.
  X.rowwise() -= mu;
  T.rowwise() -= mu;
  for (int k : o.pca_dims)
    if (k < 1) throw InvalidInputError("evaluate-latent: PCA dimensions must be >= 1");
  std::vector<Matrix> projected(o.pca_dims.size(), Matrix::Zero(T.rows(), T.cols()));
  for (size_t c = 0; c < C; ++c) {
    std::vector<Eigen::Index> cols;
    for (Eigen::Index j = 0; j < X.cols(); ++j)
      if (channel[static_cast<size_t>(j)] == static_cast<int>(c)) cols.push_back(j);
    const Matrix Xc = X(Eigen::all, cols), Tc = T(Eigen::all, cols);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
        (Xc * Xc.transpose()).cast<double>());  // ascending eigenvalues
    for (size_t q = 0; q < o.pca_dims.size(); ++q) {
      // Directions without training variance (beyond the rank) would divide by zero.
      const Eigen::VectorXd& ev = eig.eigenvalues();
      Eigen::Index k = std::min<Eigen::Index>(o.pca_dims[q], X.rows() - 1);
      while (k > 0 && ev(ev.size() - k) <= 1e-9 * ev(ev.size() - 1)) --k;
      const Eigen::MatrixXd U = eig.eigenvectors().rightCols(k);
      const Eigen::VectorXd s = ev.tail(k).cwiseSqrt();
      const Matrix V = Xc.transpose() * (U * s.cwiseInverse().asDiagonal()).cast<float>();
      projected[q](Eigen::all, cols) = (Tc * V) * V.transpose();
    }
  }
  for (size_t q = 0; q < o.pca_dims.size(); ++q)
    score("pca " + std::to_string(std::min<int64_t>(o.pca_dims[q], X.rows() - 1)) + " per channel",
          projected[q]);
  return r;
}

nlohmann::json to_json(const PredictorReport& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& e : r.rows) {
    nlohmann::json m;
    for (size_t c = 0; c < r.channels.size(); ++c) m[r.channels[c]] = e.mse[c];
    nlohmann::json by_class;
    for (const auto& [k, v] : e.by_class)
      for (size_t c = 0; c < r.channels.size(); ++c) by_class[k][r.channels[c]] = v[c];
    rows.push_back({{"predictor", e.predictor}, {"mse", m}, {"mse_by_class", by_class}});
  }
  return {{"train_count", r.train_count}, {"test_count", r.test_count}, {"rows", rows}};
}

}  // namespace bonnet
