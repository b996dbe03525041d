// bonnet-dirac-reconstruct DOMAIN.ply -o SURFACE.ply [--target-h FILE] [--steps K]
//     [--step-length t] [--regularization c] [--operator face|vertex] [--surface-area A]
// Rebuilds a surface from a domain mesh (a CVT mesh from `cvt`, or an aligned
// parameterization from `align`) and a target mean curvature half-density per face; see
// common/recon/dirac.h. The target h is the domain's face field "h" unless --target-h names a
// PLY with that field, or a surface with the same connectivity (its h and area are used).
// The output carries face fields "h" (reached) and "target_h"; the manifest records r.W/W,
// the eigenvalue, the eigen residual and the time split of every step.
#include <cmath>
#include <sstream>

#include "cli/progress.h"
#include "cli/stage_app.h"
#include "core/errors.h"
#include "geometry/curvature.h"
#include "mesh/io.h"
#include "mesh/topology.h"
#include "recon/dirac.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("dirac-reconstruct", "Surface from a domain mesh and a target h (spin flow)");
  std::string input, target_path, op = "face";
  double surface_area = 0;
  DiracOptions opt;
  app.input("input", input, "domain mesh (cvt output or aligned parameterization)");
  app.param("--target-h", target_path,
            "PLY with face field h, or a surface of the same connectivity (default: the "
            "domain's own field h)");
  app.param("--operator", op, "face (regularized, default) | vertex (Crane et al. 2011 baseline)");
  app.param("--steps", opt.steps, "at most this many accepted flow steps");
  app.param("--step-length", opt.step_length, "t: the fraction of (h* - h) one step prescribes");
  app.param("--max-halvings", opt.max_halvings, "retries with t/2 when a step raises r.W");
  app.param("--regularization", opt.regularization, "c / max|e| (face operator)");
  app.param("--max-inverse-iterations", opt.max_inverse_iterations, "eigen solve cap per step");
  app.param("--surface-area", surface_area,
            "total area of the result (0: the domain's face field target_area, else the "
            "target surface's area, else the domain's)");

  return app.run(argc, argv, [&](StageRun& run) {
    opt.op = parse_spin_operator(op);
    MeshChecks checks;
    checks.reject_degenerate = false;  // conformal maps shrink protrusions to tiny triangles
    MeshFields fields;
    const Mesh domain = read_mesh(input, &fields, checks);
    run.add_input(input);
    const int F = static_cast<int>(domain.n_faces());
    Eigen::VectorXd h;
    double area = surface_area;
    if (const ScalarField* ta = fields.find_face("target_area"); ta && area <= 0) {
      area = 0;
      for (double a : ta->values) area += a;
    }
    if (!target_path.empty()) {
      run.add_input(target_path);
      MeshFields tf;
      const Mesh target = read_mesh(target_path, &tf, checks);
      if (static_cast<int>(target.n_faces()) != F)
        throw InvalidInputError(target_path + ": " + std::to_string(target.n_faces()) +
                                " faces, the domain " + input + " has " + std::to_string(F));
      if (const ScalarField* th = tf.find_face("h")) {
        h = th->vector();
      } else {
        if (face_matrix(target) != face_matrix(domain))
          throw InvalidInputError(target_path + ": connectivity differs from " + input);
        h = mean_curvature_half_density(target);
        if (area <= 0) area = face_areas(target).sum();
      }
    } else if (const ScalarField* th = fields.find_face("h")) {
      h = th->vector();
    } else {
      throw InvalidInputError(input + ": no face field 'h' and no --target-h given");
    }
    if (!h.allFinite()) throw InvalidInputError(input + ": target h has non-finite values");
    opt.target_area = area;

    const DiracResult r = dirac_reconstruct(domain, h, opt, [&](const DiracStepReport& s) {
      std::ostringstream line;
      line << "step t=" << s.step_length << ": r.W/W " << s.relative_willmore
           << (s.accepted ? "" : " (worse, undone)") << ", " << s.inverse_iterations
           << " inverse iterations, " << s.seconds << " s";
      Log::info(line.str());
    });
    if (!r.vertices.allFinite()) throw SolverError("dirac: non-finite vertex positions");
    const Mesh out = mesh_from_matrices(r.vertices, face_matrix(domain));
    const Eigen::VectorXd ho = mean_curvature_half_density(out);
    MeshFields of;
    of.set_face("h", ho);
    of.set_face("target_h", h);
    write_ply(run.outputs.stage(run.output), out, of);

    Json steps = Json::array();
    for (const auto& s : r.steps)
      steps.push_back({{"step_length", s.step_length},
                       {"relative_willmore", s.relative_willmore},
                       {"eigenvalue", s.eigenvalue},
                       {"eigen_residual", s.eigen_residual},
                       {"inverse_iterations", s.inverse_iterations},
                       {"accepted", s.accepted},
                       {"seconds", s.seconds},
                       {"assembly_seconds", s.assembly_seconds},
                       {"factorization_seconds", s.factorization_seconds},
                       {"solve_seconds", s.solve_seconds},
                       {"poisson_seconds", s.poisson_seconds}});
    run.manifest.quality = {
        {"operator", op},
        {"willmore_target", h.squaredNorm()},
        {"relative_willmore_initial", r.initial_relative_willmore},
        {"relative_willmore", r.final_relative_willmore},
        {"relative_willmore_note", "r.W/W = sum_i (h_i - h*_i)^2 / sum_i h*_i^2, per face"},
        {"compressed_face_fraction", r.compressed_face_fraction},
        {"compressed_relative_willmore", r.compressed_relative_willmore},
        {"min_domain_area_ratio", r.min_domain_area_ratio},
        {"compressed_note",
         "faces whose domain area is under 1% of the mean (conformally compressed limbs) and "
         "their part of the final r.W/W"},
        {"surface_area", face_areas(out).sum()},
        {"steps", steps}};
  });
}
