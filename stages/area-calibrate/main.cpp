// bonnet-area-calibrate SURFACE.ply -o FINAL.ply [--mode prescribed|paper] [--rounds n]
//     [--target-areas DOMAIN.ply]
// Corrects the area distortion left by dirac-reconstruct; see common/recon/area_calibration.h.
// The target is equal face areas (the remeshed input is equal-area), or the face field
// "target_area" of a mesh with the same face count (the cvt domain). The manifest reports the
// area distortion and r.W/W against the surface's face field "target_h" before and after.
#include "cli/stage_app.h"
#include "core/errors.h"
#include "geometry/curvature.h"
#include "mesh/io.h"
#include "mesh/topology.h"
#include "recon/area_calibration.h"
#include "recon/dirac.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("area-calibrate", "Area calibration of a reconstructed surface (E_u energy)");
  std::string input, mode = "prescribed", targets;
  AreaCalibrationOptions opt;
  app.input("input", input, "surface from dirac-reconstruct");
  app.param("--mode", mode, "prescribed (scale imposed) | paper (smallest eigenvector of E_u)");
  app.param("--rounds", opt.rounds, "calibrations applied one after the other");
  app.param("--target-areas", targets, "mesh with face field target_area (default: equal areas)");

  return app.run(argc, argv, [&](StageRun& run) {
    opt.mode = parse_calibration_mode(mode);
    MeshFields fields;
    MeshChecks relaxed;
    relaxed.reject_degenerate = false;  // tiny faces are what calibration is there to fix
    const Mesh surface = read_mesh(input, &fields, relaxed);
    run.add_input(input);
    if (!targets.empty()) {
      run.add_input(targets);
      MeshFields tf;
      const Mesh t = read_mesh(targets, &tf, relaxed);
      const ScalarField* ta = tf.find_face("target_area");
      if (!ta) throw InvalidInputError(targets + ": no face field 'target_area'");
      if (ta->values.size() != surface.n_faces())
        throw InvalidInputError(targets + ": " + std::to_string(ta->values.size()) +
                                " target areas, " + input + " has " +
                                std::to_string(surface.n_faces()) + " faces");
      opt.target_face_areas = ta->vector();
    }
    const AreaCalibrationResult r = calibrate_areas(surface, opt);
    const Mesh out = mesh_from_matrices(r.vertices, face_matrix(surface));
    const Eigen::VectorXd ho = mean_curvature_half_density(out);
    MeshFields of;
    of.set_face("h", ho);
    Json q = {{"mode", mode},
              {"area_log_std_before", r.area_log_std_before},
              {"area_log_std_after", r.area_log_std_after},
              {"area_note", "std of log(A_i / A*_i), areas normalized to unit sum"},
              {"eigenvalue", r.eigenvalue},
              {"eigen_residual", r.eigen_residual},
              {"inverse_iterations", r.inverse_iterations},
              {"seconds", r.seconds}};
    if (const ScalarField* th = fields.find_face("target_h")) {
      const Eigen::VectorXd h = th->vector();
      of.set_face("target_h", h);
      q["relative_willmore_before"] = relative_willmore(surface, h);
      q["relative_willmore_after"] = relative_willmore(out, h);
    }
    write_ply(run.outputs.stage(run.output), out, of);
    run.manifest.quality = q;
  });
}
