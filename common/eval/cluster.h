#pragma once
// How well labelled points separate (the latent clustering figure): the silhouette score of
// Rousseeuw 1987 with Euclidean distances.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace bonnet {

/// The class of a shape named without a class map: the name less its trailing digits, '_'
/// and '-' ("four-lobed_07" → "four-lobed", "cow" → "cow").
std::string class_from_name(const std::string& name);

/// A class map file: a JSON object {"shape name": "class", ...}. Throws InvalidInputError.
std::map<std::string, std::string> read_class_map(const std::string& path);

/// The class of a shape name: from the class map file `map_path`, or class_from_name when
/// `map_path` is empty. operator() throws InvalidInputError naming the map for a name it lacks.
class ShapeClasses {
 public:
  explicit ShapeClasses(const std::string& map_path);
  std::string operator()(const std::string& name) const;

 private:
  std::string path_;
  std::map<std::string, std::string> map_;
};

/// The latent means of a latent file (latent.h5 of `bonnet-sample --mode encode`).
struct LatentCodes {
  std::vector<std::string> names;
  Eigen::MatrixXd mu;  ///< N x Z
};
/// Throws InvalidInputError naming the file: no /mu or /names, counts that differ, a
/// non-finite mean, fewer than 3 means.
LatentCodes read_latent_codes(const std::string& path);

/// Mean over the points of s(i) = (b − a) / max(a, b), a the mean distance to the other
/// points of its own class, b the smallest mean distance to another class; s(i) = 0 for a
/// point alone in its class. Points are the rows of X (N x D), labels[i] in [0, K). In
/// [−1, 1]: 1 = tight classes far apart, 0 = overlapping. Throws InvalidInputError for fewer
/// than two classes or a label count that differs from N.
double silhouette_score(const Eigen::MatrixXd& X, const std::vector<int>& labels);

/// The rows of X (N x D) projected onto their two leading principal components.
struct PcaPlane {
  Eigen::MatrixXd points;        ///< N x 2 (the centred rows times the components)
  std::vector<double> variance;  ///< share of the total variance of PC1, PC2 (0 if absent)
};

/// PCA of the centred rows: the two leading components. Sign convention: each component's
/// largest |loading| is positive, so a projection does not flip between runs or tools.
PcaPlane pca_plane(const Eigen::MatrixXd& X);

/// Leave-one-out k-nearest-neighbour accuracy (Euclidean): each point takes the majority
/// class of its k nearest others; a tie goes to the tied class with the nearest member.
double knn_accuracy(const Eigen::MatrixXd& X, const std::vector<int>& labels, int k = 5);

/// Leave-one-out accuracy of a linear probe: ridge regression of the one-hot class on the
/// standardized coordinates (with an intercept), each point predicted by the fit to the
/// others (closed form through the hat matrix), argmax class. `ridge` is relative to the
/// mean squared norm of the standardized rows.
double linear_probe_accuracy(const Eigen::MatrixXd& X, const std::vector<int>& labels,
                             double ridge = 0.1);

/// How well labels separate in a set of points: the scores above side by side.
struct Separation {
  double silhouette = 0, knn_accuracy = 0, probe_accuracy = 0;
  int k = 5;
};
Separation separation(const Eigen::MatrixXd& X, const std::vector<int>& labels, int k = 5);

/// A rotation-invariant reference code of representation tensors: per item, the histogram of
/// every channel's grid values in `bins` equal bins between the channel's 1st and 99th
/// percentile over all items (outliers in the end bins), as shares. `data` is [N, ...item]
/// with the channel axis at `channel_axis` of the item (sphere 1, disk 0).
Eigen::MatrixXd channel_histograms(const std::vector<int64_t>& shape,
                                   const std::vector<float>& data, int channel_axis, int bins = 16);

}  // namespace bonnet
