// bonnet-render MESH.ply [MORE.ply ...] -o OUT.png [--color h|density|none] [--size 400x400]
//     [--captions "input,round trip,baseline"] [--columns n] [--align-to REF.ply]
// bonnet-render --tensor NAME.h5 -o NAME.png [--index k] [--tensor-height 320]
// Headless PNG of one mesh, or a contact sheet of several side by side (one colour range for
// all, so they compare); see common/render/sheet.h. --align-to rotates every mesh onto a
// reference first (reconstructions have an arbitrary orientation). --tensor draws a
// representation (a raster, a sample, or a stack: one row per item) instead; see
// common/render/tensor_image.h.
#include "cli/stage_app.h"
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
  app.cli().add_option("inputs", inputs, "meshes (.ply .off .obj .stl)");
  app.options(opt);
  app.options(tensor);

  return app.run(argc, argv, [&](StageRun& run) {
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
