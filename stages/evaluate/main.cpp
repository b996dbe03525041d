// bonnet-evaluate A.ply B.ply [--json] [-o METRICS.json]
// Compares a reconstruction B with a reference A after alignment (common/eval/metrics.h):
// CD-L1, CD-L2, Hausdorff, r.W and r.W/W when the connectivity matches, area distortion.
// Prints JSON to stdout; with -o writes it (and a manifest) instead, as a pipeline output
// (--json prints it as well).
#include <fstream>
#include <iostream>

#include "cli/stage_app.h"
#include "eval/metrics.h"
#include "mesh/io.h"
#include "mesh/topology.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("evaluate", "Distances and curvature error between a reference and a result");
  std::string a_path, b_path;
  bool json_only = false;
  EvalOptions opt;
  app.input("reference", a_path, "reference mesh A (e.g. the remeshed input)");
  app.input("result", b_path, "reconstruction B");
  app.cli().add_flag("--json", json_only, "print the JSON to stdout even with -o");
  app.options(opt);
  app.cli().get_option("--output")->required(false);

  return app.run(argc, argv, [&](StageRun& run) {
    MeshChecks checks;
    checks.reject_degenerate = false;
    const Mesh a = read_mesh(a_path, nullptr, checks);
    const Mesh b = read_mesh(b_path, nullptr, checks);
    run.add_input(a_path);
    run.add_input(b_path);
    const ShapeMetrics m = evaluate_shapes(a, b, opt);
    const Json j = to_json(m);
    if (run.output.empty() || json_only) std::cout << j.dump(2) << std::endl;
    if (!run.output.empty()) {
      std::ofstream(run.outputs.stage(run.output)) << j.dump(2) << "\n";
    }
    run.manifest.quality = j;
  });
}
