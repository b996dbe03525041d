#include "eval/latent.h"

#include <algorithm>
#include <set>

#include "core/errors.h"
#include "io/hdf5.h"
#include "raster/representation.h"
#include "render/latent_plot.h"

namespace bonnet {

namespace {

struct Codes {
  std::vector<std::string> names;
  Eigen::MatrixXd X;
};

Codes read_codes(const std::string& path) {
  const H5File f = H5File::open(path);
  if (!f.has("mu") || !f.has("names"))
    throw InvalidInputError(file_message(path, "not a latent file (needs /mu and /names)"));
  const Tensor mu = f.read_tensor("mu", {-1, -1});
  Codes c;
  c.names = f.read_strings("names");
  if (static_cast<int64_t>(c.names.size()) != mu.shape[0])
    throw InvalidInputError(file_message(path, "names and codes differ in count"));
  c.X.resize(mu.shape[0], mu.shape[1]);
  for (int64_t i = 0; i < mu.shape[0]; ++i)
    for (int64_t j = 0; j < mu.shape[1]; ++j)
      c.X(i, j) = mu.data[static_cast<size_t>(i * mu.shape[1] + j)];
  return c;
}

Codes read_histograms(const std::string& path, int bins) {
  const RepresentationStack s = read_representation_stack(path);
  Codes c;
  c.names = s.names;
  c.X = channel_histograms(s.data.shape, s.data.data, s.grid.domain == "disk" ? 0 : 1, bins);
  return c;
}

}  // namespace

LatentEvaluation evaluate_latent(const std::vector<std::string>& latent_paths,
                                 const std::string& stack, const LatentEvalOptions& o) {
  if (latent_paths.empty() && stack.empty())
    throw InvalidInputError("evaluate-latent: no latent files and no stack");
  if (o.k < 1 || o.bins < 1)
    throw InvalidInputError("evaluate-latent: --k and --bins must be >= 1");
  const std::map<std::string, std::string> class_of =
      o.classes.empty() ? std::map<std::string, std::string>{} : read_class_map(o.classes);
  std::vector<std::pair<std::string, Codes>> sets;
  for (const auto& p : latent_paths) sets.emplace_back(p, read_codes(p));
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
  auto class_name = [&](const std::string& n) {
    if (class_of.empty()) return class_from_name(n);
    const auto it = class_of.find(n);
    if (it == class_of.end())
      throw InvalidInputError(file_message(o.classes, "shape '" + n + "' is not in the class map"));
    return it->second;
  };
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
  return j;
}

}  // namespace bonnet
