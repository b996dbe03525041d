// bonnet-conformal-map REMESHED.ply -o PARAM.ply [--domain auto|sphere|disk] [--method flash|cmcf]
// Conformal parameterization onto the unit sphere (genus 0, closed) or the unit disk (genus 0,
// one boundary loop); same connectivity and vertex order. See common/param/conformal_map.h.
#include "cli/progress.h"
#include "cli/stage_app.h"
#include "mesh/io.h"
#include "mesh/topology.h"
#include "param/parameterize.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("conformal-map", "Conformal map of a genus-0 mesh onto the unit sphere or disk");
  std::string input;
  ParameterizeOptions opt;
  app.input("input", input, "remeshed surface (.ply .off .obj .stl)");
  app.options(opt);

  return app.run(argc, argv, [&](StageRun& run) {
    const Mesh mesh = read_mesh(input);
    run.add_input(input);
    const Parameterization p = parameterize(mesh, opt, input);
    Log::info(input + ": " + domain_name(p.domain) + " map, mean angle error " +
              std::to_string(p.quality.mean_angle_error_deg) + " deg, " +
              std::to_string(p.quality.flipped_triangles) + " flipped");
    write_ply(run.outputs.stage(run.output), mesh_from_matrices(p.uv, face_matrix(mesh)));
    run.manifest.quality = to_json(p.quality);
    run.manifest.quality["domain"] = domain_name(p.domain);
    run.manifest.quality["method"] = p.method;
    if (!p.fallback_reason.empty()) {
      run.manifest.quality["fallback_reason"] = p.fallback_reason;
      Log::info("fell back to " + p.method + " (" + p.fallback_reason + ")");
    }
    run.manifest.quality["solver"] = {{"puncture_face", p.solve.puncture_face},
                                      {"iterations", p.solve.iterations},
                                      {"fixed_point_change", p.solve.fixed_point_change},
                                      {"max_residual", p.solve.max_residual},
                                      {"untangled_vertices", p.solve.untangled_vertices},
                                      {"relaxation_sweeps", p.solve.relaxation_sweeps}};
    if (p.domain == Domain::kSphere && p.method != "cmcf")
      run.manifest.quality["solver"]["intrinsic_flips"] = p.solve.intrinsic_flips;
    if (p.domain == Domain::kDisk && p.method == "mean-value") {
      run.manifest.quality["solver"]["harmonic_share"] = p.solve.harmonic_share;
      run.manifest.quality["solver"]["boundary_floor"] = p.solve.boundary_floor;
    }
  });
}
