// bonnet-interpolate A.h5 B.h5 -o OUT_DIR [--steps 5]
// Interpolation in representation space (the paper's "interpolation" figure): the tensors
// of two shapes aligned alike (align --mode landmarks) blended at t = 0, 1/(k−1), ..., 1.
// Writes OUT_DIR/blends.json (the index, with t per blend) and OUT_DIR/blend_<i>.h5 in the
// format of rasterize-to-icosphere, so cvt -> dirac-reconstruct -> area-calibrate turn them
// into meshes; see blend_representations in common/raster/representation.h.
#include <cstdio>

#include "cli/stage_app.h"
#include "core/files.h"
#include "raster/representation.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("interpolate",
               "Blend two representation tensors (interpolation in representation space)");
  std::string a_path, b_path;
  InterpolateOptions opt;
  app.input("first", a_path, "representation of the first shape (.h5)");
  app.input("second", b_path, "representation of the second shape (.h5)");
  app.options(opt);
  return app.run(argc, argv, [&](StageRun& run) {
    if (opt.steps < 2) throw InvalidInputError("interpolate: --steps must be at least 2");
    run.add_input(a_path);
    run.add_input(b_path);
    const Representation a = read_representation(a_path), b = read_representation(b_path);
    const std::string index = run.outputs.stage(run.output + "/blends.json");
    nlohmann::json blends = nlohmann::json::array();
    for (int i = 0; i < opt.steps; ++i) {
      const double t = static_cast<double>(i) / (opt.steps - 1);
      Representation r = blend_representations(a, b, t);
      r.provenance = {{"inputs", {a_path, b_path}}, {"t", t}};
      char id[32];
      std::snprintf(id, sizeof(id), "blend_%03d", i);
      write_representation(run.outputs.stage(run.output + "/" + id + ".h5"), r);
      blends.push_back({{"id", id},
                        {"file", std::string(id) + ".h5"},
                        {"t", t},
                        {"vertex_count", r.vertex_count},
                        {"surface_area", r.surface_area}});
    }
    write_file(index,
               nlohmann::json{{"inputs", {a_path, b_path}}, {"blends", blends}}.dump(2) + "\n");
    run.manifest.quality = {{"count", opt.steps}, {"blends", blends}};
  });
}
