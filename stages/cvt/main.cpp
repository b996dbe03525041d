// bonnet-cvt REP.h5 -o DOMAIN.ply [--iterations 10] [--seed S] [--density-scale m]
// A domain mesh from a representation: density-sampled points, density-weighted Lloyd
// iterations, Delaunay triangulation; see common/recon/cvt.h. The output carries face fields
// "h" (target half-density) and "target_area" (the surface area each face stands for), which
// bonnet-dirac-reconstruct reads.
#include "cli/stage_app.h"
#include "mesh/io.h"
#include "raster/representation.h"
#include "recon/cvt.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("cvt", "Density-weighted CVT domain mesh from a representation tensor");
  std::string input;
  CvtOptions opt;
  app.input("input", input, "representation (.h5) from rasterize-to-icosphere or sample");
  app.options(opt);

  return app.run(argc, argv, [&](StageRun& run) {
    const Representation rep = read_representation(input);
    run.add_input(input);
    opt.seed = run.seed;
    const CvtResult r = cvt_from_representation(rep, opt);
    MeshFields fields;
    Mesh out = r.mesh;
    if (is_coords(rep)) {  // the coordinate baseline: the surface itself, nothing to rebuild
      set_vertex_matrix(out, r.positions);
    } else {
      fields.set_face("h", r.target_h);
      fields.set_face("target_area", r.target_area);
    }
    write_ply(run.outputs.stage(run.output), out, fields);
    run.manifest.quality = {
        {"domain", rep.domain},
        {"output", is_coords(rep) ? "surface (coordinate channels)" : "domain mesh with target h"},
        {"expected_points", r.expected_points},
        {"vertices", r.mesh.n_vertices()},
        {"faces", r.mesh.n_faces()},
        {"iterations", r.iterations},
        {"last_move", r.last_move},
        {"last_move_note", "mean site move / mean spacing, last iteration"},
        {"converged", r.converged},
        {"min_angle_deg", r.min_angle_deg},
        {"fraction_min_angle_ge_25", r.fraction_min_angle_ge_25},
        {"surface_area", r.target_area.sum()}};
  });
}
