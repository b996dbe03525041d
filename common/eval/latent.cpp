#include "eval/latent.h"

#include <algorithm>
#include <limits>
#include <set>
#include <sstream>

#include "core/errors.h"
#include "raster/representation.h"

namespace bonnet {

namespace {

struct Codes {
  std::vector<std::string> names;
  Eigen::MatrixXd X;
};

Codes read_codes(const std::string& path) {
  LatentCodes c = read_latent_codes(path);
  return {std::move(c.names), std::move(c.mu)};
}

Codes read_histograms(const std::string& path, int bins) {
  const RepresentationStack s = read_representation_stack(path);
  Codes c;
  c.names = s.names;
  c.X = channel_histograms(s.data.shape, s.data.data, channel_axis(s.grid), bins);
  return c;
}

// Euclidean distances between the rows of A and B.
Eigen::MatrixXd distances(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  Eigen::MatrixXd D(A.rows(), B.rows());
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index j = 0; j < B.rows(); ++j) D(i, j) = (A.row(i) - B.row(j)).norm();
  return D;
}

// Samples S against reference R (rows: features, compared by Euclidean distance).
GenerationScores judge_samples(const Eigen::MatrixXd& S, const Eigen::MatrixXd& R,
                               const std::vector<int>& labels,
                               const std::vector<std::string>& classes, int k) {
  return judge_generation(distances(S, R), distances(R, R), distances(S, S), labels, classes, k);
}

// The reference predictors of `stack` fit on o.train (eval/predictors.h).
PredictorReport predictors_of(const std::string& stack, const LatentEvalOptions& o) {
  if (stack.empty()) throw InvalidInputError("evaluate-latent: --train needs --stack");
  PredictorOptions po;
  po.classes = o.classes;
  po.pca_dims.clear();
  std::stringstream list(o.pca_dims);
  for (std::string k; std::getline(list, k, ',');) {
    try {
      po.pca_dims.push_back(std::stoi(k));
    } catch (const std::exception&) {
      throw InvalidInputError("evaluate-latent: --pca-dims: '" + k + "' is not an integer");
    }
  }
  std::stringstream stacks(o.compare);
  for (std::string p; std::getline(stacks, p, ',');) po.compare.push_back(p);
  return reference_predictors(o.train, stack, po);
}

}  // namespace

LatentEvaluation evaluate_latent(const std::vector<std::string>& latent_paths,
                                 const std::string& stack, const LatentEvalOptions& o) {
  if (latent_paths.empty() && stack.empty())
    throw InvalidInputError("evaluate-latent: no latent files and no stack");
  if (o.k < 1 || o.bins < 1)
    throw InvalidInputError("evaluate-latent: --k and --bins must be >= 1");
  if (latent_paths.empty() && !o.train.empty() && o.samples.empty()) {
    LatentEvaluation e;  // the predictors alone: the stack may hold a single class
    e.has_predictors = true;
    e.predictors = predictors_of(stack, o);
    return e;
  }
  std::vector<std::pair<std::string, Codes>> sets;
  if (o.dims < 0) throw InvalidInputError("evaluate-latent: --dims must be >= 0");
  for (const auto& p : latent_paths) {
    Codes c = read_codes(p);
    if (o.dims > c.X.cols())
      throw InvalidInputError(file_message(
          p, "has " + std::to_string(c.X.cols()) + " latent dimensions, fewer than --dims"));
    if (o.dims > 0) c.X = c.X.leftCols(o.dims).eval();
    sets.emplace_back(p, std::move(c));
  }
  if (!stack.empty()) sets.emplace_back(stack, read_histograms(stack, o.bins));

  // The shapes every set has, in the first set's order.
  std::vector<std::string> shared;
  for (const auto& n : sets.front().second.names) {
    bool everywhere = true;
    for (const auto& [p, c] : sets)
      everywhere = everywhere && std::find(c.names.begin(), c.names.end(), n) != c.names.end();
    if (everywhere) shared.push_back(n);
  }
  if (shared.size() < 3)
    throw InvalidInputError(
        file_message(sets.front().first, "fewer than 3 shapes shared by all inputs"));
  const ShapeClasses class_name(o.classes);
  LatentEvaluation e;
  std::set<std::string> classes;
  for (const auto& n : shared) classes.insert(class_name(n));
  e.classes.assign(classes.begin(), classes.end());
  if (e.classes.size() < 2)
    throw InvalidInputError(
        file_message(sets.front().first, "the shapes form fewer than 2 classes"));
  std::vector<int> labels;
  for (const auto& n : shared) {
    const std::string c = class_name(n);
    ++e.counts[c];
    labels.push_back(static_cast<int>(std::lower_bound(e.classes.begin(), e.classes.end(), c) -
                                      e.classes.begin()));
  }
  for (const auto& [path, c] : sets) {
    Eigen::MatrixXd X(static_cast<Eigen::Index>(shared.size()), c.X.cols());
    for (size_t i = 0; i < shared.size(); ++i)
      X.row(static_cast<Eigen::Index>(i)) =
          c.X.row(std::find(c.names.begin(), c.names.end(), shared[i]) - c.names.begin());
    LatentEvaluation::Entry entry{path, X.rows(), X.cols(), separation(X, labels, o.k)};
    if (!stack.empty() && &path == &sets.back().first) {
      e.has_reference = true;
      e.reference = entry;
    } else {
      e.codes.push_back(entry);
    }
  }
  if (!o.samples.empty()) {
    if (stack.empty()) throw InvalidInputError("evaluate-latent: --samples needs --stack");
    const RepresentationStack ref = read_representation_stack(stack),
                              gen = read_representation_stack(o.samples);
    if (!same_grid(ref.grid, gen.grid))
      throw InvalidInputError(file_message(o.samples, "the samples' grid differs from " + stack));
    // One histogram range for both: the reference's and the samples' items together.
    Tensor both = ref.data;
    both.shape[0] += gen.data.shape[0];
    both.data.insert(both.data.end(), gen.data.data.begin(), gen.data.data.end());
    const Eigen::MatrixXd H =
        channel_histograms(both.shape, both.data, channel_axis(ref.grid), o.bins);
    std::vector<int> ref_labels;
    for (const auto& n : ref.names) {
      const auto it = std::lower_bound(e.classes.begin(), e.classes.end(), class_name(n));
      if (it == e.classes.end() || *it != class_name(n))
        throw InvalidInputError(
            file_message(stack, "shape '" + n + "' has a class the codes lack"));
      ref_labels.push_back(static_cast<int>(it - e.classes.begin()));
    }
    e.has_samples = true;
    e.generated = judge_samples(H.bottomRows(gen.count()), H.topRows(ref.count()), ref_labels,
                                e.classes, o.k);
  }
  if (!o.train.empty()) {
    e.has_predictors = true;
    e.predictors = predictors_of(stack, o);
  }
  return e;
}

nlohmann::json to_json(const LatentEvaluation& e) {
  auto entry = [](const LatentEvaluation::Entry& x) {
    return nlohmann::json{{"path", x.path},
                          {"count", x.count},
                          {"dimension", x.dimension},
                          {"silhouette", x.scores.silhouette},
                          {"knn_accuracy", x.scores.knn_accuracy},
                          {"k", x.scores.k},
                          {"probe_accuracy", x.scores.probe_accuracy}};
  };
  nlohmann::json j = {
      {"classes", e.classes}, {"counts", e.counts}, {"codes", nlohmann::json::array()}};
  for (const auto& c : e.codes) j["codes"].push_back(entry(c));
  if (e.has_reference) j["histogram_reference"] = entry(e.reference);
  if (e.has_samples) {
    j["samples"] = to_json(e.generated, "channel histograms (Euclidean), not Chamfer distance");
  }
  if (e.has_predictors) j["predictors"] = to_json(e.predictors);
  return j;
}

}  // namespace bonnet
