// bonnet-area-calibrate SURFACE.ply -o FINAL.ply [--mode prescribed|paper] [--rounds n]
// Corrects the area distortion left by dirac-reconstruct; see common/recon/area_calibration.h.
// The target is the surface's face field "target_area" (forwarded from the cvt domain by
// dirac-reconstruct), else equal face areas (the remeshed input is equal-area). The manifest
// reports the area distortion and r.W/W against the face field "target_h" before and after.
#include "cli/stage_app.h"
#include "geometry/curvature.h"
#include "mesh/io.h"
#include "mesh/topology.h"
#include "recon/targets.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("area-calibrate", "Area calibration of a reconstructed surface (E_u energy)");
  std::string input;
  AreaCalibrationOptions opt;
  CalibrationTargetFiles target_files;
  app.input("input", input, "surface from dirac-reconstruct");
  app.options(opt);
  app.options(target_files);

  return app.run(argc, argv, [&](StageRun& run) {
    MeshFields fields;
    MeshChecks relaxed;
    relaxed.reject_degenerate = false;  // tiny faces are what calibration is there to fix
    const Mesh surface = read_mesh(input, &fields, relaxed);
    run.add_input(input);
    if (!target_files.target_areas.empty()) run.add_input(target_files.target_areas);
    opt.target_face_areas =
        resolve_target_areas(fields, input, surface.n_faces(), target_files.target_areas);
    const AreaCalibrationResult r = calibrate_areas(surface, opt);
    const Mesh out = mesh_from_matrices(r.vertices, face_matrix(surface));
    MeshFields of;
    of.set_face("h", mean_curvature_half_density(out));
    Json q = to_json(r, opt);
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
