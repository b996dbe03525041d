// bonnet-evaluate A.ply [B.ply] [--json] [-o METRICS.json]
// bonnet-evaluate --generated S.ply ... --references R.ply ... [--classes MAP.json]
// Compares a reconstruction B with a reference A after alignment (common/eval/metrics.h):
// CD-L1, CD-L2, Hausdorff, r.W and r.W/W when the connectivity matches, area distortion; and
// B's validity (common/eval/validity.h; A's boundary count expected). With one mesh, its
// validity alone. With --generated, generated meshes against reference meshes in CD-L1
// (common/eval/generation.h): class mix, COV, MMD, 1-NNA. Prints JSON to stdout; with -o
// writes it (and a manifest) instead, as a pipeline output (--json prints it as well).
#include <filesystem>
#include <iostream>

#include "cli/progress.h"
#include "cli/stage_app.h"
#include "core/files.h"
#include "core/threads.h"
#include "eval/generation.h"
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
  SetChamferOptions set;
  std::vector<std::string> samples, references;
  app.input("reference", a_path, "reference mesh A (e.g. the remeshed input)", false);
  app.input("result", b_path, "reconstruction B (without it: A's validity only)", false);
  app.flag("--json", json_only, "print the JSON to stdout even with -o");
  app.inputs("--generated", samples,
             "generated meshes, judged against --references in CD-L1 (instead of A, B)");
  app.inputs("--references", references,
             "reference meshes of --generated (e.g. held-out remeshes; class by name)");
  bool nearest_only = false;
  app.flag("--nearest-only", nearest_only,
           "with --generated: only each sample's nearest reference and its distance "
           "(no pairs among the references: for a training set)");
  app.options(opt);
  app.options(set);
  app.optional_output();

  return app.run(argc, argv, [&](StageRun& run) {
    MeshChecks checks;
    checks.reject_degenerate = false;
    // A result of several components is judged invalid, not refused as input.
    MeshChecks result_checks = checks;
    result_checks.single_component = false;
    Json j;
    if (!samples.empty() || !references.empty()) {
      if (!a_path.empty())
        throw InvalidInputError("evaluate: give either A [B] or --generated and --references");
      std::vector<Mesh> s, r;
      std::vector<std::string> names;
      for (const auto& p : samples) {
        run.add_input(p);
        s.push_back(read_mesh(p, nullptr, result_checks));
      }
      for (const auto& p : references) {
        run.add_input(p);
        r.push_back(read_mesh(p, nullptr, checks));
        names.push_back(std::filesystem::path(p).stem().string());
      }
      set.threads = available_threads(run.threads);
      Progress progress("pairwise Chamfer distances (permille)", 1000, !run.quiet);
      j["samples"] = to_json(
          judge_generated_meshes(s, r, names, set, nearest_only,
                                 [&](int64_t done, int64_t total) {
                                   if (done == total)
                                     progress.finish();
                                   else
                                     progress.update(static_cast<long>(done * 1000 / total));
                                 }),
          "CD-L1 of unit-RMS-radius surfaces after rigid alignment");
    } else {
      if (a_path.empty())
        throw InvalidInputError("evaluate: no reference mesh A (or --generated and --references)");
      run.add_input(a_path);
      if (b_path.empty()) {
        j["validity"] = to_json(check_validity(read_mesh(a_path, nullptr, result_checks)));
      } else {
        const Mesh a = read_mesh(a_path, nullptr, checks);
        const Mesh b = read_mesh(b_path, nullptr, result_checks);
        run.add_input(b_path);
        j = to_json(evaluate_shapes(a, b, opt));
        j["validity"] = to_json(check_validity(b, topology(a).boundary_loops));
      }
    }
    if (run.output.empty() || json_only) std::cout << j.dump(2) << std::endl;
    if (!run.output.empty()) {
      write_file(run.outputs.stage(run.output), j.dump(2) + "\n");
    }
    run.manifest.quality = j;
  });
}
