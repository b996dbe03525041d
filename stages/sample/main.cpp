// bonnet-sample MODEL_DIR -o OUT_DIR --mode random|reconstruct|interpolate|encode
//   [--count N] [--prior fitted|standard] [--inputs a.h5 b.h5 [c.h5]] [--steps K] [--seed S]
// Runs a trained VAE (common/learn/vae.h). Samples are de-normalized tensors in the format of
// rasterize-to-icosphere (OUT_DIR/<id>.h5), so cvt -> dirac-reconstruct -> area-calibrate turn
// them into meshes; encode writes OUT_DIR/latent.h5 and latent.csv. OUT_DIR/samples.json lists
// them.
#include "cli/stage_app.h"
#include "learn/vae.h"

int main(int argc, char** argv) {
  using namespace bonnet;
  StageApp app("sample", "Generate, reconstruct, interpolate or encode with a trained VAE");
  std::string model_dir;
  SampleOptions opt;
  app.input("model", model_dir, "model directory of bonnet-train-vae");
  app.options(opt);
  app.inputs("--inputs", opt.inputs, "representation files or stacks");

  return app.run(argc, argv, [&](StageRun& run) {
    opt.seed = run.seed;
    opt.threads = run.threads;
    const ModelFiles files{model_dir};
    run.add_input(files.weights());
    run.add_input(files.config());
    if (opt.mode == SampleMode::kRandom && opt.prior == SamplePrior::kFitted)
      run.add_input(files.latent());
    for (const auto& in : opt.inputs) run.add_input(in);
    const SampleResult r = sample_vae(files, opt);
    run.manifest.quality = write_samples(run.output, r, run.outputs);
  });
}
