// bonnet-rasterize-to-icosphere REMESHED.ply ALIGNED.ply -o NAME.h5 [--level 2] [--patch 32] [--knn
// 8] The representation tensor: sphere [20·4^L, 2, P, P], disk [2, n, n] on the Schwarz–Christoffel
// square (channels h, log density); see common/raster/representation.h.
#include "cli/stage_app.h"
#include "core/errors.h"
#include "mesh/topology.h"
#include "param/parameterize.h"
#include "raster/representation.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("rasterize-to-icosphere",
               "Rasterize h and log density onto the icosphere (or disk) grid");
  std::string surface_path, aligned_path;
  RasterOptions opt;
  app.input("surface", surface_path, "remeshed surface");
  app.input("aligned", aligned_path, "its aligned parameterization (same vertex order)");
  app.options(opt);

  return app.run(argc, argv, [&](StageRun& run) {
    const Mesh surface = read_mesh(surface_path);
    MeshChecks loose;
    loose.reject_degenerate = false;  // parameterizations shrink protrusions to tiny triangles
    const Mesh aligned = read_mesh(aligned_path, nullptr, loose);
    run.add_input(surface_path);
    run.add_input(aligned_path);
    const Domain d = check_parameterization(aligned, surface, aligned_path, surface_path);
    Representation rep = d == Domain::kSphere
                             ? rasterize_sphere(surface, vertex_matrix(aligned), opt)
                             : rasterize_disk(surface, vertex_matrix(aligned), opt);
    rep.provenance = {{"params", run.manifest.params}, {"inputs", Json::array()}};
    for (const auto& in : run.manifest.inputs)
      rep.provenance["inputs"].push_back({{"path", in.path}, {"sha256", in.sha256}});
    write_representation(run.outputs.stage(run.output), rep);
    Json range = Json::object();
    const auto ranges = channel_ranges(rep);
    for (size_t c = 0; c < ranges.size(); ++c)
      range[rep.channels[c]] = {ranges[c].first, ranges[c].second};
    run.manifest.quality = {{"shape", rep.tensor.shape},
                            {"patch_half_width", rep.half_width},
                            {"channel_range", range},
                            {"vertex_count", rep.vertex_count},
                            {"surface_area", rep.surface_area},
                            {"compressed_face_share", rep.compressed_face_share},
                            {"density_grid", is_coords(rep)       ? "none"
                                             : rep.density_fitted ? "fit"
                                                                  : "idw"}};
  });
}
