// bonnet-render MESH.ply [MORE.ply ...] -o OUT.png [--color h|density|none] [--size 400x400]
//     [--captions "input,round trip,baseline"] [--columns n] [--align-to REF.ply]
// Headless PNG of one mesh, or a contact sheet of several side by side (one colour range for
// all, so they compare); see common/render/sheet.h. --align-to rotates every mesh onto a
// reference first (reconstructions have an arbitrary orientation).
#include "cli/stage_app.h"
#include "render/sheet.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("render", "PNG pictures of meshes coloured by mean curvature half-density");
  std::vector<std::string> inputs;
  SheetOptions opt;
  app.cli().add_option("inputs", inputs, "meshes (.ply .off .obj .stl)")->required();
  app.options(opt);

  return app.run(argc, argv, [&](StageRun& run) {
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
