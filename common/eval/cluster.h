#pragma once
// How well labelled points separate (the latent clustering figure): the silhouette score of
// Rousseeuw 1987 with Euclidean distances.
#include <vector>

#include <Eigen/Core>

namespace bonnet {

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

/// PCA of the centred rows by SVD. Sign convention: each component's largest |loading| is
/// positive, so a projection does not flip between runs or tools.
PcaPlane pca_plane(const Eigen::MatrixXd& X);

}  // namespace bonnet
