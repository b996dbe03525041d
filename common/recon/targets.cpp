#include "recon/targets.h"

#include <cmath>
#include <sstream>

#include "core/enum_names.h"
#include "core/errors.h"
#include "geometry/curvature.h"
#include "mesh/topology.h"

namespace bonnet {

namespace {
// resolve_options()'s tolerances. A tensor's h on a closed limb-free domain is no surface's h
// on that mesh: the flow creeps toward a floor (r.W/W gains of 0.1-0.5 % per step for its
// last 15-20 steps) and those steps leave CD-L1 within 0.01 % (docs/results.md, "the round
// trip's tolerance"). On disks the late steps still fix the metric, and a target of the
// domain's own tessellation is reachable, so both keep the finer tolerance.
constexpr double kTensorTargetTolerance = 5e-3, kOwnTargetTolerance = 1e-3;
// The pin's part on a limb-free disk with a tensor's target: twice the log area misfit, since
// the least-squares pin realizes only part of what it asks against E.
constexpr double kTensorDiskDensityStep = 2;
}  // namespace

DiracTarget resolve_dirac_target(const Mesh& domain, const MeshFields& fields,
                                 const std::string& domain_path, const DiracTargetFiles& files) {
  if (!files.target_h.empty() && !files.target_surface.empty())
    throw InvalidInputError("give --target-h or --target-surface, not both");
  const size_t F = domain.n_faces();
  DiracTarget t;
  if (const ScalarField* ta = fields.find_face("target_area")) t.face_areas = ta->vector();
  MeshChecks checks;
  checks.reject_degenerate = false;  // conformal maps shrink protrusions to tiny triangles
  const std::string& path = files.target_h.empty() ? files.target_surface : files.target_h;
  if (!path.empty()) {
    t.files.push_back(path);
    MeshFields tf;
    const Mesh target = read_mesh(path, &tf, checks);
    if (target.n_faces() != F)
      throw InvalidInputError(path + ": " + std::to_string(target.n_faces()) +
                              " faces, the domain " + domain_path + " has " + std::to_string(F));
    if (!files.target_h.empty()) {
      const ScalarField* th = tf.find_face("h");
      if (!th) throw InvalidInputError(path + ": no face field 'h'");
      t.h = th->vector();
    } else {
      if (face_matrix(target) != face_matrix(domain))
        throw InvalidInputError(path + ": connectivity differs from " + domain_path);
      t.h = mean_curvature_half_density(target);
      t.own_tessellation = true;
      if (t.face_areas.size() == 0) t.face_areas = face_areas(target);
    }
  } else if (const ScalarField* th = fields.find_face("h")) {
    t.h = th->vector();
  } else {
    throw InvalidInputError(domain_path +
                            ": no face field 'h' and no --target-h or --target-surface given");
  }
  if (!t.h.allFinite())
    throw InvalidInputError(
        file_message(path.empty() ? domain_path : path, "target h has non-finite values"));
  t.closed = topology(domain).boundary_loops == 0;
  t.compressed_share =
      flow_compressed_faces(face_areas(domain), t.face_areas).cast<double>().mean();
  return t;
}

DiracOptions resolve_options(DiracOptions o, const DiracTarget& target) {
  const bool limb_free = target.compressed_share < o.limb_free_below;
  // A tensor's h on a limb-free disk loses the crests' sharpness, while its density keeps the
  // metric: the flow compares h after two rounds and pins the areas harder (docs/design.md#disks).
  const bool tensor_disk = !target.own_tessellation && !target.closed && limb_free;
  if (o.curvature_smoothing < 0)
    o.curvature_smoothing = target.own_tessellation ? 0 : tensor_disk ? 2 : 1;
  if (o.density_step < 0) o.density_step = tensor_disk ? kTensorDiskDensityStep : 0;
  // Unsmoothed, ρ carries the face-to-face part of the error at full weight, where SᵀS damps
  // it; a step of 0.5 there moves the metric too far on disks and folds (docs/notes.md).
  if (o.step_length == -1) o.step_length = o.curvature_smoothing == 0 ? 0.25 : 0.5;
  if (o.target_area <= 0) o.target_area = target.face_areas.sum();  // 0 when empty
  if (o.tolerance < 0)
    o.tolerance = !target.own_tessellation && target.closed && limb_free ? kTensorTargetTolerance
                                                                         : kOwnTargetTolerance;
  o.target_face_areas = target.face_areas;
  return o;
}

Eigen::VectorXd resolve_target_areas(const MeshFields& fields, const std::string& input,
                                     size_t face_count, const std::string& target_areas) {
  if (target_areas.empty()) {
    const ScalarField* ta = fields.find_face("target_area");
    return ta ? ta->vector() : Eigen::VectorXd();
  }
  MeshChecks relaxed;
  relaxed.reject_degenerate = false;
  MeshFields tf;
  read_mesh(target_areas, &tf, relaxed);
  const ScalarField* ta = tf.find_face("target_area");
  if (!ta) throw InvalidInputError(target_areas + ": no face field 'target_area'");
  if (ta->values.size() != face_count)
    throw InvalidInputError(target_areas + ": " + std::to_string(ta->values.size()) +
                            " target areas, " + input + " has " + std::to_string(face_count) +
                            " faces");
  return ta->vector();
}

std::string describe(const DiracStepReport& s) {
  std::ostringstream line;
  line << "step t=" << s.step_length << ": r.W/W " << s.relative_willmore
       << (s.accepted ? "" : " (undone)") << ", " << s.inverse_iterations << " inverse iterations, "
       << s.seconds << " s";
  return line.str();
}

nlohmann::json to_json(const DiracResult& r, const DiracOptions& options,
                       const Eigen::VectorXd& target_h, const Mesh& out) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : r.steps)
    steps.push_back({{"step_length", s.step_length},
                     {"regularization", s.regularization},
                     {"relative_willmore", s.relative_willmore},
                     {"relative_willmore_faces", s.relative_willmore_faces},
                     {"area_log_std", std::isfinite(s.area_log_std) ? nlohmann::json(s.area_log_std)
                                                                    : nlohmann::json()},
                     {"displacement", s.displacement},
                     {"eigenvalue", s.eigenvalue},
                     {"second_eigenvalue", std::isfinite(s.second_eigenvalue)
                                               ? nlohmann::json(s.second_eigenvalue)
                                               : nlohmann::json()},
                     {"eigen_residual", s.eigen_residual},
                     {"inverse_iterations", s.inverse_iterations},
                     {"arpack_fallback", s.arpack_fallback},
                     {"accepted", s.accepted},
                     {"seconds", s.seconds},
                     {"assembly_seconds", s.assembly_seconds},
                     {"factorization_seconds", s.factorization_seconds},
                     {"solve_seconds", s.solve_seconds},
                     {"poisson_seconds", s.poisson_seconds},
                     {"density_seconds", s.density_seconds}});
  return {{"operator", enum_name(options.op)},
          {"eigensolver", enum_name(options.eigensolver)},
          {"willmore_target", target_h.squaredNorm()},
          {"relative_willmore_initial", r.initial_relative_willmore},
          {"relative_willmore", r.final_relative_willmore},
          {"relative_willmore_note",
           "r.W/W = sum_i (h_i - h*_i)^2 / sum_i h*_i^2, per face, after curvature_smoothing "
           "rounds of face averaging of both (the flow's error); relative_willmore_faces: "
           "without the averaging"},
          {"curvature_smoothing", r.curvature_smoothing},
          {"step_length", r.step_length},
          {"tolerance", options.tolerance},
          {"relative_willmore_faces", r.final_face_relative_willmore},
          {"compressed_face_share", r.compressed_face_share},
          {"compressed_relative_willmore", r.compressed_relative_willmore},
          {"min_domain_area_ratio", r.min_domain_area_ratio},
          {"compressed_note",
           "faces compressed 100-fold by the map, against the target areas where known "
           "(conformally compressed limbs), and their part of the final r.W/W"},
          {"surface_area", face_areas(out).sum()},
          {"steps", steps}};
}

nlohmann::json to_json(const AreaCalibrationResult& r, const AreaCalibrationOptions& options) {
  return {{"mode", enum_name(options.mode)},
          {"area_log_std_before", r.area_log_std_before},
          {"area_log_std_after", r.area_log_std_after},
          {"area_note", "std of log(A_i / A*_i), areas normalized to unit sum"},
          {"eigenvalue", r.eigenvalue},
          {"eigen_residual", r.eigen_residual},
          {"inverse_iterations", r.inverse_iterations},
          {"seconds", r.seconds}};
}

}  // namespace bonnet
