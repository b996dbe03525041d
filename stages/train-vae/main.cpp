// bonnet-train-vae TRAIN.h5 -o MODEL_DIR [--epochs E] [--batch B] [--lr R] [--augment rotate]
//   ... [--seed S] [--threads T] [--resume] [--describe]   (--help lists every option)
// Trains the VAE of common/learn/vae.h on a stack of representation tensors (bonnet-stack).
// MODEL_DIR gets model.pt, config.json, history.csv, loss.png and checkpoint.pt.
#include <cstdio>

#include "cli/progress.h"
#include "cli/stage_app.h"
#include "core/errors.h"
#include "learn/vae.h"
#include "render/plot.h"

namespace {

// Loss per epoch on a log scale: training, and with a validation split its loss and
// reconstruction error.
bonnet::Image loss_plot(const std::vector<bonnet::EpochRecord>& history, bool has_val) {
  using namespace bonnet;
  PlotOptions p;
  p.title = "VAE loss per epoch";
  p.x_label = "epoch";
  p.y_label = "loss (log scale)";
  p.log_y = true;
  PlotSeries train{"train loss", {}, {}, {31, 119, 180}, true};
  PlotSeries val{"validation loss", {}, {}, {214, 39, 40}, true};
  PlotSeries recon{"validation recon (MSE)", {}, {}, {44, 160, 44}, true};
  for (const auto& r : history) {
    train.x.push_back(r.epoch), train.y.push_back(r.train_loss);
    val.x.push_back(r.epoch), val.y.push_back(r.val_loss);
    recon.x.push_back(r.epoch), recon.y.push_back(r.val_recon);
  }
  std::vector<PlotSeries> series = {train};
  if (has_val) series.insert(series.end(), {val, recon});
  return plot(series, p);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("train-vae", "Train the VAE on stacked representation tensors");
  std::string input;
  TrainOptions opt;
  bool describe = false;
  app.input("input", input, "stacked tensors (.h5) from bonnet-stack");
  app.options(opt);
  app.flag("--resume", opt.resume, "continue from MODEL_DIR/checkpoint.pt");
  app.flag("--describe", describe, "print the layers and their shapes, then exit");
  app.optional_output();  // checked below: --describe needs none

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
    const auto stage = [&](const std::string& path) { return run.outputs.stage(path); };
    const TrainResult r = train_vae(data, run.manifest.inputs.back().sha256, files, opt, stage,
                                    [](const std::string& line) { Log::info(line); });
    write_png(stage(files.loss_plot()), loss_plot(r.history, !r.val_names.empty()));
    run.manifest.quality = r;
  });
}
