// sample_vae(): random samples, reconstructions, latent interpolation and encoding with a
// trained model (learn/vae.h).
#include <cmath>
#include <cstdio>

#include <Eigen/Dense>

#include "core/enum_names.h"
#include "core/errors.h"
#include "core/memory.h"
#include "eval/cluster.h"
#include "io/hdf5.h"
#include "io/sha256.h"
#include "learn/network.h"
#include "raster/density.h"

namespace bonnet {

namespace {

struct Inputs {
  std::vector<std::string> names;
  std::vector<double> area, count;
  torch::Tensor x;  ///< [N, ...] raw (not normalized)
};

std::string describe(const std::string& domain, const std::vector<int64_t>& shape,
                     const std::vector<std::string>& channels) {
  std::string s = domain + " " + Tensor{shape, {}}.shape_string() + " (";
  for (size_t i = 0; i < channels.size(); ++i) s += (i ? "," : "") + channels[i];
  return s + ")";
}

// Every item of every input file; each must have the model's grid and channels.
Inputs read_inputs(const std::vector<std::string>& paths, const VaeConfig& config) {
  Inputs in;
  std::vector<torch::Tensor> parts;
  for (const auto& p : paths) {
    const RepresentationStack s = read_representation_stack(p);
    const std::vector<int64_t> item(s.data.shape.begin() + 1, s.data.shape.end());
    if (s.grid.domain != config.domain || item != config.item_shape() ||
        s.grid.channels != config.channels)
      throw InvalidInputError(
          file_message(p, "tensor " + describe(s.grid.domain, item, s.grid.channels) +
                              " does not match the model's " +
                              describe(config.domain, config.item_shape(), config.channels)));
    in.names.insert(in.names.end(), s.names.begin(), s.names.end());
    in.area.insert(in.area.end(), s.surface_area.begin(), s.surface_area.end());
    in.count.insert(in.count.end(), s.vertex_count.begin(), s.vertex_count.end());
    parts.push_back(to_torch(s.data));
  }
  if (parts.empty()) throw InvalidInputError("sample: this mode needs --inputs");
  in.x = torch::cat(parts, 0);
  return in;
}

// Decodes [N, Z] in chunks (eval mode, no gradients) to de-normalized tensors.
torch::Tensor decode_all(VaeNet& net, const VaeConfig& config, const torch::Tensor& z) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> out;
  for (int64_t lo = 0; lo < z.size(0); lo += 16)
    out.push_back(denormalize(config, net->decode(z.slice(0, lo, std::min(z.size(0), lo + 16)))));
  return torch::cat(out, 0);
}

std::vector<double> row(const torch::Tensor& z, int64_t i) {
  const torch::Tensor r = z[i].contiguous().to(torch::kFloat64);
  return std::vector<double>(r.data_ptr<double>(), r.data_ptr<double>() + r.numel());
}

std::string index_id(const std::string& prefix, int64_t i) {
  char b[32];
  std::snprintf(b, sizeof(b), "%s_%03lld", prefix.c_str(), static_cast<long long>(i));
  return b;
}

}  // namespace

SampleResult sample_vae(const ModelFiles& files, const SampleOptions& o) {
  set_learning_threads(o.threads);
  keep_freed_memory();
  VaeConfig config;
  VaeNet net = load_model(files, &config);
  const std::string model_sha = sha256_file(files.weights());
  SampleResult res;

  if (o.mode == SampleMode::kEncode) {
    const Inputs in = read_inputs(o.inputs, config);
    const torch::Tensor mu = encode_means(net, normalize(config, in.x), 16).to(torch::kFloat64);
    const int64_t N = mu.size(0), Z = mu.size(1);
    Eigen::MatrixXd M(N, Z);
    for (int64_t i = 0; i < N; ++i) {
      res.mu.push_back(row(mu, i));
      for (int64_t k = 0; k < Z; ++k) M(i, k) = res.mu.back()[static_cast<size_t>(k)];
    }
    res.names = in.names;
    const PcaPlane plane = pca_plane(M);
    res.pc_variance = plane.variance;
    const Eigen::MatrixXd& P = plane.points;
    for (int64_t i = 0; i < N; ++i) res.pc.push_back({P(i, 0), P(i, 1)});
    return res;
  }

  torch::Tensor z;
  std::vector<std::string> ids;
  std::vector<std::vector<double>> mixes;
  std::vector<double> areas, counts;
  if (o.mode == SampleMode::kRandom) {
    if (o.count < 1 || o.count > 100000)
      throw InvalidInputError("sample: --count must be in [1, 100000]");
    at::Generator gen = at::detail::createCPUGenerator(o.seed);
    if (o.prior == SamplePrior::kStandard) {
      z = torch::randn({o.count, config.latent}, gen, torch::kFloat32);
    } else {
      // z = m + Cᵀε/√(n−1) with C the centred training means: exactly N(m, S), S their
      // covariance (of rank < n), without factorizing S.
      const H5File f = H5File::open(files.latent());
      const torch::Tensor mu = to_torch(f.read_tensor("mu", {-1, config.latent}));
      const int64_t n = mu.size(0);
      if (n < 2) throw InvalidInputError(file_message(files.latent(), "fewer than 2 latent means"));
      const torch::Tensor m = mu.mean(0, true), C = mu - m;
      const torch::Tensor eps = torch::randn({o.count, n}, gen, torch::kFloat32);
      z = m + torch::matmul(eps, C) / std::sqrt(static_cast<double>(n - 1));
    }
    for (int i = 0; i < o.count; ++i) ids.push_back(index_id("random", i));
  } else {
    const Inputs in = read_inputs(o.inputs, config);
    const torch::Tensor mu = encode_means(net, normalize(config, in.x), 16);
    const int64_t N = mu.size(0);
    if (o.mode == SampleMode::kReconstruct) {
      z = mu;
      ids = in.names;
      areas = in.area;
      counts = in.count;
    } else {
      if (N != 2 && N != 3)
        throw InvalidInputError(
            "sample: interpolate takes 2 (linear) or 3 (triangle) shapes, got " +
            std::to_string(N));
      if (o.steps < 2) throw InvalidInputError("sample: --steps must be at least 2");
      const int K = o.steps - 1;
      std::vector<torch::Tensor> zs;
      for (int i = 0; i <= K; ++i)
        for (int j = 0; j <= (N == 3 ? K - i : 0); ++j) {
          std::vector<double> w =
              N == 2 ? std::vector<double>{1.0 - double(i) / K, double(i) / K}
                     : std::vector<double>{double(K - i - j) / K, double(i) / K, double(j) / K};
          torch::Tensor zi = torch::zeros({config.latent});
          double a = 0, c = 0;
          for (int64_t k = 0; k < N; ++k) {
            zi += w[static_cast<size_t>(k)] * mu[k];
            a += w[static_cast<size_t>(k)] * in.area[static_cast<size_t>(k)];
            c += w[static_cast<size_t>(k)] * in.count[static_cast<size_t>(k)];
          }
          zs.push_back(zi);
          mixes.push_back(w);
          areas.push_back(a);
          counts.push_back(c);
          ids.push_back(N == 2 ? index_id("interp", i)
                               : "interp_" + std::to_string(K - i - j) + "_" + std::to_string(i) +
                                     "_" + std::to_string(j));
        }
      z = torch::stack(zs);
    }
  }

  const torch::Tensor x = decode_all(net, config, z);
  for (int64_t i = 0; i < x.size(0); ++i) {
    Sample s;
    s.id = ids[static_cast<size_t>(i)];
    s.z = row(z, i);
    if (!mixes.empty()) s.mix = mixes[static_cast<size_t>(i)];
    Representation& r = s.rep;
    r.domain = config.domain;
    r.level = config.level;
    r.patch = config.patch;
    r.half_width = config.half_width;
    r.channels = config.channels;
    r.tensor = from_torch(x[i]);
    for (float v : r.tensor.data)
      if (!std::isfinite(v)) throw SolverError("sample: the decoder produced non-finite values");
    r.surface_area = areas.empty() ? config.mean_surface_area : areas[static_cast<size_t>(i)];
    // A generated density defines its own vertex count (what cvt will realize); h is
    // consistent with that density, so the count must follow it.
    r.vertex_count = is_coords(r) ? std::llround(counts.empty() ? config.mean_vertex_count
                                                                : counts[static_cast<size_t>(i)])
                                  : std::llround(expected_point_count(r));
    r.provenance = {{"model_sha256", model_sha},
                    {"mode", enum_name(o.mode)},
                    {"seed", o.seed},
                    {"prior", enum_name(o.prior)},
                    {"z", s.z},
                    {"mix", s.mix},
                    {"inputs", o.inputs}};
    res.samples.push_back(std::move(s));
  }
  return res;
}

}  // namespace bonnet
