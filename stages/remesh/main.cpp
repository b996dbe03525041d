// bonnet-remesh INPUT -o OUT.ply --target-vertices N
// Isotropic remeshing with area equalization; see common/remesh/remesh.h.
#include "cli/progress.h"
#include "cli/stage_app.h"
#include "mesh/io.h"
#include "mesh/topology.h"
#include "remesh/remesh.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("remesh",
               "Isotropic remeshing to a target vertex count, with near-equal face areas");
  std::string input;
  RemeshOptions opt;
  app.input("input", input, "input mesh (.off .obj .ply .stl)");
  app.options(opt);

  return app.run(argc, argv, [&](StageRun& run) {
    const Mesh mesh = read_mesh(input);
    run.add_input(input);
    Log::info(input + ": " + std::to_string(mesh.n_vertices()) + " vertices, " +
              describe_topology(topology(mesh)));
    Progress progress("remeshing", opt.iterations + opt.equalize_iterations + 1, true);
    const Mesh out = remesh(
        mesh, opt, [&](int i, int) { progress.update(i); }, input);
    progress.finish();
    write_ply(run.outputs.stage(run.output), out);
    run.manifest.quality = to_json(evaluate_remesh(mesh, out));
  });
}
