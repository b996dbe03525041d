// bonnet-render MESH.ply [MORE.ply ...] -o OUT.png [--color h|density|none] [--size 400x400]
//     [--captions "input,round trip,baseline"] [--columns n] [--align-to REF.ply]
// bonnet-render --tensor NAME.h5 -o NAME.png [--index k] [--tensor-height 320]
// bonnet-render --latent A/latent.h5 [B/latent.h5] -o OUT.png [--classes MAP.json]
//     [--captions "curvature,coordinates"]
// Headless PNG of one mesh, or a contact sheet of several side by side (one colour range for
// all, so they compare); see common/render/sheet.h. --align-to rotates every mesh onto a
// reference first (reconstructions have an arbitrary orientation). --tensor draws a
// representation (a raster, a sample, or a stack: one row per item) instead; see
// common/render/tensor_image.h. --latent draws latent means (sample --mode encode) on their
// two principal components, one colour per class, with silhouette scores; see
// common/render/latent_plot.h.
#include <sstream>

#include "cli/stage_app.h"
#include "render/latent_plot.h"
#include "render/sheet.h"
#include "render/tensor_image.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("render",
               "PNG pictures of meshes coloured by mean curvature half-density, and of "
               "representation tensors");
  std::vector<std::string> inputs;
  SheetOptions opt;
  TensorPictureOptions tensor;
  std::vector<std::string> latent;
  std::string class_map;
  app.cli().add_option("inputs", inputs, "meshes (.ply .off .obj .stl)");
  app.cli().add_option("--latent", latent,
                       "draw these latent files (latent.h5 of sample --mode encode), one panel "
                       "each, instead of meshes");
  app.cli().add_option("--classes", class_map,
                       "--latent: JSON {\"shape\": \"class\"} (default: the name less its "
                       "trailing digits, '_' and '-')");
  app.options(opt);
  app.options(tensor);

  return app.run(argc, argv, [&](StageRun& run) {
    if (!latent.empty()) {
      if (!inputs.empty() || !tensor.path.empty())
        throw InvalidInputError("render: give meshes, --tensor or --latent, one of them");
      std::vector<std::string> titles;
      std::stringstream ss(opt.captions);
      for (std::string c; std::getline(ss, c, ',');) titles.push_back(c);
      int width = 0, height = 0;
      if (std::sscanf(opt.size.c_str(), "%dx%d", &width, &height) != 2 || width < 200 ||
          height < 200)
        throw InvalidInputError("--size '" + opt.size + "': expected WIDTHxHEIGHT, >= 200x200");
      std::map<std::string, std::string> classes;
      if (!class_map.empty()) {
        classes = read_class_map(class_map);
        run.add_input(class_map);
      }
      // Scatter panels want more room than a mesh picture of the default size.
      if (opt.size == "400x400") width = 640, height = 520;
      const LatentPicture pic = render_latent_files(latent, titles, classes, width, height);
      for (const auto& p : latent) run.add_input(p);
      write_png(run.outputs.stage(run.output), pic.image);
      nlohmann::json panels = nlohmann::json::array();
      for (const auto& p : pic.panels)
        panels.push_back({{"latent", p.path},
                          {"title", p.title},
                          {"points", p.names.size()},
                          {"silhouette", p.silhouette},
                          {"silhouette_plane", p.silhouette_plane},
                          {"pc_variance", p.pc_variance}});
      run.manifest.quality = {{"width", pic.image.width},
                              {"height", pic.image.height},
                              {"classes", pic.classes},
                              {"panels", panels}};
      return;
    }
    if (!tensor.path.empty()) {
      if (!inputs.empty()) throw InvalidInputError("render: give meshes or --tensor, not both");
      const TensorPicture pic = render_tensor_file(tensor, opt.view.range);
      run.add_input(tensor.path);
      write_png(run.outputs.stage(run.output), pic.image);
      run.manifest.quality = {{"width", pic.image.width},
                              {"height", pic.image.height},
                              {"tensor", tensor.path},
                              {"domain", pic.domain},
                              {"items", pic.names},
                              {"channels", pic.channels},
                              {"h_range", pic.h_range},
                              {"channel_min", pic.channel_min},
                              {"channel_max", pic.channel_max}};
      return;
    }
    if (inputs.empty()) throw InvalidInputError("render: no meshes (or --tensor FILE) given");
    const Sheet sheet = render_sheet(inputs, opt);
    for (const auto& in : sheet.inputs) run.add_input(in);
    write_png(run.outputs.stage(run.output), sheet.image);
    run.manifest.quality = {{"width", sheet.image.width},
                            {"height", sheet.image.height},
                            {"meshes", inputs.size()},
                            {"color", enum_name(opt.view.color)},
                            {"range", sheet.range}};
  });
}
