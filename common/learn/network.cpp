#include "learn/network.h"

#include <chrono>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/errors.h"
#include "core/threads.h"
#include "linalg/blas_threads.h"

namespace bonnet {

namespace {

constexpr double kLeakySlope = 0.2;
constexpr int64_t kFewChannels = 8;  // up to this many in or out: the conv runs channels-last

bool is_power_of_two(int64_t n) {
  return n > 0 && (n & (n - 1)) == 0;
}

int log2i(int64_t n) {
  int k = 0;
  while ((int64_t{1} << k) < n) ++k;
  return k;
}

int64_t parameter_count(const torch::nn::Module& m) {
  int64_t n = 0;
  for (const auto& p : m.parameters()) n += p.numel();
  return n;
}

}  // namespace

std::vector<int64_t> VaeConfig::item_shape() const {
  const int64_t C = static_cast<int64_t>(channels.size());
  if (!on_sphere()) return {C, patch, patch};
  return {20 * (int64_t{1} << (2 * level)), C, patch, patch};
}

void to_json(nlohmann::json& j, const VaeConfig& c) {
  j = {{"domain", c.domain},
       {"level", c.level},
       {"patch", c.patch},
       {"patch_half_width", c.half_width},
       {"channels", c.channels},
       {"latent", c.latent},
       {"invariant", c.invariant},
       {"channel_mean", c.channel_mean},
       {"channel_std", c.channel_std},
       {"mean_surface_area", c.mean_surface_area},
       {"mean_vertex_count", c.mean_vertex_count},
       {"dataset_sha256", c.dataset_sha256},
       {"parameters", c.parameters},
       {"item_shape", c.item_shape()}};
}

void from_json(const nlohmann::json& j, VaeConfig& c) {
  j.at("domain").get_to(c.domain);
  j.at("level").get_to(c.level);
  j.at("patch").get_to(c.patch);
  j.at("patch_half_width").get_to(c.half_width);
  j.at("channels").get_to(c.channels);
  j.at("latent").get_to(c.latent);
  c.invariant = j.value("invariant", 0);
  j.at("channel_mean").get_to(c.channel_mean);
  j.at("channel_std").get_to(c.channel_std);
  j.at("mean_surface_area").get_to(c.mean_surface_area);
  j.at("mean_vertex_count").get_to(c.mean_vertex_count);
  j.at("dataset_sha256").get_to(c.dataset_sha256);
  j.at("parameters").get_to(c.parameters);
}

namespace {
// The networks' grid rule (the sphere halves P down to 1, the disk network four times by 2):
// what breaks it, or "" when P fits.
std::string grid_rule_broken(const std::string& domain, int patch) {
  if (domain == "sphere" && (!is_power_of_two(patch) || patch < 2))
    return "the sphere network needs a patch size P that is a power of two, not " +
           std::to_string(patch);
  if (domain == "disk" && (patch % 16 != 0 || patch < 16))
    return "the disk network needs a grid size divisible by 16, not " + std::to_string(patch);
  return "";
}

// What a config read from a file must satisfy before a network is built from it: the grid
// rule, and bounds that keep a corrupt file from building a network of
// billions of weights. Throws InvalidInputError (without the file's name).
void check_loaded_config(const VaeConfig& c) {
  auto refuse = [](const std::string& what) { throw InvalidInputError(what); };
  const bool sphere = c.on_sphere();
  if (!sphere && c.domain != "disk") refuse("domain '" + c.domain + "' (sphere | disk)");
  if (sphere && (c.level < 0 || c.level > 5)) refuse("level outside [0, 5]");
  if (const std::string broken = grid_rule_broken(c.domain, c.patch); !broken.empty())
    refuse(broken);
  if (c.patch > (sphere ? 256 : 1024))
    refuse(sphere ? "patch size over 256" : "grid size over 1024");
  if (c.channels.empty() || c.channels.size() > 16) refuse("1 to 16 channels needed");
  double items = static_cast<double>(c.channels.size()) * c.patch * c.patch;
  if (sphere) items *= 20.0 * std::pow(4.0, c.level);
  if (items > static_cast<double>(1 << 24)) refuse("a tensor of more than 2^24 values");
  if (c.latent < 1 || c.latent > 4096) refuse("latent size outside [1, 4096]");
  if (c.invariant < 0 || c.invariant > c.latent) refuse("invariant size outside [0, latent]");
  if (c.channel_mean.size() != c.channels.size() || c.channel_std.size() != c.channels.size())
    refuse("channel_mean and channel_std need one value per channel");
  for (size_t k = 0; k < c.channels.size(); ++k)
    if (!std::isfinite(c.channel_mean[k]) || !(c.channel_std[k] > 0) ||
        !std::isfinite(c.channel_std[k]))
      refuse("channel normalization not finite and positive");
  if (!(c.mean_surface_area > 0) || !std::isfinite(c.mean_surface_area) ||
      !(c.mean_vertex_count >= 0) || !std::isfinite(c.mean_vertex_count))
    refuse("mean surface area or vertex count not finite and positive");
}
}  // namespace

VaeConfig vae_config_for(const Representation& grid, int latent, int invariant) {
  VaeConfig c;
  c.domain = grid.domain;
  c.level = grid.level;
  c.patch = grid.patch;
  c.half_width = grid.half_width;
  c.channels = grid.channels;
  if (latent < 0) throw InvalidInputError("train-vae: latent size must be positive");
  c.latent = latent > 0 ? latent : (c.on_sphere() ? 200 : 100);
  if (invariant < 0 || invariant > c.latent)
    throw InvalidInputError("train-vae: --invariant must be in [0, latent]");
  c.invariant = invariant;
  if (const std::string broken = grid_rule_broken(c.domain, c.patch); !broken.empty())
    throw InvalidInputError("train-vae: " + broken);
  return c;
}

VaeNetImpl::VaeNetImpl(const VaeConfig& config) : config_(config) {
  sphere_ = config.on_sphere();
  channels_ = static_cast<int64_t>(config.channels.size());
  size_ = config.patch;
  const int64_t Z = config.latent;
  if (sphere_) {
    faces_ = 20 * (int64_t{1} << (2 * config.level));
    const int k = log2i(size_);
    // Encoder: 4×4 'same' to 4 channels, then k stride-2 convs doubling them: 1×1×4P.
    enc_conv_.push_back(conv("enc_conv0", channels_, 4, 4, 1, false, true));
    int64_t c = 4;
    for (int i = 1; i <= k; ++i, c *= 2)
      enc_conv_.push_back(conv("enc_conv" + std::to_string(i), c, 2 * c, 4, 2, false, true));
    int64_t d = c;  // per-face width at the finest level (4P)
    for (int l = 0; l < config.level; ++l, d *= 2)
      enc_fc_.push_back(dense("enc_merge" + std::to_string(l), 4 * d, 2 * d, true));
    mu_ = register_module("enc_mu", torch::nn::Linear(20 * d, Z - config.invariant));
    logvar_ = register_module("enc_logvar", torch::nn::Linear(20 * d, Z - config.invariant));
    pooled_width_ = 2 * c;  // mean and max over the faces of the finest per-face features
    // Decoder: widths twice the encoder's at every level.
    int64_t w = 2 * d;
    dec_in_ = dense("dec_fc", Z, 20 * w, false);
    dec_in_face_bn_ = register_module("dec_fc_bn", torch::nn::BatchNorm1d(w));
    for (int l = 0; l < config.level; ++l, w /= 2)
      dec_fc_.push_back(dense("dec_split" + std::to_string(l), w, 2 * w, true));
    // w = 8P per face = [2P, 2, 2]; k − 1 up-convs to [4, P, P].
    dec_start_ = {w / 4, 2, 2};
    c = w / 4;
    for (int i = 1; i < k; ++i, c /= 2)
      dec_conv_.push_back(conv("dec_upconv" + std::to_string(i), c, c / 2, 3, 1, true, true));
    dec_conv_.push_back(conv("dec_out", c, channels_, 4, 1, false, false));
  } else {
    faces_ = 1;
    int64_t c = channels_;
    for (int i = 0; i < 4; ++i) {
      const int64_t out = int64_t{4} << i;
      enc_conv_.push_back(conv("enc_conv" + std::to_string(i), c, out, 4, 2, false, true));
      c = out;
    }
    const int64_t s = size_ / 16, flat = c * s * s;
    mu_ = register_module("enc_mu", torch::nn::Linear(flat, Z - config.invariant));
    logvar_ = register_module("enc_logvar", torch::nn::Linear(flat, Z - config.invariant));
    pooled_width_ = 2 * c;  // mean and max over the positions of the last map
    dec_in_ = dense("dec_fc", Z, flat, false);
    dec_in_map_bn_ = register_module("dec_fc_bn", torch::nn::BatchNorm2d(c));
    dec_start_ = {c, s, s};
    for (int i = 0; i < 3; ++i, c /= 2)
      dec_conv_.push_back(conv("dec_upconv" + std::to_string(i), c, c / 2, 3, 1, true, true));
    dec_conv_.push_back(conv("dec_out", c, channels_, 3, 1, true, false));
  }
  add_invariant_heads();
}

void VaeNetImpl::add_invariant_heads() {
  if (config_.invariant == 0) return;
  inv_fc_ = dense("enc_pooled_fc", pooled_width_, 2 * pooled_width_, true);
  inv_mu_ =
      register_module("enc_pooled_mu", torch::nn::Linear(2 * pooled_width_, config_.invariant));
  inv_logvar_ =
      register_module("enc_pooled_logvar", torch::nn::Linear(2 * pooled_width_, config_.invariant));
}

VaeNetImpl::Conv VaeNetImpl::conv(const std::string& name, int64_t in, int64_t out, int kernel,
                                  int stride, bool upsample, bool norm) {
  Conv c;
  c.upsample = upsample;
  c.same = !upsample && stride == 1;
  torch::nn::Conv2dOptions o(in, upsample ? 4 * out : out, kernel);
  if (upsample)
    o.padding(1);
  else if (stride == 1)
    o.padding(0);  // 'same' for the even kernel: padded (1, 2) in apply()
  else
    o.stride(stride).padding(1);
  c.conv = register_module(name, torch::nn::Conv2d(o));
  if (norm) c.bn = register_module(name + "_bn", torch::nn::BatchNorm2d(out));
  return c;
}

VaeNetImpl::Dense VaeNetImpl::dense(const std::string& name, int64_t in, int64_t out, bool norm) {
  Dense d;
  d.fc = register_module(name, torch::nn::Linear(in, out));
  if (norm) d.bn = register_module(name + "_bn", torch::nn::BatchNorm1d(out));
  return d;
}

torch::Tensor VaeNetImpl::apply(Conv c, torch::Tensor x) {
  if (c.same) x = torch::constant_pad_nd(x, {1, 2, 1, 2});
  // A conv with few channels runs channels-last: oneDNN's planar kernels pad the channels to
  // its vector width and were the slowest layers of a training step, forward and backward
  // (docs/stages/train-vae.md). Only the conv: batch norm's channels-last kernels are slower.
  const bool few = std::min(x.size(1), c.conv->weight.size(0)) <= kFewChannels;
  if (few) x = x.contiguous(torch::MemoryFormat::ChannelsLast);
  x = c.conv->forward(x);
  if (few) x = x.contiguous();
  if (c.upsample) x = torch::pixel_shuffle(x, 2);
  if (!c.bn.is_empty()) x = torch::leaky_relu(c.bn->forward(x), kLeakySlope);
  return x;
}

torch::Tensor VaeNetImpl::apply(Dense d, torch::Tensor x) {
  x = d.fc->forward(x);
  if (!d.bn.is_empty()) x = torch::leaky_relu(d.bn->forward(x), kLeakySlope);
  return x;
}

namespace {
// Paper-style shape of a [B·F, C, H, W] conv output: F × H × W × C (disk: H × W × C).
std::vector<int64_t> conv_shape(const torch::Tensor& x, int64_t faces, bool sphere) {
  std::vector<int64_t> s;
  if (sphere) s.push_back(faces);
  s.insert(s.end(), {x.size(2), x.size(3), x.size(1)});
  return s;
}
// Multiply-adds ×2 of a conv or linear layer for one item, from its weight [out, fan-in…] and
// the item's output shape: each output value is a dot product over the fan-in. (A sub-pixel
// conv's pixel shuffle keeps the count of values.) Bias, norm and activation are left out.
int64_t forward_flops(const torch::Tensor& weight, const std::vector<int64_t>& shape) {
  if (!weight.defined()) return 0;
  int64_t values = 1;
  for (int64_t s : shape) values *= s;
  return 2 * (weight.numel() / weight.size(0)) * values;
}
int64_t module_parameters(const torch::nn::Module& a) {
  return parameter_count(a);
}
template <class Norm>
int64_t module_parameters(const torch::nn::Module& a, const Norm& norm) {
  return parameter_count(a) + (norm.is_empty() ? 0 : parameter_count(*norm));
}
}  // namespace

std::pair<torch::Tensor, torch::Tensor> VaeNetImpl::encode(torch::Tensor x,
                                                           std::vector<LayerTrace>* trace) {
  const int64_t B = x.size(0);
  auto record = [&](const std::string& name, std::vector<int64_t> shape, int64_t params,
                    const torch::Tensor& weight = {}) {
    if (trace) trace->push_back({name, shape, params, forward_flops(weight, shape)});
  };
  if (sphere_) x = x.reshape({B * faces_, channels_, size_, size_});
  for (size_t i = 0; i < enc_conv_.size(); ++i) {
    x = apply(enc_conv_[i], x);
    record("Conv2D 4x4" + std::string(i == 0 && sphere_ ? " same" : " stride 2") + " + BN + LReLU",
           conv_shape(x, faces_, sphere_), module_parameters(*enc_conv_[i].conv, enc_conv_[i].bn),
           enc_conv_[i].conv->weight);
  }
  // The pooled branch: mean and max over the faces (disk: positions) of the conv features.
  torch::Tensor inv_mu, inv_logvar;
  if (config_.invariant > 0) {
    const torch::Tensor f = sphere_ ? x.reshape({B, faces_, -1})
                                    : x.reshape({B, x.size(1), -1}).transpose(1, 2);  // [B, n, D]
    torch::Tensor pooled = torch::cat({f.mean(1), std::get<0>(f.max(1))}, 1);
    record("Mean, max over " + std::string(sphere_ ? "faces" : "positions"), {pooled.size(1)}, 0);
    pooled = apply(inv_fc_, pooled);
    record("FC + BN + LReLU (pooled)", {pooled.size(1)}, module_parameters(*inv_fc_.fc, inv_fc_.bn),
           inv_fc_.fc->weight);
    inv_mu = inv_mu_->forward(pooled);
    inv_logvar = inv_logvar_->forward(pooled);
  }
  if (sphere_) {
    int64_t n = faces_, d = x.size(1);
    for (const Dense& fc : enc_fc_) {
      x = x.reshape({B * n / 4, 4 * d});  // the 4 children of a face are consecutive
      record("Reshape (merge 4 children)", {n / 4, 4 * d}, 0);
      x = apply(fc, x);
      n /= 4;
      d = x.size(1);
      record("FC per face + BN + LReLU", {n, d}, module_parameters(*fc.fc, fc.bn), fc.fc->weight);
    }
  }
  x = x.reshape({B, -1});
  // log σ² is kept in (−12, 8) by softplus walls: one batch with an extreme variance
  // otherwise sends the sampled codes, and the loss, far off (seen on 11 shapes at lr 1e-3).
  // Soft, not a clamp: a clamp has no gradient outside its range, so nothing pulls back.
  torch::Tensor mu = mu_->forward(x), logvar = logvar_->forward(x);
  record("FC -> mu", {mu.size(1)}, module_parameters(*mu_), mu_->weight);
  record("FC -> log sigma^2", {logvar.size(1)}, module_parameters(*logvar_), logvar_->weight);
  if (config_.invariant > 0) {  // the invariant dimensions first
    mu = torch::cat({inv_mu, mu}, 1);
    logvar = torch::cat({inv_logvar, logvar}, 1);
    record("FC -> mu (pooled part first)", {mu.size(1)}, module_parameters(*inv_mu_),
           inv_mu_->weight);
    record("FC -> log sigma^2 (pooled part first)", {logvar.size(1)},
           module_parameters(*inv_logvar_), inv_logvar_->weight);
  }
  logvar = -12.0 + torch::nn::functional::softplus(logvar + 12.0);
  logvar = 8.0 - torch::nn::functional::softplus(8.0 - logvar);
  return {mu, logvar};
}

torch::Tensor VaeNetImpl::decode(torch::Tensor z, std::vector<LayerTrace>* trace) {
  const int64_t B = z.size(0);
  auto record = [&](const std::string& name, std::vector<int64_t> shape, int64_t params,
                    const torch::Tensor& weight = {}) {
    if (trace) trace->push_back({name, shape, params, forward_flops(weight, shape)});
  };
  // The first FC is normalized after its reshape, per face (sphere) or per channel (disk):
  // batch norm over a handful of shapes × 20480 features maps two shapes to ±1 in every
  // feature, which erased z (training stalled at the mean shape; docs/stages/train-vae.md).
  torch::Tensor x = dec_in_.fc->forward(z);
  record("FC", {x.size(1)}, module_parameters(*dec_in_.fc), dec_in_.fc->weight);
  if (sphere_) {
    int64_t n = 20;
    x = x.reshape({B * n, -1});
    x = torch::leaky_relu(dec_in_face_bn_->forward(x), kLeakySlope);
    record("Reshape + BN per face + LReLU", {n, x.size(1)}, module_parameters(*dec_in_face_bn_));
    for (const Dense& fc : dec_fc_) {
      x = apply(fc, x);
      record("FC per face + BN + LReLU", {n, x.size(1)}, module_parameters(*fc.fc, fc.bn),
             fc.fc->weight);
      x = x.reshape({B * n * 4, -1});  // split into the 4 children
      n *= 4;
      record("Reshape (split into 4 children)", {n, x.size(1)}, 0);
    }
  }
  x = x.reshape({B * faces_, dec_start_[0], dec_start_[1], dec_start_[2]});
  if (!sphere_) x = torch::leaky_relu(dec_in_map_bn_->forward(x), kLeakySlope);
  record(sphere_ ? "Reshape" : "Reshape + BN + LReLU", conv_shape(x, faces_, sphere_),
         sphere_ ? 0 : module_parameters(*dec_in_map_bn_));
  for (size_t i = 0; i < dec_conv_.size(); ++i) {
    const Conv& c = dec_conv_[i];
    x = apply(c, x);
    const bool last = i + 1 == dec_conv_.size();
    record(std::string(c.upsample ? "Deconv2D 4x4 stride 2 (sub-pixel)" : "Deconv2D 4x4 same") +
               (last ? "" : " + BN + LReLU"),
           conv_shape(x, faces_, sphere_), module_parameters(*c.conv, c.bn), c.conv->weight);
  }
  if (sphere_) x = x.reshape({B, faces_, channels_, size_, size_});
  return x;
}

namespace {
// FLOPs per item of traced layers: the forward pass, and a training step. Backward is a weight
// gradient and an input gradient per layer, each a product of the forward's size; the first
// layer's input needs no gradient.
struct NetworkFlops {
  int64_t forward = 0, training = 0;
};
NetworkFlops network_flops(const std::vector<LayerTrace>& encoder,
                           const std::vector<LayerTrace>& decoder) {
  NetworkFlops f;
  for (const auto* layers : {&encoder, &decoder})
    for (const LayerTrace& l : *layers) f.forward += l.flops;
  f.training = 3 * f.forward - (encoder.empty() ? 0 : encoder.front().flops);
  return f;
}
}  // namespace

std::string describe_vae(const VaeConfig& config) {
  torch::NoGradGuard no_grad;
  VaeNet net(config);
  net->eval();
  std::vector<int64_t> shape = {1};
  const auto item = config.item_shape();
  shape.insert(shape.end(), item.begin(), item.end());
  std::vector<LayerTrace> enc, dec;
  net->decode(net->encode(torch::zeros(shape), &enc).first, &dec);
  std::ostringstream out;
  auto dims = [](const std::vector<int64_t>& s) {
    std::string t;
    for (size_t i = 0; i < s.size(); ++i) t += (i ? " x " : "") + std::to_string(s[i]);
    return t;
  };
  out << "VAE for " << config.domain << " tensors " << dims(item) << " (channels";
  for (const auto& c : config.channels) out << " " << c;
  out << "), latent " << config.latent << "\n";
  auto table = [&](const char* title, const std::vector<LayerTrace>& layers) {
    out << title << "\n";
    for (const auto& l : layers) {
      char line[256];
      std::snprintf(line, sizeof(line), "  %-44s %-24s %10lld %10.2f\n", l.name.c_str(),
                    dims(l.shape).c_str(), static_cast<long long>(l.parameters), l.flops * 1e-6);
      out << line;
    }
  };
  table("Encoder (layer, output shape, parameters, forward MFLOP per item)", enc);
  table("Decoder (layer, output shape, parameters, forward MFLOP per item)", dec);
  const NetworkFlops f = network_flops(enc, dec);
  char line[256];
  std::snprintf(line, sizeof(line),
                "parameters: %lld\nMFLOP per item: forward %.2f, training step %.2f"
                " (forward + weight and input gradients)\n",
                static_cast<long long>(parameter_count(*net)), f.forward * 1e-6, f.training * 1e-6);
  out << line;
  return out.str();
}

int set_learning_threads(int requested) {
  const int n = available_threads(requested);
  torch::set_num_threads(n);
  return n;
}

namespace {
// GFLOP/s of `run` (flops per call) with `threads` LibTorch and BLAS threads, over `seconds`.
double rate(int threads, double seconds, double flops, const std::function<void()>& run) {
  torch::set_num_threads(threads);
  set_blas_threads(threads);  // LibTorch's matrix products run on the BLAS's own threads
  run();                      // warm-up: threads started, pages touched, kernels chosen
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  int64_t runs = 0;
  double elapsed = 0;
  do {
    run();
    ++runs;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  } while (elapsed < seconds);
  return flops * static_cast<double>(runs) / elapsed * 1e-9;
}
}  // namespace

double gemm_gflops(int64_t n, int threads, double seconds) {
  torch::NoGradGuard no_grad;
  torch::manual_seed(0);
  const torch::Tensor a = torch::randn({n, n}), b = torch::randn({n, n});
  torch::Tensor c = torch::empty({n, n});
  const double nd = static_cast<double>(n);
  return rate(threads, seconds, 2 * nd * nd * nd, [&] { torch::mm_out(c, a, b); });
}

double conv_gflops(int threads, double seconds) {
  torch::NoGradGuard no_grad;
  torch::manual_seed(0);
  const int64_t n = 64, c = 128, s = 32;
  const torch::Tensor x = torch::randn({n, c, s, s}), w = torch::randn({c, c, 3, 3});
  const double flops = 2.0 * (c * 9) * static_cast<double>(n * c * s * s);
  return rate(threads, seconds, flops, [&] { torch::conv2d(x, w, {}, 1, 1); });
}

LossTerms vae_loss(const torch::Tensor& x, const torch::Tensor& x_hat, const torch::Tensor& mu,
                   const torch::Tensor& logvar, double kl_weight, double free_bits) {
  LossTerms t;
  t.recon = torch::mse_loss(x_hat, x);
  const torch::Tensor kl_dim = (-0.5 * (1 + logvar - mu.pow(2) - logvar.exp())).mean(0);  // [Z]
  t.kl = kl_dim.sum();
  const torch::Tensor penalized = free_bits > 0 ? torch::clamp_min(kl_dim, free_bits).sum() : t.kl;
  const double n = static_cast<double>(x[0].numel());
  t.loss = t.recon + (kl_weight / n) * penalized;
  return t;
}

namespace {
torch::Tensor channel_view(const VaeConfig& c, const std::vector<double>& v) {
  std::vector<float> f(v.begin(), v.end());
  torch::Tensor t = torch::tensor(f);
  return c.on_sphere() ? t.view({1, 1, -1, 1, 1}) : t.view({1, -1, 1, 1});
}
}  // namespace

torch::Tensor normalize(const VaeConfig& c, const torch::Tensor& x) {
  return (x - channel_view(c, c.channel_mean)) / channel_view(c, c.channel_std);
}

torch::Tensor denormalize(const VaeConfig& c, const torch::Tensor& x) {
  return x * channel_view(c, c.channel_std) + channel_view(c, c.channel_mean);
}

torch::Tensor channels_first(const VaeConfig& c, const torch::Tensor& x) {
  const int64_t cdim = c.on_sphere() ? 2 : 1;  // channel axis in [B, ...item]
  return x.transpose(0, cdim).reshape({x.size(cdim), -1});
}

torch::Tensor encode_means(VaeNet& net, const torch::Tensor& x, int64_t chunk) {
  torch::NoGradGuard no_grad;
  net->eval();
  std::vector<torch::Tensor> out;
  for (int64_t lo = 0; lo < x.size(0); lo += chunk)
    out.push_back(net->encode(x.slice(0, lo, std::min(x.size(0), lo + chunk))).first);
  return torch::cat(out, 0);
}

torch::Tensor to_torch(const Tensor& t) {
  return torch::from_blob(const_cast<float*>(t.data.data()), t.shape, torch::kFloat32).clone();
}

Tensor from_torch(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous().to(torch::kFloat32);
  Tensor out;
  out.shape.assign(c.sizes().begin(), c.sizes().end());
  out.data.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  return out;
}

VaeNet load_model(const ModelFiles& files, VaeConfig* config) {
  std::ifstream in(files.config());
  if (!in) throw InvalidInputError(file_message(files.config(), "cannot open the model config"));
  try {
    nlohmann::json j;
    in >> j;
    *config = j.get<VaeConfig>();
    check_loaded_config(*config);
  } catch (const std::exception& e) {
    throw InvalidInputError(
        file_message(files.config(), "not a model config (" + std::string(e.what()) + ")"));
  }
  VaeNet net(*config);
  try {
    torch::load(net, files.weights());
  } catch (const c10::Error&) {
    throw InvalidInputError(
        file_message(files.weights(), "cannot load the weights (missing, corrupt or truncated)"));
  }
  net->eval();
  return net;
}

}  // namespace bonnet
