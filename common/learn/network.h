#pragma once
// The VAE network (LibTorch). Only learn/*.cpp include this; see learn/vae.h for the
// architecture and the loss.
#include <string>
#include <vector>

#include <torch/torch.h>

#include "learn/vae.h"

namespace bonnet {

/// Output shape and parameter count of one layer, for --describe.
struct LayerTrace {
  std::string name;
  std::vector<int64_t> shape;  ///< without the batch dimension
  int64_t parameters = 0;
  int64_t flops = 0;  ///< forward, per item: 2 × multiply-adds of its conv / linear
};

class VaeNetImpl : public torch::nn::Module {
 public:
  explicit VaeNetImpl(const VaeConfig& config);

  /// x: [B, ...item_shape] normalized. Returns μ and log σ², each [B, Z].
  std::pair<torch::Tensor, torch::Tensor> encode(torch::Tensor x,
                                                 std::vector<LayerTrace>* trace = nullptr);
  /// z: [B, Z] -> [B, ...item_shape] normalized.
  torch::Tensor decode(torch::Tensor z, std::vector<LayerTrace>* trace = nullptr);

  const VaeConfig& config() const { return config_; }

 private:
  struct Conv {
    torch::nn::Conv2d conv{nullptr};
    torch::nn::BatchNorm2d bn{nullptr};
    bool upsample = false;  ///< sub-pixel: conv to 4× channels, then pixel shuffle
    bool same = false;      ///< stride 1, 4×4: pad (1, 2) so the size is kept
  };
  struct Dense {
    torch::nn::Linear fc{nullptr};
    torch::nn::BatchNorm1d bn{nullptr};
  };
  Conv conv(const std::string& name, int64_t in, int64_t out, int kernel, int stride, bool upsample,
            bool norm);
  Dense dense(const std::string& name, int64_t in, int64_t out, bool norm);
  static torch::Tensor apply(Conv c, torch::Tensor x);
  static torch::Tensor apply(Dense d, torch::Tensor x);

  VaeConfig config_;
  bool sphere_ = true;
  int64_t faces_ = 1, channels_ = 2, size_ = 32;
  std::vector<Conv> enc_conv_, dec_conv_;
  std::vector<Dense> enc_fc_, dec_fc_;  ///< sphere: per-face layers of the merges / splits
  Dense dec_in_;  ///< without its own norm: normalized after the reshape (see decode())
  torch::nn::BatchNorm1d dec_in_face_bn_{nullptr};  ///< sphere: per face of the 20
  torch::nn::BatchNorm2d dec_in_map_bn_{nullptr};   ///< disk: per channel of the first map
  torch::nn::Linear mu_{nullptr}, logvar_{nullptr};
  // The pooled (rotation-invariant) part of the code: VaeConfig::invariant dimensions.
  void add_invariant_heads();
  int64_t pooled_width_ = 0;
  Dense inv_fc_;
  torch::nn::Linear inv_mu_{nullptr}, inv_logvar_{nullptr};
  std::vector<int64_t> dec_start_;  ///< shape the decoder's first layer reshapes to
};
TORCH_MODULE(VaeNet);

/// Per-element MSE and per-shape KL (nats) of a batch; loss = recon + β·KL'/n, where KL'
/// counts each latent dimension's batch-mean KL as at least `free_bits` nats (Kingma et al.
/// 2016: a dimension below it is not pushed further toward the prior).
struct LossTerms {
  torch::Tensor loss, recon, kl;  ///< kl: the true KL, without the free-bits floor
};
LossTerms vae_loss(const torch::Tensor& x, const torch::Tensor& x_hat, const torch::Tensor& mu,
                   const torch::Tensor& logvar, double kl_weight, double free_bits);

/// TrainResult::aggregate of the codes μ, log σ² [N, Z] of N shapes.
LatentAggregate latent_aggregate(const torch::Tensor& mu, const torch::Tensor& logvar);

/// Normalizes [B, ...item] by the config's channel statistics, or undoes it.
torch::Tensor normalize(const VaeConfig& config, const torch::Tensor& x);
torch::Tensor denormalize(const VaeConfig& config, const torch::Tensor& x);

/// [C, everything else] of a batch [B, ...item]: the channel axis first (per-channel figures).
torch::Tensor channels_first(const VaeConfig& config, const torch::Tensor& x);

/// μ of every row of x [N, ...item] (normalized), in chunks of `chunk`, eval mode, no
/// gradients: [N, Z].
torch::Tensor encode_means(VaeNet& net, const torch::Tensor& x, int64_t chunk);

/// A float32 tensor from a Bonnet Tensor (copied), and back.
torch::Tensor to_torch(const Tensor& t);
Tensor from_torch(const torch::Tensor& t);

/// Loads MODEL_DIR's config and weights. Throws InvalidInputError naming the file.
VaeNet load_model(const ModelFiles& files, VaeConfig* config);

}  // namespace bonnet
