// bonnet-evaluate A.ply [B.ply] [--json] [-o METRICS.json]
// Compares a reconstruction B with a reference A after alignment (common/eval/metrics.h):
// CD-L1, CD-L2, Hausdorff, r.W and r.W/W when the connectivity matches, area distortion; and
// B's validity (common/eval/validity.h; A's boundary count expected). With one mesh, its
// validity alone. Prints JSON to stdout; with -o writes it (and a manifest) instead, as a
// pipeline output (--json prints it as well).
#include <iostream>

#include "cli/stage_app.h"
#include "core/files.h"
#include "eval/metrics.h"
#include "eval/validity.h"
#include "mesh/io.h"
#include "mesh/topology.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("evaluate", "Distances and curvature error between a reference and a result");
  std::string a_path, b_path;
  bool json_only = false;
  EvalOptions opt;
  app.input("reference", a_path, "reference mesh A (e.g. the remeshed input)");
  app.input("result", b_path, "reconstruction B (without it: A's validity only)")->required(false);
  app.cli().add_flag("--json", json_only, "print the JSON to stdout even with -o");
  app.options(opt);
  app.cli().get_option("--output")->required(false);

  return app.run(argc, argv, [&](StageRun& run) {
    MeshChecks checks;
    checks.reject_degenerate = false;
    run.add_input(a_path);
    // A result of several components is judged invalid, not refused as input.
    MeshChecks result_checks = checks;
    result_checks.single_component = false;
    Json j;
    if (b_path.empty()) {
      j["validity"] = to_json(check_validity(read_mesh(a_path, nullptr, result_checks)));
    } else {
      const Mesh a = read_mesh(a_path, nullptr, checks);
      const Mesh b = read_mesh(b_path, nullptr, result_checks);
      run.add_input(b_path);
      j = to_json(evaluate_shapes(a, b, opt));
      j["validity"] = to_json(check_validity(b, topology(a).boundary_loops));
    }
    if (run.output.empty() || json_only) std::cout << j.dump(2) << std::endl;
    if (!run.output.empty()) {
      write_file(run.outputs.stage(run.output), j.dump(2) + "\n");
    }
    run.manifest.quality = j;
  });
}
