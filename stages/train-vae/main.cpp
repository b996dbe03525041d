// bonnet-train-vae TRAIN.h5 -o MODEL_DIR [--epochs E] [--batch B] [--lr R] [--augment rotate]
//   ... [--seed S] [--threads T] [--resume] [--describe]   (--help lists every option)
// Trains the VAE of common/learn/vae.h on a stack of representation tensors (bonnet-stack).
// MODEL_DIR gets model.pt, config.json, history.csv, loss.png and checkpoint.pt.
#include <cstdio>

#include "cli/stage_app.h"
#include "core/errors.h"
#include "learn/vae.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("train-vae", "Train the VAE on stacked representation tensors");
  app.threaded_blas();
  std::string input;
  TrainOptions opt;
  bool describe = false;
  app.input("input", input, "stacked tensors (.h5) from bonnet-stack");
  app.options(opt);
  app.cli().add_flag("--resume", opt.resume, "continue from MODEL_DIR/checkpoint.pt");
  app.cli().add_flag("--describe", describe, "print the layers and their shapes, then exit");
  app.cli().get_option("--output")->required(false);  // checked below: --describe needs none

  return app.run(argc, argv, [&](StageRun& run) {
    const StackRows data(input);
    if (describe) {
      std::fputs(describe_vae(vae_config_for(data.info().grid, opt.latent, opt.invariant)).c_str(),
                 stdout);
      run.output.clear();  // nothing written
      return;
    }
    if (run.output.empty()) throw InvalidInputError("train-vae: -o MODEL_DIR is required");
    run.add_input(input);
    opt.seed = run.seed;
    opt.threads = run.threads;
    opt.quiet = run.quiet;
    const ModelFiles files{run.output};
    const TrainResult r =
        train_vae(data, run.manifest.inputs.back().sha256, files, opt,
                  [&](const std::string& path) { return run.outputs.stage(path); });
    run.manifest.quality = r;
  });
}
