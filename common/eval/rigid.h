#pragma once
// Rigid alignment helpers shared by the metrics (eval/metrics.h) and the set distances
// (eval/generation.h).
#include <vector>

#include <Eigen/Core>

namespace bonnet {

/// ∫ x xᵀ dA / ∫ dA over the triangles (X: #V x 3, centred; F: #F x 3), exact per triangle.
Eigen::Matrix3d surface_second_moment(const Eigen::MatrixXd& X, const Eigen::MatrixXi& F);

/// Rotation R (no reflection) minimizing Σ |R x_i − y_i|² over the rows of X, Y.
Eigen::Matrix3d best_rotation(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y);

/// The 24 proper rotations taking the principal frame of second moment MB onto MA's (every
/// signed permutation of the axes with determinant +1).
std::vector<Eigen::Matrix3d> pca_frame_rotations(const Eigen::Matrix3d& MA,
                                                 const Eigen::Matrix3d& MB);

/// n rotations spread uniformly over SO(3), deterministic.
std::vector<Eigen::Matrix3d> uniform_rotations(int n);

/// Every k-th row of P, about `count` of them.
Eigen::MatrixXd subsample(const Eigen::MatrixXd& P, Eigen::Index count);

}  // namespace bonnet
