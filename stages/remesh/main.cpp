// bonnet-remesh INPUT -o OUT.ply --target-vertices N
// Isotropic remeshing with area equalization; see common/remesh/remesh.h.
#include "cli/progress.h"
#include "cli/stage_app.h"
#include "core/errors.h"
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
  app.param("--target-vertices", opt.target_vertices, "vertex count to reach");
  app.param("--iterations", opt.iterations, "split/collapse/flip/smooth rounds");
  app.param("--equalize-iterations", opt.equalize_iterations, "area-equalization rounds");
  app.param("--equalize-step", opt.equalize_step, "relaxation of equalization moves, (0, 1]");
  app.param("--hausdorff-tolerance", opt.hausdorff_tolerance,
            "pin a vertex where the input is farther than this (relative to the diagonal)");
  app.param("--refine-rounds", opt.refine_rounds, "rounds of pinning (0 disables)");
  app.param(
      "--max-bend-degrees", opt.max_bend_degrees,
      "no operation creates a sharper fold between faces than this (unless the input has it)");

  return app.run(argc, argv, [&](StageRun& run) {
    const Mesh mesh = read_mesh(input);
    run.add_input(input);
    Log::info(input + ": " + std::to_string(mesh.n_vertices()) + " vertices, " +
              describe_topology(topology(mesh)));
    Progress progress("remeshing", opt.iterations + opt.equalize_iterations + 1, true);
    const Mesh out = remesh(mesh, opt, [&](int i, int) { progress.update(i); });
    progress.finish();

    const RemeshQuality q = evaluate_remesh(mesh, out);
    if (q.output_topology.genus != q.input_topology.genus ||
        q.output_topology.boundary_loops != q.input_topology.boundary_loops)
      throw SolverError(input + ": remeshing changed the topology (" +
                        describe_topology(q.input_topology) + " -> " +
                        describe_topology(q.output_topology) + ")");
    write_ply(run.outputs.stage(run.output), out);
    run.manifest.quality = to_json(q);
  });
}
