#pragma once
// Surface reconstruction by spin transformations that move a mesh's mean curvature
// half-density h toward a target h*, in a few steps (docs/design.md#spin-flow).
//
// Face operator (default; Ye et al. 2018, regularized as in the paper): one quaternion φ_i per
// face. For the half-edge e_ij of face i shared with face j, E_ij = 2H_ij + e_ij, and
// (D_f φ)_i = ½ Σ_j E_ij φ_j − H_i φ_i. A step prescribes ρ_i = t (h*_i − h_i) √A_i (mean
// removed on closed domains; with `curvature_smoothing` rounds S of face averaging,
// t (SᵀS(h* − h))_i √A_i, docs/design.md#smoothed-comparison), D̂ = D_f − diag(ρ), and takes the
// eigenvector of the smallest eigenvalue of (D̂ᵀD̂ + c R) φ = λ M φ, R the face-graph Laplacian with
// dual-edge weights, M = diag(A) ⊗ I₄, by inverse iteration through one CHOLMOD
// factorization. New edges ẽ_ij = Im(conj(φ_i) E_ij φ_j).
//
// Vertex operator (the baseline; Crane, Pinkall, Schröder 2011): one quaternion per vertex,
// per face E(a,b) += −e_a e_b/(4A) + ρ/6 (e_b − e_a) + A ρ²/9 with ρ = t (h* − h)/√A the change
// of the curvature function; the eigenvector of the smallest eigenvalue of that Hermitian,
// positive semi-definite matrix; ẽ = ⅓φ̄_a e φ_a + ⅙φ̄_a e φ_b + ⅙φ̄_b e φ_a + ⅓φ̄_b e φ_b.
//
// Both: positions by a cotan Poisson solve from the edges, then recentre and rescale to the
// target area. The flow runs until r.W/W stops improving (relative `tolerance`, at most `steps`
// accepted steps): a step that raises r.W = Σ(h − h*)² is retried with half the step length
// (up to max_halvings times); on limb-free domains (closed or disk) the regularization starts
// higher and a flow that stalls goes on with 4x of it, up to max_regularization (with target
// face areas, `stiffening` area-guarded: only while each step also lowers the area misfit
// std log(A/A*), docs/design.md#spin-flow). Boundaries are
// allowed (disk domains): a boundary edge couples its face to itself, ρ keeps its mean (the bending
// of a cap), and with target face areas the face operator pins |φ|⁴ to the area ratio, a part p
// of the way per step (density_step): (E + w M/F) φ = (w M/F) s∘φ/|φ|, alternated from the
// eigenvector (docs/design.md#disks).
//
// Both quaternion systems are assembled into a pattern fixed per flow and solved in their
// complex form (linalg/quaternion_matrix.h, docs/design.md#complex-form).
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "geometry/quality.h"
#include "linalg/eigen.h"
#include "mesh/mesh.h"

namespace bonnet {

enum class SpinOperator { kFace, kVertex };
NLOHMANN_JSON_SERIALIZE_ENUM(SpinOperator,
                             {{SpinOperator::kFace, "face"}, {SpinOperator::kVertex, "vertex"}})
NLOHMANN_JSON_SERIALIZE_ENUM(Eigensolver, {{Eigensolver::kInverseIteration, "inverse-iteration"},
                                           {Eigensolver::kArpack, "arpack"}})

/// What a stalled flow on a limb-free domain does: stop (off), go on with 4x the
/// regularization (always), or go on stiffer only while every step also lowers the area misfit
/// std log(A/A*) against the target face areas (area-guarded; always where none are known).
enum class Stiffening { kOff, kAlways, kAreaGuarded };
NLOHMANN_JSON_SERIALIZE_ENUM(Stiffening, {{Stiffening::kOff, "off"},
                                          {Stiffening::kAlways, "always"},
                                          {Stiffening::kAreaGuarded, "area-guarded"}})

struct DiracOptions {
  SpinOperator op = SpinOperator::kFace;
  int steps = 60;
  /// Relative r.W/W gain of an accepted step below which the flow has converged; -1 (unset):
  /// resolve_options() decides (recon/targets.h).
  double tolerance = -1;
  /// t, the fraction of (h* − h) one step prescribes; -1 (unset): resolve_options() decides
  /// (recon/targets.h). dirac_reconstruct takes resolved options only.
  double step_length = -1;
  int max_halvings = 2;
  /// Face operator: a rejected step is retried shorter only after an accepted step that
  /// lowered r.W/W by at least this fraction (0: always), and retried shorter again only where
  /// the quadratic through r.W/W at 0, t/2 and t predicts a gain of at least this fraction;
  /// otherwise the flow stiffens or stops at once, as when the halvings run out.
  double halving_min_gain = 0.01;
  double regularization = 0.25e-3;  // the paper's D_f convention; 1e-3 in Ye's 2·D_f
  double limb_free_regularization = 4e-3;
  double max_regularization = 16e-3;
  Stiffening stiffening = Stiffening::kAreaGuarded;
  double limb_free_below = kLimbFreeBelow;
  Eigensolver eigensolver = Eigensolver::kInverseIteration;
  int max_inverse_iterations = 50;
  double eigen_tolerance = 1e-10;  ///< relative eigen-residual that ends the inverse iteration
  double target_area = 0;          ///< rescale to this total area; 0 keeps the domain's area
  /// #F areas each face stands for (cvt's target_area, a target surface's face areas), or
  /// empty for equal areas: a face is compressed where its share of the domain is under 1 %
  /// of its share of these.
  Eigen::VectorXd target_face_areas;
  double density_weight = 1;   ///< disks: w of the target-area pin on |φ| (0: off)
  int density_iterations = 3;  ///< disks: alternations of the pin per step
  /// Disks: the part p of the log area misfit one step's pin asks for, s = (A*/A)^(p/4); 0: the
  /// step's own t (shortened with it); -1 (unset): resolve_options() decides (recon/targets.h).
  double density_step = -1;
  /// Rounds of area-weighted face averaging of h and h* before the flow compares them
  /// (docs/design.md#smoothed-comparison); -1 (unset): resolve_options() decides.
  int curvature_smoothing = -1;
  bool undo_worse_steps = true;  ///< false: keep every step even if r.W rises (experiments)
};

/// The flags of DiracOptions with their help: the one place they are described.
template <class F>
void for_each_option(DiracOptions& o, F&& f) {
  f("operator", o.op, "face (the paper's, regularized) | vertex (Crane et al. 2011 baseline)");
  f("steps", o.steps, "at most this many accepted flow steps");
  f("tolerance", o.tolerance,
    "converged when an accepted step lowers r.W/W by less than this fraction (-1: 5e-3 for a "
    "tensor's target on a closed limb-free domain, else 1e-3)");
  f("step-length", o.step_length,
    "t, the fraction of (h* - h) one step prescribes (-1: 0.25 when h and h* are compared "
    "unsmoothed, 0.5 after the averaging)");
  f("max-halvings", o.max_halvings, "retries with t/2 when a step raises r.W");
  f("halving-min-gain", o.halving_min_gain,
    "face operator: retry a rejected step shorter only if the last accepted step lowered r.W/W "
    "by at least this fraction, and again only if the quadratic through the two tries predicts "
    "that gain (0: always)");
  f("regularization", o.regularization,
    "face operator: c / max|e| on domains with compressed limbs (kept fixed)");
  f("limb-free-regularization", o.limb_free_regularization,
    "face operator: c / max|e| to start with on limb-free domains (closed or disk)");
  f("max-regularization", o.max_regularization,
    "face operator, limb-free domains: a stalled flow goes on with 4x c up to this");
  f("stiffening", o.stiffening,
    "face operator, limb-free domains, after a stall: off | always | area-guarded (go on "
    "stiffer only while each step also lowers std log(A/A*) against the target areas)");
  f("limb-free-below", o.limb_free_below,
    "a domain is limb-free when fewer than this share of its faces are compressed (their "
    "share of its area under 1% of their share of the target area)");
  f("eigensolver", o.eigensolver,
    "inverse-iteration | arpack (shift-invert Lanczos through the same factor, then polished; "
    "records the second eigenvalue per step)");
  f("max-inverse-iterations", o.max_inverse_iterations,
    "eigen solve cap per step (solves; ARPACK: restarts)");
  f("density-weight", o.density_weight,
    "face operator, disks with target areas: weight w of the pin of |phi| to the areas (0: off)");
  f("curvature-smoothing", o.curvature_smoothing,
    "rounds of area-weighted face averaging of h and h* before they are compared (-1: 0 for "
    "--target-surface, 2 for a tensor's target on a limb-free disk, else 1)");
  f("density-iterations", o.density_iterations,
    "face operator, disks: alternations of the area pin per step");
  f("density-step", o.density_step,
    "face operator, disks: the part of the log area misfit one step's pin asks for (0: the "
    "step's own t; -1: 2 for a tensor's target on a limb-free disk, else 0)");
  f("surface-area", o.target_area,
    "total area of the result (0: the domain's face field target_area summed, else the "
    "target surface's area, else the domain's)");
}

struct DiracStepReport {
  double step_length = 0;              ///< t used
  double regularization = 0;           ///< c / max|e| used
  double relative_willmore = 0;        ///< r.W / W after the step, W = Σ h*²
  double relative_willmore_faces = 0;  ///< the same without the averaging
  /// std of log(A_i / A*_i) after the step where target face areas are known, else NaN: the
  /// metric the calibration will have to fix.
  double area_log_std = NAN;
  /// RMS vertex displacement of the step over √(total area): how far the step moved the surface.
  double displacement = 0;
  double eigenvalue = 0;
  double second_eigenvalue = NAN;  ///< λ₂ (--eigensolver arpack), else NaN
  double eigen_residual = 0;       ///< ‖E φ − λ M φ‖ / ‖M φ‖
  int inverse_iterations = 0;      ///< solves through the factor
  bool arpack_fallback = false;    ///< inverse iteration stalled and ARPACK finished the solve
  double seconds = 0;              ///< total; the split below
  double assembly_seconds = 0, factorization_seconds = 0, solve_seconds = 0, poisson_seconds = 0;
  double density_seconds = 0;  ///< disks: the area pin (its factorization and solves)
  /// false: the step was undone (r.W rose, or a guarded stiffened step raised the area misfit)
  bool accepted = true;
};

struct DiracResult {
  Eigen::MatrixXd vertices;  ///< #V x 3, same connectivity as the domain
  double initial_relative_willmore = 0;
  double final_relative_willmore = 0;       ///< the flow's error (after curvature_smoothing rounds)
  double final_face_relative_willmore = 0;  ///< the same without the averaging
  int curvature_smoothing = 0;              ///< rounds used
  double step_length = 0;                   ///< the full step t used
  std::vector<DiracStepReport> steps;       ///< every attempt, accepted or not, in order
  /// Where the remaining r.W sits: the faces the map compressed (compressed_faces() of
  /// geometry/quality.h, against target_face_areas where given), the conformally compressed
  /// limbs, ears and horns that a few flow steps cannot inflate; the paper names this limitation.
  double compressed_face_share = 0;         ///< of the domain (geometry/quality.h's rule)
  double compressed_relative_willmore = 0;  ///< their part of final r.W / W
  double min_domain_area_ratio = 0;         ///< min A_domain / mean A_domain
};

/// Per-step callback (for progress lines): the report of the attempt just made.
using DiracProgress = std::function<void(const DiracStepReport&)>;

/// The compressed faces (compressed_faces()) of a domain with face areas `domain_areas` as
/// the flow counts them: against the target face areas where they are known (one per face,
/// all positive), else against equal areas. A share of them below limb_free_below makes the
/// domain limb-free.
Eigen::Array<bool, Eigen::Dynamic, 1> flow_compressed_faces(
    const Eigen::VectorXd& domain_areas, const Eigen::VectorXd& target_face_areas);

/// The best relative gain a step shorter than t/2 could still bring, from the quadratic through
/// the flow error at 0 (f0), t/2 (f_half) and t (f_full), both tries rejected: 0 where the model
/// does not descend at 0 or has no minimum, infinite where a try was not finite (no model). The
/// flow's second halving needs at least halving_min_gain of it.
double predicted_step_gain(double f0, double f_full, double f_half);

/// Runs the flow from `domain` (e.g. a spherical parameterization or a CVT mesh) toward
/// `target_h` (#F), with options resolved by resolve_options() (recon/targets.h) or set in
/// full. Throws InvalidInputError (sizes, non-finite target, options, -1 left), SolverError
/// (the eigen solve does not converge within the iteration cap, or non-finite values). Never
/// returns non-finite positions.
DiracResult dirac_reconstruct(const Mesh& domain, const Eigen::VectorXd& target_h,
                              const DiracOptions& options, const DiracProgress& progress = {});

/// r.W / W between a mesh's half-density and a target.
double relative_willmore(const Mesh& mesh, const Eigen::VectorXd& target_h);

/// S^rounds h: `rounds` of area-weighted averaging of H = h/√A over each face and its edge
/// neighbours, back to a half-density by √A (#F; docs/design.md#smoothed-comparison).
Eigen::VectorXd smooth_half_density(const Mesh& mesh, const Eigen::VectorXd& h, int rounds);

/// (Sᵀ)^rounds z, the transpose of smooth_half_density (#F): a flow step along
/// SᵀS(h* − h) descends the smoothed error ½|S(h* − h)|².
Eigen::VectorXd smooth_half_density_transpose(const Mesh& mesh, const Eigen::VectorXd& z,
                                              int rounds);

}  // namespace bonnet
