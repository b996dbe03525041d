// bonnet-align PARAM.ply --surface REMESHED.ply -o ALIGNED.ply --mode canonical|landmarks|none
//              [--landmarks L.json] [--reference REF_ALIGNED.ply]
// Möbius normalization of a parameterization; see common/param/mobius.h. The output carries
// the surface's mean curvature half-density as the face field "h".
#include "cli/stage_app.h"
#include "mesh/io.h"
#include "mesh/topology.h"
#include "param/parameterize.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("align", "Moebius alignment of a spherical or disk parameterization");
  std::string input, surface_path;
  AlignOptions opt;
  app.input("input", input, "parameterization from bonnet-conformal-map");
  app.input("--surface", surface_path, "the remeshed surface it parameterizes");
  app.options(opt);

  return app.run(argc, argv, [&](StageRun& run) {
    MeshChecks checks;
    checks.reject_degenerate = false;  // conformal maps shrink protrusions to tiny triangles
    const Mesh param = read_mesh(input, nullptr, checks);
    const Mesh surface = read_mesh(surface_path);
    run.add_input(input);
    run.add_input(surface_path);
    if (!opt.landmarks.empty()) run.add_input(opt.landmarks);
    if (!opt.reference.empty()) run.add_input(opt.reference);
    const Domain domain = check_parameterization(param, surface, input, surface_path);
    const AlignResult r = align_parameterization(param, surface, domain, opt);
    MeshFields fields;
    fields.set_face("h", r.h);
    write_ply(run.outputs.stage(run.output), mesh_from_matrices(r.uv, face_matrix(surface)),
              fields);
    run.manifest.quality = r.report;
  });
}
