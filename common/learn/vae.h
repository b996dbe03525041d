#pragma once
// The generative model: a variational autoencoder over representation tensors (the paper's
// appendix tables "architecture for spherical surfaces" and "for disk-like surfaces", turned
// into a VAE as the paper does). This header is LibTorch-free so that stage mains compile
// fast; the network lives in learn/network.h.
//
// Sphere (tensor [F, C, P, P], F = 20·4^L): every face's patch goes through the same 2D
// convolutions with the faces folded into the batch ([B·F, C, P, P]): a 4×4 'same' conv to 4
// channels, then log2(P) 4×4 stride-2 convs doubling the channels down to 1×1×4P. The 4
// children of a face are merged by a reshape [B, N, D] → [B, N/4, 4D] (the hierarchical face
// numbering) and a per-face fully connected layer to 2D, shared by all faces, L times; the
// 20 remaining faces are flattened into the heads μ and log σ² (latent 200). The decoder
// mirrors it (per-face FC to 4× width, split into the 4 children) down to [B·F, 2P, 2, 2],
// then stride-2 up-convolutions to P×P×4 and a 4×4 'same' conv to C channels.
// Disk (tensor [C, n, n]): four 4×4 stride-2 convs (4, 8, 16, 32 channels), FC heads (latent
// 100); decoder FC, then four stride-2 up-convolutions to [C, n, n].
// Every hidden layer is followed by batch normalization and LeakyReLU(0.2); outputs are
// linear. The "Deconv2D 4×4 stride 2" of the tables is a 3×3 conv to 4× the channels followed
// by a pixel shuffle (a sub-pixel convolution: the same function class as a 4×4 stride-2
// transposed conv, and far faster than LibTorch's CPU transposed conv;
// docs/stages/train-vae.md).
//
// Loss per batch = recon + β·KL/n with recon the mean squared error per element of the
// normalized tensor, KL the per-shape KL divergence of N(μ, σ²) from N(0, I) in nats, n the
// elements per shape (so β = 1 is a Gaussian likelihood of variance ½ per element).
// Channels are normalized by their mean and standard deviation over the training split.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/staged_outputs.h"
#include "raster/representation.h"

namespace bonnet {

/// What rebuilds a trained network and its data convention (MODEL_DIR/config.json).
struct VaeConfig {
  std::string domain = "sphere";  ///< "sphere" | "disk"
  bool on_sphere() const { return domain == "sphere"; }
  int level = 2;          ///< sphere: icosphere level L
  int patch = 32;         ///< sphere: P; disk: grid size n
  double half_width = 0;  ///< sphere: patch half-width l of the grid
  std::vector<std::string> channels = {"h", "log_density"};
  int latent = 200;
  /// The first `invariant` latent dimensions come from features pooled over the grid (mean
  /// and max over the faces, or over the disk's positions), which a rotation of the domain
  /// only permutes: a code of the shape that its pose does not move. 0 = the paper's encoder.
  int invariant = 0;
  std::vector<double> channel_mean, channel_std;  ///< normalization (training split)
  double mean_surface_area = 1;                   ///< of the training split (random samples)
  double mean_vertex_count = 0;
  std::string dataset_sha256;
  int64_t parameters = 0;

  /// Shape of one tensor: [F, C, P, P] or [C, n, n].
  std::vector<int64_t> item_shape() const;
};
void to_json(nlohmann::json& j, const VaeConfig& c);
void from_json(const nlohmann::json& j, VaeConfig& c);

/// The architecture of a dataset's grid: domain, L, P and channels from `grid`, `latent`
/// (0: 200 on the sphere, 100 on the disk), `invariant` of them pooled. Throws
/// InvalidInputError for grids the network cannot take (P not a power of two, n not divisible
/// by 16) and for invariant > latent.
VaeConfig vae_config_for(const Representation& grid, int latent, int invariant = 0);

/// One line per layer: name, output shape (batch of one), parameters, forward FLOPs; then the
/// totals: parameters, and FLOPs per item of the forward pass and of a training step (forward
/// + backward). FLOPs count 2 × the multiply-adds of the conv and linear layers; norms,
/// activations and the optimizer are left out (memory-bound, few FLOPs).
std::string describe_vae(const VaeConfig& config);

/// Measured single-precision GEMM rate (GFLOP/s) of LibTorch's BLAS on n × n matrices with
/// `threads` threads (it sets LibTorch's count), over `seconds`: the peak a training step's
/// rate is judged against.
double gemm_gflops(int64_t n, int threads, double seconds);

/// The same for a wide convolution through LibTorch's conv path (oneDNN where it has it, whose
/// kernels may use wider vectors than the BLAS): 3×3, 128 → 128 channels, 64 maps of 32².
double conv_gflops(int threads, double seconds);

/// Sets LibTorch's intra-op threads for a learning stage to available_threads(requested)
/// (core/threads.h: `requested` when positive, else OMP_NUM_THREADS, else the affinity mask)
/// and returns the count. LibTorch's own default is one thread.
int set_learning_threads(int requested);

/// The learning rate over the run: constant, or a cosine from lr down to lr / 100 over all
/// optimizer steps (so --epochs is part of what a resumed run must match).
enum class LrSchedule { kConstant, kCosine };
NLOHMANN_JSON_SERIALIZE_ENUM(LrSchedule,
                             {{LrSchedule::kConstant, "constant"}, {LrSchedule::kCosine, "cosine"}})

/// Training-time augmentation: none; every training item turned by a random rotation of its
/// domain (SO(3) on the sphere, an angle on the disk) each time it is drawn, resampled
/// bilinearly on the grid (GridResampling); or by one of the turns a moment frame (`align
/// --rotation moments | willmore`) cannot tell apart (identity or a half turn about x, y or z on
/// the sphere; 0 or π on the disk), the signs of axes whose third moment is near zero.
enum class Augment { kNone, kRotate, kFlips };
NLOHMANN_JSON_SERIALIZE_ENUM(Augment, {{Augment::kNone, "none"},
                                       {Augment::kRotate, "rotate"},
                                       {Augment::kFlips, "flips"}})

struct TrainOptions {
  int epochs = 40;
  int batch = 4;
  int latent = 0;
  int invariant = 0;  ///< VaeConfig::invariant
  double lr = 1e-3;
  LrSchedule lr_schedule = LrSchedule::kCosine;
  double weight_decay = 0;  ///< decoupled (AdamW), per step: p -= lr · wd · p
  double kl_weight = 1.0;
  double kl_warmup = 0;  ///< epochs over which β ramps linearly from 0 to kl_weight
  double free_bits = 0;  ///< nats per latent dimension below which its KL is not penalized
  double val_split = 0.15;
  Augment augment = Augment::kNone;
  double memory_budget = 1024;  ///< MiB of the stack held in memory; larger stacks stream
  uint64_t seed = 0;            ///< the stage's --seed
  int threads = 0;              ///< LibTorch intra-op threads (0: set_learning_threads' rule)
  bool resume = false;          ///< continue from MODEL_DIR/checkpoint.pt when it exists
  bool quiet = false;
};
void to_json(nlohmann::json& j, const TrainOptions& o);

/// The flags of TrainOptions with their help: the one place they are described.
template <class F>
void for_each_option(TrainOptions& o, F&& f) {
  f("epochs", o.epochs, "training epochs");
  f("batch", o.batch, "shapes per batch (>= 2)");
  f("latent", o.latent, "latent size (0: 200 on the sphere, 100 on the disk)");
  f("invariant", o.invariant,
    "latent dimensions pooled over the grid, which a rotation of the domain does not move "
    "(the first ones; 0: the paper's encoder)");
  f("lr", o.lr, "Adam learning rate (the peak of the schedule)");
  f("lr-schedule", o.lr_schedule, "constant | cosine (lr -> lr/100 over all steps)");
  f("weight-decay", o.weight_decay, "decoupled weight decay (AdamW); 0 = Adam");
  f("kl-weight", o.kl_weight, "beta, the weight of the KL term");
  f("kl-warmup", o.kl_warmup, "epochs over which beta ramps linearly from 0");
  f("free-bits", o.free_bits, "KL nats per latent dimension left unpenalized (batch mean)");
  f("val-split", o.val_split,
    "share of each class held out for validation (class = name less trailing digits)");
  f("augment", o.augment,
    "none | rotate (a random rotation of the domain per drawn item) | flips (a random half "
    "turn about a principal axis, or none: for maps aligned by a moment frame)");
  f("memory-budget", o.memory_budget,
    "MiB of the stack to hold in memory; a larger stack is read batch by batch");
}

struct EpochRecord {
  int epoch = 0;  ///< 1-based
  double train_loss = 0, train_recon = 0, train_kl = 0;
  double val_loss = 0, val_recon = 0, val_kl = 0;  ///< z = μ; 0 without a validation split
  std::vector<double> val_recon_channels;  ///< val_recon per channel (h, log 𝔡 / x, y, z)
  double seconds = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(EpochRecord, epoch, train_loss, train_recon, train_kl, val_loss,
                                   val_recon, val_kl, val_recon_channels, seconds)

/// The training shapes' codes (eval mode) against the prior N(0, I), which sample's
/// `--prior standard` draws from (docs/stages/sample.md#priors).
struct LatentAggregate {
  int active = 0;  ///< dimensions j with E[σ_j²] < 1/2: the codes say something there
  /// Per dimension, E[μ_j² + σ_j²]: the aggregate posterior's second moment (prior: 1).
  double second_moment_min = 0, second_moment_median = 0, second_moment_max = 0;
  /// Of the covariance of μ: its largest eigenvalue (the prior's variance is 1 in every
  /// direction) and its effective dimension (tr C)² / tr C² (Z for N(0, I)).
  double widest_variance = 0, effective_dimensions = 0;
  /// The mean KL per shape, ½ Σ_j E[μ_j² + σ_j² − 1] + ½ Σ_j E[−log σ_j²]: the part from
  /// the codes' spread and the part from the posteriors' narrowness.
  double kl_spread = 0, kl_narrowness = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LatentAggregate, active, second_moment_min, second_moment_median,
                                   second_moment_max, widest_variance, effective_dimensions,
                                   kl_spread, kl_narrowness)

struct TrainResult {
  VaeConfig config;
  LatentAggregate aggregate;
  std::vector<EpochRecord> history;  ///< every epoch, resumed ones included
  std::vector<std::string> train_names, val_names;
  int resumed_from = 0;    ///< epochs taken from the checkpoint (0: fresh start)
  int best_val_epoch = 0;  ///< the epoch of the lowest validation recon (0: no split)
  bool streamed = false;   ///< items read batch by batch (over --memory-budget)
  int threads = 1;         ///< LibTorch threads the run used (set_learning_threads)
};
void to_json(nlohmann::json& j, const TrainResult& r);

/// The files of a model directory.
struct ModelFiles {
  std::string dir;
  std::string weights() const { return dir + "/model.pt"; }
  std::string config() const { return dir + "/config.json"; }
  std::string history() const { return dir + "/history.csv"; }
  std::string loss_plot() const { return dir + "/loss.png"; }
  std::string checkpoint() const { return dir + "/checkpoint.pt"; }
  /// The training shapes' latent means and log variances (/mu, /logvar [N, Z], /names): the
  /// fitted prior of sample, and what TrainResult::aggregate summarizes.
  std::string latent() const { return dir + "/latent.h5"; }
};

/// Maps a final output path to the temporary to write it to (StagedOutputs::stage).
using StageFile = std::function<std::string(const std::string&)>;

/// Where train_vae's progress lines go (each batch's loss and the time left unless
/// options.quiet, each epoch's losses, a resume).
using TrainLog = std::function<void(const std::string& line)>;

/// Trains on a stack. Writes MODEL_DIR/checkpoint.pt atomically after every epoch; writes the
/// weights, latent means, config and history CSV through `stage` (the loss plot is the
/// caller's, from TrainResult::history). Throws InvalidInputError (too few shapes, corrupt
/// checkpoint, checkpoint of another dataset or options) or SolverError (non-finite loss).
TrainResult train_vae(const StackRows& data, const std::string& dataset_sha256,
                      const ModelFiles& files, const TrainOptions& options, const StageFile& stage,
                      const TrainLog& log);

/// The stratified split of train_vae: per class (class_from_name; the classes of a single
/// shape pooled into one), a seeded shuffle of its items and the first round(share · n) of
/// them held out (at least one, and never all, of a group of two or more when share > 0).
/// Returns the held-out indices, sorted; the rest train.
std::vector<int64_t> stratified_holdout(const std::vector<std::string>& names, double share,
                                        uint64_t seed);

enum class SampleMode { kRandom, kReconstruct, kInterpolate, kEncode };
NLOHMANN_JSON_SERIALIZE_ENUM(SampleMode, {{SampleMode::kRandom, "random"},
                                          {SampleMode::kReconstruct, "reconstruct"},
                                          {SampleMode::kInterpolate, "interpolate"},
                                          {SampleMode::kEncode, "encode"}})

/// Where random codes come from: N(0, I), the VAE prior; or N(m, S), the mean and covariance
/// of the training shapes' latent means (MODEL_DIR/latent.h5; "ex-post" density estimation).
/// On small datasets the codes fill a thin slab of the latent space (a few directions far
/// wider than the prior's), N(0, I) draws land outside everything the decoder was trained on,
/// and they decode to shapes near the codes' centre; see docs/stages/sample.md#priors.
enum class SamplePrior { kStandard, kFitted };
NLOHMANN_JSON_SERIALIZE_ENUM(SamplePrior, {{SamplePrior::kStandard, "standard"},
                                           {SamplePrior::kFitted, "fitted"}})

struct SampleOptions {
  SampleMode mode = SampleMode::kRandom;
  SamplePrior prior = SamplePrior::kFitted;
  int count = 8;
  std::vector<std::string> inputs;  ///< representation files or stacks
  int steps = 5;
  uint64_t seed = 0;  ///< the stage's --seed
  int threads = 0;    ///< the stage's --threads
};

/// The flags of SampleOptions with their help: the one place they are described.
template <class F>
void for_each_option(SampleOptions& o, F&& f) {
  f("mode", o.mode, "random | reconstruct | interpolate | encode");
  f("count", o.count, "random: number of samples");
  f("prior", o.prior, "random: fitted (Gaussian of the training codes) | standard (N(0, I))");
  f("steps", o.steps, "interpolate: samples per edge, endpoints included");
}

struct Sample {
  std::string id;           ///< file stem, e.g. "random_003", "interp_0_2_3"
  Representation rep;       ///< de-normalized tensor with vertex count, area, provenance
  std::vector<double> z;    ///< the latent code decoded
  std::vector<double> mix;  ///< interpolate: weights of the inputs
};

struct SampleResult {
  std::vector<Sample> samples;            ///< random, reconstruct, interpolate
  std::vector<std::string> names;         ///< encode: one per input item
  std::vector<std::vector<double>> mu;    ///< encode: latent means
  std::vector<std::array<double, 2>> pc;  ///< encode: 2D PCA projection of mu
  std::vector<double> pc_variance;        ///< encode: variance share of the two components
};

/// Runs a trained model. Throws InvalidInputError (missing or corrupt model, inputs whose
/// grid or channels differ from the model's, wrong input count for the mode).
SampleResult sample_vae(const ModelFiles& files, const SampleOptions& options);

/// Writes a SampleResult into `out_dir` through `outputs`: OUT_DIR/samples.json (the index,
/// first, so the manifest is samples.json.manifest.json), one <id>.h5 per sample, or for
/// encode latent.h5 (/mu [N, Z], /pc [N, 2], /names) and latent.csv. Returns the manifest's
/// quality figures.
nlohmann::json write_samples(const std::string& out_dir, const SampleResult& result,
                             StagedOutputs& outputs);

}  // namespace bonnet
