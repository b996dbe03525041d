// bonnet-stack A.h5 B.h5 ... -o STACK.h5 [--names a,b,...]
// Gathers representation tensors into one [N, ...] dataset with a `names` list (the
// training set of train-vae). Names default to the file names without extension.
#include <filesystem>
#include <sstream>

#include "cli/stage_app.h"
#include "raster/representation.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("stack", "Stack representation tensors into one dataset");
  std::vector<std::string> inputs;
  std::string names_csv, domain;
  app.cli().add_option("inputs", inputs, "representation files (.h5)")->required();
  app.param("--names", names_csv, "comma-separated names (default: file stems)");
  app.param("--domain", domain, "keep only inputs of this domain (sphere, disk; empty: all)");
  return app.run(argc, argv, [&](StageRun& run) {
    std::vector<std::string> names;
    if (names_csv.empty()) {
      for (const auto& p : inputs) names.push_back(std::filesystem::path(p).stem().string());
    } else {
      std::stringstream ss(names_csv);
      for (std::string n; std::getline(ss, n, ',');) names.push_back(n);
    }
    for (const auto& p : inputs) run.add_input(p);
    std::vector<std::string> skipped;
    stack_representations(inputs, names, run.outputs.stage(run.output), domain, &skipped);
    run.manifest.quality = {
        {"count", inputs.size() - skipped.size()}, {"names", names}, {"skipped", skipped}};
  });
}
