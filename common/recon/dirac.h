#pragma once
// Surface reconstruction by the regularized face-based Dirac operator (DESIGN.md §4; Ye et al.
// 2018): a spin transformation of a domain mesh that moves its mean curvature half-density h
// toward a target h*, in a few small steps.
//
// Per face i a quaternion φ_i. For the half-edge e_ij of face i shared with face j,
// E_ij = 2H_ij + e_ij (real part twice the edge's integrated mean curvature, imaginary part the
// edge vector seen from i), (D_f φ)_i = ½ Σ_j E_ij φ_j − H_i φ_i. A step prescribes
// ρ_i = t (h*_i − h_i) √A_i (mean removed), D̂ = D_f − diag(ρ), and takes the eigenvector of the
// smallest eigenvalue of (D̂ᵀD̂ + c R) φ = λ M φ, R the face-graph Laplacian with dual-edge
// weights, M = diag(A) ⊗ I₄, by inverse iteration through one CHOLMOD factorization. New edges
// ẽ_ij = Im(conj(φ_i) E_ij φ_j); positions by a cotan Poisson solve; then recentre and rescale
// to the target area.
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bonnet {

struct DiracOptions {
  int steps = 5;                    ///< at most this many flow steps
  double step_length = 1.0;         ///< t
  double regularization = 0.25e-3;  ///< c / max|e| (paper's D_f convention; 1e-3 in Ye's 2·D_f)
  int max_inverse_iterations = 50;  ///< per step
  double eigen_tolerance = 1e-10;   ///< relative eigen-residual that ends the inverse iteration
  double target_area = 0;           ///< rescale to this total area; 0 keeps the domain's area
};

struct DiracStepReport {
  double relative_willmore = 0;  ///< r.W / W after the step, r.W = Σ(h − h*)², W = Σ h*²
  double eigenvalue = 0;
  double eigen_residual = 0;  ///< ‖E φ − λ M φ‖ / ‖M φ‖
  int inverse_iterations = 0;
  double seconds = 0;
  bool accepted = true;  ///< false: r.W rose, the step was undone and the flow stopped
};

struct DiracResult {
  Eigen::MatrixXd vertices;  ///< #V x 3, same connectivity as the domain
  double initial_relative_willmore = 0;
  std::vector<DiracStepReport> steps;
};

/// Runs the flow from `domain` (closed mesh; e.g. a spherical parameterization or a CVT mesh)
/// toward `target_h` (#F). Throws InvalidInputError (sizes, boundary), SolverError (the eigen
/// solve does not converge within the iteration cap, or non-finite values).
DiracResult dirac_reconstruct(const Mesh& domain, const Eigen::VectorXd& target_h,
                              const DiracOptions& options);

/// r.W / W between a mesh's half-density and a target.
double relative_willmore(const Mesh& mesh, const Eigen::VectorXd& target_h);

}  // namespace bonnet
