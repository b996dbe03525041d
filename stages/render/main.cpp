// bonnet-render MESH.ply [MORE.ply ...] -o OUT.png [--color h|density|none] [--size 400x400]
//     [--captions "input,round trip,baseline"] [--columns n] [--align-to REF.ply]
// bonnet-render --tensor NAME.h5 -o NAME.png [--index k] [--tensor-height 320]
// bonnet-render --latent A/latent.h5 [B/latent.h5] -o OUT.png [--classes MAP.json]
//     [--captions "curvature,coordinates"]
// Three modes, one library entry point each: a contact sheet of meshes with one colour range
// (common/render/sheet.h), a representation tensor (common/render/tensor_image.h), latent
// means on their two principal components with silhouette scores (common/render/latent_plot.h).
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
  SheetOptions sheet;
  TensorPictureOptions tensor;
  LatentPictureOptions latent;
  app.inputs("inputs", inputs, "meshes (.ply .off .obj .stl)");
  app.options(sheet);
  app.options(tensor);
  app.options(latent);

  return app.run(argc, argv, [&](StageRun& run) {
    const int modes = !inputs.empty() + !tensor.path.empty() + !latent.paths.empty();
    if (modes == 0) throw InvalidInputError("render: no meshes (or --tensor FILE, --latent FILES)");
    if (modes > 1) throw InvalidInputError("render: give meshes, --tensor or --latent, not both");
    auto write = [&](const auto& picture) {
      for (const auto& in : picture.inputs) run.add_input(in);
      write_png(run.outputs.stage(run.output), picture.image);
      run.manifest.quality = picture.quality;
    };
    if (!latent.paths.empty())
      write(render_latent(latent, sheet));
    else if (!tensor.path.empty())
      write(render_tensor_file(tensor, sheet.view.range));
    else
      write(render_sheet(inputs, sheet));
  });
}
