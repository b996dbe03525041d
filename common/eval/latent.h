#pragma once
// How well a model's latent codes of held-out shapes separate their classes (the
// `evaluate-latent` stage), beside a trivial rotation-invariant reference: per-shape
// histograms of the tensor's channels (eval/cluster.h). A latent space that separates worse
// than its own input's histogram has learned little about the classes.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/cluster.h"
#include "eval/generation.h"
#include "eval/predictors.h"

namespace bonnet {

struct LatentEvalOptions {
  int k = 5;            ///< neighbours of the k-NN accuracy
  int bins = 16;        ///< per channel, of the histogram reference
  std::string classes;  ///< class map JSON {"name": "class"}; empty: class_from_name
  std::string samples;  ///< a stack of generated tensors, judged against `stack`
  int dims = 0;         ///< score the first `dims` latent dimensions only (0: all)
  std::string train;    ///< the training stack: reference predictors of `stack` fit on it
  std::string pca_dims = "8,32,200";  ///< comma-separated, the PCA predictors' sizes
  std::string compare;                ///< comma-separated stacks predicting `stack` item by item
};

/// The flags of LatentEvalOptions with their help: the one place they are described.
template <class F>
void for_each_option(LatentEvalOptions& o, F&& f) {
  f("k", o.k, "neighbours of the leave-one-out k-NN accuracy");
  f("bins", o.bins, "histogram reference: bins per channel");
  f("classes", o.classes, "class map JSON {\"name\": \"class\"} (empty: name less its digits)");
  f("dims", o.dims,
    "score only the first DIMS latent dimensions, e.g. a model's --invariant part (0: all)");
  f("samples", o.samples,
    "a stack of generated tensors: class mix, coverage, MMD and 1-NNA against --stack, in the "
    "histogram space");
  f("train", o.train,
    "the training stack: held-out MSE of --stack by predictors fit on it (training mean, class "
    "mean, PCA), in train-vae's normalized units");
  f("pca-dims", o.pca_dims, "comma-separated principal components of the PCA predictors");
  f("compare", o.compare,
    "with --train: comma-separated stacks whose items of the same names predict --stack's (a "
    "decoder's reconstructions; another remesh seed's tensors: the noise floor)");
}

struct LatentEvaluation {
  std::vector<std::string> classes;   ///< sorted
  std::map<std::string, int> counts;  ///< shapes per class
  struct Entry {
    std::string path;
    int64_t count = 0, dimension = 0;
    Separation scores;
  };
  std::vector<Entry> codes;  ///< one per latent file
  bool has_reference = false;
  Entry reference;  ///< the channel histograms of `stack`
  /// Generated tensors against the stack's, both as channel histograms (Euclidean): a
  /// rotation-invariant stand-in for the Chamfer-distance figures that needs no meshes
  /// (those: bonnet-evaluate --generated, eval/generation.h).
  using Generated = GenerationScores;
  bool has_samples = false;
  Generated generated;
  bool has_predictors = false;
  PredictorReport predictors;  ///< `stack` predicted from `train` (eval/predictors.h)
};

/// Scores every latent file (latent.h5 of `bonnet-sample --mode encode`: /mu [N, Z], /names)
/// and, when `stack` is not empty, the channel histograms of that stack's items, on the shapes
/// all of them share (by name). With `train` and neither latent files nor `samples`, only the
/// predictors are computed (the stack may then hold one class and any number of shapes). Throws
/// InvalidInputError naming the file: not a latent file, fewer than 3 shared shapes, fewer than 2
/// classes, a name missing from the class map.
LatentEvaluation evaluate_latent(const std::vector<std::string>& latent_paths,
                                 const std::string& stack, const LatentEvalOptions& options);

nlohmann::json to_json(const LatentEvaluation& e);

}  // namespace bonnet
