// bonnet-dirac-reconstruct DOMAIN.ply -o SURFACE.ply [--target-h FILE | --target-surface FILE]
//     [--steps K] [--step-length t] [--regularization c] [--operator face|vertex]
// Rebuilds a surface from a domain mesh (a CVT mesh from `cvt`, or an aligned
// parameterization from `align`) and a target mean curvature half-density per face; see
// common/recon/dirac.h and common/recon/targets.h. The output carries face fields "h" (reached),
// "target_h" and, when the domain has it, "target_area" (for area-calibrate); the manifest records
// r.W/W, the eigenvalue, the eigen residual and the time split of every step.
#include "cli/progress.h"
#include "cli/stage_app.h"
#include "core/errors.h"
#include "geometry/curvature.h"
#include "mesh/io.h"
#include "mesh/topology.h"
#include "recon/targets.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("dirac-reconstruct", "Surface from a domain mesh and a target h (spin flow)");
  std::string input;
  DiracOptions opt;
  DiracTargetFiles target_files;
  app.input("input", input, "domain mesh (cvt output or aligned parameterization)");
  app.options(target_files);
  app.options(opt);

  return app.run(argc, argv, [&](StageRun& run) {
    MeshChecks checks;
    checks.reject_degenerate = false;  // conformal maps shrink protrusions to tiny triangles
    MeshFields fields;
    const Mesh domain = read_mesh(input, &fields, checks);
    run.add_input(input);
    const DiracTarget target = resolve_dirac_target(domain, fields, input, target_files);
    for (const auto& f : target.files) run.add_input(f);
    const DiracOptions resolved = resolve_options(opt, target);
    const DiracResult r = dirac_reconstruct(
        domain, target.h, resolved, [](const DiracStepReport& s) { Log::info(describe(s)); });
    const Mesh out = mesh_from_matrices(r.vertices, face_matrix(domain));
    MeshFields of;
    of.set_face("h", mean_curvature_half_density(out));
    of.set_face("target_h", target.h);
    if (const ScalarField* ta = fields.find_face("target_area"))
      of.set_face("target_area", ta->values);
    write_ply(run.outputs.stage(run.output), out, of);
    run.manifest.quality = to_json(r, resolved, target.h, out);
  });
}
