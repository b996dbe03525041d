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

}  // namespace bonnet
