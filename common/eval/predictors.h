#pragma once
// What a trained decoder's held-out error is worth: the held-out error of predictors that need
// no learning, in the units train-vae reports (per channel, the squared error of tensors
// normalized by the training split's channel mean and standard deviation, averaged over the
// grid; 1 = as good as the channel's overall mean). A decoder that does no better than the
// class mean, or than the best linear code of its own size (PCA of the training tensors), has
// not learned what its latent code could hold. See docs/stages/evaluate-latent.md.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bonnet {

struct PredictorOptions {
  std::vector<int> pca_dims{8, 32, 200};  ///< principal components kept, one row each
  std::string classes;  ///< class map JSON {"name": "class"}; empty: class_from_name
  /// Stacks whose items predict the held-out items of the same names, one row each (named by
  /// the path): a decoder's reconstructions, or the same shapes remeshed with another seed
  /// (the noise floor of the pipeline).
  std::vector<std::string> compare;
};

struct PredictorErrors {
  std::string predictor;    ///< "training mean", "class mean", "pca 200"
  std::vector<double> mse;  ///< per channel, normalized (see above)
  std::map<std::string, std::vector<double>> by_class;  ///< the same over one held-out class
};

struct PredictorReport {
  std::vector<std::string> channels;
  int64_t train_count = 0, test_count = 0;
  std::vector<PredictorErrors> rows;
};

/// Fits on the items of the `train` stack and predicts those of `test` (both outputs of
/// bonnet-stack on one grid):
///  - training mean: every held-out tensor predicted by the element-wise training mean;
///  - class mean: by the element-wise mean of the training items of its own class (an oracle
///    that is told the class);
///  - pca k per channel: each channel of the held-out tensor its training mean plus its
///    projection onto the k leading principal directions of that channel over the training
///    items (the best rank-k linear autoencoder of the channel; k is capped at the training
///    count − 1);
///  - each stack of `compare`: its item of the held-out item's name.
/// Memory: both stacks in single precision plus an N_train² Gram matrix. Throws
/// InvalidInputError naming the file: grids or channels that differ, a held-out class
/// without training items, fewer than 2 training items, a compared stack without a held-out
/// name.
PredictorReport reference_predictors(const std::string& train, const std::string& test,
                                     const PredictorOptions& options);

nlohmann::json to_json(const PredictorReport& r);

}  // namespace bonnet
