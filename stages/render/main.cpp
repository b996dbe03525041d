// bonnet-render MESH.ply [MORE.ply ...] -o OUT.png [--color h|density|none] [--size 800x800]
//     [--captions "input,round trip,baseline"] [--columns n] [--align-to REF.ply]
// Headless PNG of one mesh, or a contact sheet of several side by side (one colour range for
// all, so they compare); see common/render/render.h. --align-to rotates every mesh onto a
// reference first (reconstructions have an arbitrary orientation).
#include <sstream>

#include "cli/stage_app.h"
#include "core/errors.h"
#include "eval/metrics.h"
#include "mesh/io.h"
#include "mesh/topology.h"
#include "render/render.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("render", "PNG pictures of meshes coloured by mean curvature half-density");
  std::vector<std::string> inputs;
  std::string color = "h", size = "800x800", captions, align_to;
  int columns = 0;
  RenderOptions opt;
  app.cli().add_option("inputs", inputs, "meshes (.ply .off .obj .stl)")->required();
  app.param("--color", color, "h | density | none");
  app.param("--size", size, "WIDTHxHEIGHT of each picture");
  app.param("--captions", captions, "comma-separated captions, one per mesh");
  app.param("--columns", columns, "contact sheet columns (0: all in one row)");
  app.param("--azimuth", opt.azimuth_deg, "view azimuth (degrees)");
  app.param("--elevation", opt.elevation_deg, "view elevation (degrees)");
  app.param("--range", opt.range, "h colour range [-r, r] (0: automatic, shared by all)");
  app.param("--align-to", align_to, "reference mesh every input is rigidly aligned to");

  return app.run(argc, argv, [&](StageRun& run) {
    opt.color = parse_color_by(color);
    if (std::sscanf(size.c_str(), "%dx%d", &opt.width, &opt.height) != 2)
      throw InvalidInputError("--size '" + size + "': expected WIDTHxHEIGHT");
    std::vector<std::string> caps;
    std::stringstream ss(captions);
    for (std::string c; std::getline(ss, c, ',');) caps.push_back(c);
    MeshChecks checks;
    checks.reject_degenerate = false;
    Mesh reference;
    if (!align_to.empty()) {
      reference = read_mesh(align_to, nullptr, checks);
      run.add_input(align_to);
    }
    std::vector<Mesh> meshes;
    std::vector<Eigen::VectorXd> values;
    Eigen::VectorXd all;
    for (const auto& path : inputs) {
      meshes.push_back(read_mesh(path, nullptr, checks));
      run.add_input(path);
      values.push_back(face_colors(meshes.back(), opt.color));
      Eigen::VectorXd joined(all.size() + values.back().size());
      joined << all, values.back();
      all = joined;
    }
    if (opt.range <= 0 && opt.color == ColorBy::H) opt.range = automatic_range(all, opt.color);
    std::vector<Image> pictures;
    for (size_t k = 0; k < meshes.size(); ++k) {
      const Eigen::MatrixXd V =
          align_to.empty() ? vertex_matrix(meshes[k]) : aligned_vertices(reference, meshes[k]);
      RenderOptions o = opt;
      o.caption = k < caps.size() ? caps[k] : "";
      pictures.push_back(render_mesh(V, face_matrix(meshes[k]), values[k], o));
    }
    const Image out =
        pictures.size() == 1
            ? pictures[0]
            : contact_sheet(pictures, columns > 0 ? columns : static_cast<int>(pictures.size()));
    write_png(run.outputs.stage(run.output), out);
    run.manifest.quality = {{"width", out.width},
                            {"height", out.height},
                            {"meshes", inputs.size()},
                            {"color", color},
                            {"range", opt.range}};
  });
}
