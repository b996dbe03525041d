// bonnet-evaluate-latent LATENT.h5 ... [--stack STACK.h5] [--k 5] [--classes MAP.json] [-o
// FILE.json] Class separation of latent codes (silhouette, leave-one-out k-NN accuracy, a linear
// probe), beside the channel histograms of the same shapes' tensors (common/eval/latent.h).
// Prints JSON to stdout; with -o writes it (and a manifest) instead.
#include <iostream>
#include <sstream>

#include "cli/stage_app.h"
#include "core/files.h"
#include "eval/latent.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("evaluate-latent", "Class separation of latent codes against a histogram reference");
  std::vector<std::string> inputs;
  std::string stack;
  LatentEvalOptions opt;
  app.inputs("latent", inputs, "latent files (latent.h5 of bonnet-sample --mode encode)");
  app.input("--stack", stack, "the same shapes' tensors: the histogram reference", false);
  app.options(opt);
  app.optional_output();
  return app.run(argc, argv, [&](StageRun& run) {
    for (const auto& p : inputs) run.add_input(p);
    if (!stack.empty()) run.add_input(stack);
    if (!opt.train.empty()) run.add_input(opt.train);
    if (!opt.samples.empty()) run.add_input(opt.samples);
    std::stringstream compared(opt.compare);
    for (std::string p; std::getline(compared, p, ',');) run.add_input(p);
    const nlohmann::json j = to_json(evaluate_latent(inputs, stack, opt));
    if (run.output.empty())
      std::cout << j.dump(2) << std::endl;
    else
      write_file(run.outputs.stage(run.output), j.dump(2) + "\n");
    run.manifest.quality = j;
  });
}
