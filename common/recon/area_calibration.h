#pragma once
// Area calibration (docs/design.md#area-calibration; the paper's E_u after Chern et al. 2015): a
// vertex-based spin transformation of the current surface f whose length scale |φ|² = e^u brings
// the vertex areas to their targets, with u_v = ½ log(a*_v / a_v) (mean removed), a_v = ⅓ of the
// adjacent face areas and a*_v = (faces at v)·Ā_F/3 for the equal-area target (or the given
// per-face target areas). The energy E_u = ∫ |dφ + ½ G df φ|², G = grad u per triangle, is
// assembled per triangle in an orthonormal tangent frame and integrated exactly by the
// edge-midpoint rule into a symmetric PSD 4V x 4V matrix K.
//   paper:      φ = the smallest eigenvector of K φ = λ M φ, M = lumped vertex areas ⊗ I₄.
//   prescribed: φ = e^{u/2} ψ with ψ the smallest eigenvector of
//               diag(e^{u/2}) K diag(e^{u/2}) ψ = λ diag(a_v e^{u_v}) ψ, normalized to unit
//               quaternions per vertex: the scale is imposed and E_u only picks rotations.
// New positions from the edges ẽ = Im(⅓φ̄_a e φ_a + ⅙φ̄_a e φ_b + ⅙φ̄_b e φ_a + ⅓φ̄_b e φ_b) by the
// cotan Poisson solve, then recentred and rescaled to the input's area.
#include <string>

#include <Eigen/Core>
#include <Eigen/Sparse>

#include <nlohmann/json.hpp>

#include "linalg/quaternion_matrix.h"
#include "mesh/io.h"
#include "mesh/mesh.h"
#include "recon/spin.h"

namespace bonnet {

enum class CalibrationMode { kPaper, kPrescribed };
NLOHMANN_JSON_SERIALIZE_ENUM(CalibrationMode, {{CalibrationMode::kPaper, "paper"},
                                               {CalibrationMode::kPrescribed, "prescribed"}})

struct AreaCalibrationOptions {
  CalibrationMode mode = CalibrationMode::kPrescribed;
  int rounds = 1;
  int max_inverse_iterations = 50;
  Eigen::VectorXd target_face_areas;  ///< #F (any scale) or empty for equal areas
};

/// The flags of AreaCalibrationOptions with their help: the one place they are described.
template <class F>
void for_each_option(AreaCalibrationOptions& o, F&& f) {
  f("mode", o.mode, "prescribed (scale imposed) | paper (smallest eigenvector of E_u)");
  f("rounds", o.rounds, "calibrations applied one after the other");
  f("max-inverse-iterations", o.max_inverse_iterations, "eigen solve cap per round");
}

struct AreaCalibrationResult {
  Eigen::MatrixXd vertices;                                ///< #V x 3
  double area_log_std_before = 0, area_log_std_after = 0;  ///< std log(A_i / A*_i)
  double eigenvalue = 0, eigen_residual = 0;
  int inverse_iterations = 0;
  double seconds = 0;
};

/// The E_u matrix K for log scale factors u (#V), written into `K` (built for `mesh`'s
/// connectivity) and returned in complex form (2V x 2V).
const ComplexSparse& calibration_energy(const Mesh& mesh, const Eigen::VectorXd& u,
                                        VertexBlocks& K);

/// Throws InvalidInputError (sizes, non-positive targets), SolverError (eigen solve).
AreaCalibrationResult calibrate_areas(const Mesh& surface, const AreaCalibrationOptions& options);

}  // namespace bonnet
