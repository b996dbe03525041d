// bonnet-stack A.h5 B.h5 ... -o STACK.h5 [--names a,b,...] [--domain sphere|disk]
// Gathers representation tensors into one [N, ...] dataset with a `names` list (the
// training set of train-vae); see common/raster/representation.h.
#include <filesystem>
#include <sstream>

#include "cli/stage_app.h"
#include "raster/representation.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("stack", "Stack representation tensors into one dataset");
  std::vector<std::string> inputs;
  StackOptions opt;
  app.inputs("inputs", inputs, "representation files (.h5)", true);
  app.options(opt);
  return app.run(argc, argv, [&](StageRun& run) {
    std::vector<std::string> names;
    if (opt.names.empty()) {
      for (const auto& p : inputs) names.push_back(std::filesystem::path(p).stem().string());
    } else {
      std::stringstream ss(opt.names);
      for (std::string n; std::getline(ss, n, ',');) names.push_back(n);
    }
    for (const auto& p : inputs) run.add_input(p);
    std::vector<std::string> skipped;
    stack_representations(inputs, names, run.outputs.stage(run.output), opt.domain, &skipped);
    run.manifest.quality = {
        {"count", inputs.size() - skipped.size()}, {"names", names}, {"skipped", skipped}};
  });
}
