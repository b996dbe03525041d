// train_vae(): the training loop, checkpoints and the model files (learn/vae.h).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>

#include "core/errors.h"
#include "core/files.h"
#include "core/memory.h"
#include "eval/cluster.h"
#include "geometry/quaternion.h"
#include "io/hdf5.h"
#include "io/staged_outputs.h"
#include "learn/network.h"

namespace bonnet {

void to_json(nlohmann::json& j, const TrainOptions& o) {
  j = {{"epochs", o.epochs},
       {"batch", o.batch},
       {"latent", o.latent},
       {"invariant", o.invariant},
       {"lr", o.lr},
       {"lr_schedule", o.lr_schedule},
       {"weight_decay", o.weight_decay},
       {"kl_weight", o.kl_weight},
       {"kl_warmup", o.kl_warmup},
       {"free_bits", o.free_bits},
       {"val_split", o.val_split},
       {"augment", o.augment},
       {"memory_budget", o.memory_budget},
       {"seed", o.seed},
       {"threads", o.threads}};
}

void to_json(nlohmann::json& j, const TrainResult& r) {
  j = {{"config", r.config},
       {"latent_aggregate", r.aggregate},
       {"history", r.history},
       {"train_count", r.train_names.size()},
       {"val_count", r.val_names.size()},
       {"val_names", r.val_names},
       {"best_val_epoch", r.best_val_epoch},
       {"streamed", r.streamed},
       {"threads", r.threads},
       {"resumed_from_epoch", r.resumed_from}};
}

namespace {

// Uniform index in [0, n) from the generator (the same on every platform).
size_t below(std::mt19937_64& gen, size_t n) {
  return static_cast<size_t>(gen() % n);
}

void shuffle(std::vector<int64_t>& v, std::mt19937_64& gen) {
  for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[below(gen, i)]);
}

// Bytes of a string as a uint8 tensor, and back (strings inside a torch archive).
torch::Tensor bytes_tensor(const std::string& s) {
  torch::Tensor t = torch::empty({static_cast<int64_t>(s.size())}, torch::kUInt8);
  std::memcpy(t.data_ptr<uint8_t>(), s.data(), s.size());
  return t;
}
std::string tensor_bytes(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous();
  return std::string(reinterpret_cast<const char*>(c.data_ptr<uint8_t>()),
                     static_cast<size_t>(c.numel()));
}

// The options that must agree for a checkpoint to be continued (threads and epochs may change).
nlohmann::json resumable(const TrainOptions& o, const std::string& dataset_sha256) {
  nlohmann::json j = o;
  j.erase("threads");
  j.erase("memory_budget");
  if (o.lr_schedule == LrSchedule::kConstant) j.erase("epochs");  // a cosine spans all epochs
  j["dataset_sha256"] = dataset_sha256;
  return j;
}

struct Checkpoint {
  int epoch = 0;
  std::vector<EpochRecord> history;
};

// LibTorch's file writer throws from its destructor when the disk is full (std::terminate);
// an archive serialized to memory is written by write_file, whose failures are reported.
std::string archive_bytes(torch::serialize::OutputArchive& ar) {
  std::ostringstream bytes;
  ar.save_to(bytes);
  return bytes.str();
}

void save_checkpoint(const std::string& path, VaeNet& net, torch::optim::AdamW& opt,
                     const at::Generator& noise, const std::mt19937_64& order, const Checkpoint& ck,
                     const nlohmann::json& key) {
  torch::serialize::OutputArchive ar, model_ar, opt_ar;
  net->save(model_ar);
  opt.save(opt_ar);
  ar.write("model", model_ar);
  ar.write("optimizer", opt_ar);
  ar.write("epoch", torch::tensor(static_cast<int64_t>(ck.epoch)));
  ar.write("noise_rng", noise.get_state());
  std::ostringstream rng;
  rng << order;
  ar.write("order_rng", bytes_tensor(rng.str()));
  ar.write("history", bytes_tensor(nlohmann::json(ck.history).dump()));
  ar.write("key", bytes_tensor(canonical_json(key)));
  write_text_atomically(path, archive_bytes(ar));
}

Checkpoint load_checkpoint(const std::string& path, VaeNet& net, torch::optim::AdamW& opt,
                           at::Generator& noise, std::mt19937_64& order,
                           const nlohmann::json& key) {
  Checkpoint ck;
  try {
    torch::serialize::InputArchive ar, model_ar, opt_ar;
    ar.load_from(path);
    torch::Tensor t;
    ar.read("key", t);
    if (tensor_bytes(t) != canonical_json(key))
      throw InvalidInputError(file_message(
          path, "the checkpoint was made with another dataset or other options (" +
                    tensor_bytes(t) + "); train without --resume or into another directory"));
    ar.read("model", model_ar);
    net->load(model_ar);
    ar.read("optimizer", opt_ar);
    opt.load(opt_ar);
    ar.read("epoch", t);
    ck.epoch = static_cast<int>(t.item<int64_t>());
    ar.read("noise_rng", t);
    noise.set_state(t);
    ar.read("order_rng", t);
    std::istringstream rng(tensor_bytes(t));
    rng >> order;
    ar.read("history", t);
    for (const auto& e : nlohmann::json::parse(tensor_bytes(t)))
      ck.history.push_back(e.get<EpochRecord>());
  } catch (const InvalidInputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InvalidInputError(file_message(path, "corrupt or truncated checkpoint"));
  }
  if (ck.epoch != static_cast<int>(ck.history.size()))
    throw InvalidInputError(file_message(path, "corrupt checkpoint (epoch and history differ)"));
  return ck;
}

// The training items, held in memory when they fit the budget, else read batch by batch.
class Items {
 public:
  Items(const StackRows& rows, const std::vector<int64_t>& keep, double budget_mib) : rows_(rows) {
    const auto& item = rows.info().grid.tensor.shape;
    int64_t per = 1;
    for (int64_t d : item) per *= d;
    if (static_cast<double>(per) * 4 * static_cast<double>(keep.size()) <= budget_mib * 1048576) {
      std::vector<int64_t> shape = {static_cast<int64_t>(keep.size())};
      shape.insert(shape.end(), item.begin(), item.end());
      held_ = torch::empty(shape, torch::kFloat32);  // filled in place: no second copy
      for (size_t k = 0; k < keep.size(); ++k) {
        const Tensor t = rows.rows(keep[k], 1);
        std::memcpy(held_[static_cast<int64_t>(k)].data_ptr<float>(), t.data.data(),
                    t.data.size() * sizeof(float));
        slot_[keep[k]] = static_cast<int64_t>(k);
      }
    }
  }
  bool streamed() const { return !held_.defined(); }
  /// Raw (unnormalized) items `idx`: [n, ...item].
  torch::Tensor get(const std::vector<int64_t>& idx) const {
    if (streamed()) {
      std::vector<torch::Tensor> parts;
      for (int64_t i : idx) parts.push_back(to_torch(rows_.rows(i, 1)));
      return torch::cat(parts, 0);
    }
    std::vector<int64_t> s;
    for (int64_t i : idx) s.push_back(slot_.at(i));
    return held_.index_select(0, torch::tensor(s));
  }

 private:
  const StackRows& rows_;
  torch::Tensor held_;
  std::map<int64_t, int64_t> slot_;
};

// Channel mean and population standard deviation over the items `idx`, one item at a time
// (Chan's pairwise merge of per-item means and sums of squared deviations, in double), so the
// pass over a streamed stack holds one item.
void channel_statistics(const Items& items, const std::vector<int64_t>& idx, VaeConfig& config) {
  std::vector<double> mean, m2;
  double count = 0;
  for (int64_t i : idx) {
    const torch::Tensor x = channels_first(config, items.get({i}).to(torch::kFloat64));
    const torch::Tensor m = x.mean(1), d2 = (x - m.unsqueeze(1)).pow(2).sum(1);
    const double n = static_cast<double>(x.size(1));
    mean.resize(static_cast<size_t>(x.size(0)), 0.0);
    m2.resize(mean.size(), 0.0);
    for (size_t c = 0; c < mean.size(); ++c) {
      const double mc = m[static_cast<int64_t>(c)].item<double>();
      const double delta = mc - mean[c], total = count + n;
      mean[c] += delta * n / total;
      m2[c] += d2[static_cast<int64_t>(c)].item<double>() + delta * delta * count * n / total;
    }
    count += n;
  }
  config.channel_mean = mean;
  config.channel_std.clear();
  for (double v : m2) config.channel_std.push_back(std::max(std::sqrt(v / count), 1e-8));
}

// Turns each item of a normalized batch [B, ...item] by its own random rotation of the domain
// (with `flips_only`, a random one of Augment::kFlips's turns). The rotations are drawn in
// order from `gen`; their resamplings are built in parallel.
torch::Tensor rotate_batch(const VaeConfig& config, const torch::Tensor& x, std::mt19937_64& gen,
                           bool flips_only) {
  const bool sphere = config.on_sphere();
  const int64_t B = x.size(0), C = static_cast<int64_t>(config.channels.size());
  std::vector<Eigen::Matrix3d> R(static_cast<size_t>(B));
  std::vector<double> angle(static_cast<size_t>(B));
  for (int64_t b = 0; b < B; ++b) {
    if (sphere && !flips_only) {
      R[static_cast<size_t>(b)] = random_rotation(gen);
      continue;
    }
    const double u = uniform01(gen);
    if (sphere) {
      // Identity or a half turn about x, y or z: diag(±1, ±1, ±1) with determinant +1.
      const int k = std::min(3, static_cast<int>(4 * u));  // 3: the identity
      Eigen::Vector3d d = Eigen::Vector3d::Ones();
      if (k < 3) d = -d, d[k] = 1;
      R[static_cast<size_t>(b)] = d.asDiagonal();
    } else {
      angle[static_cast<size_t>(b)] = flips_only ? (u < 0.5 ? 0 : M_PI) : 2 * M_PI * u;
    }
  }
  std::vector<GridResampling> maps(static_cast<size_t>(B));
  at::parallel_for(0, B, 1, [&](int64_t lo, int64_t hi) {
    for (int64_t b = lo; b < hi; ++b)
      maps[static_cast<size_t>(b)] =
          sphere ? sphere_rotation_resampling(config.level, config.patch, R[static_cast<size_t>(b)])
                 : disk_rotation_resampling(config.patch, angle[static_cast<size_t>(b)]);
  });
  std::vector<torch::Tensor> out;
  for (int64_t b = 0; b < B; ++b) {
    const GridResampling& r = maps[static_cast<size_t>(b)];
    const torch::Tensor index =
        torch::from_blob(const_cast<int32_t*>(r.index.data()), {4 * r.points}, torch::kInt32)
            .to(torch::kInt64);
    const torch::Tensor weight =
        torch::from_blob(const_cast<float*>(r.weight.data()), {r.points, 4}, torch::kFloat32);
    // [C, spatial]: the sphere's [F, C, P, P] item with the channel axis first.
    torch::Tensor xs = sphere ? x[b].transpose(0, 1).reshape({C, -1}) : x[b].reshape({C, -1});
    torch::Tensor y = (xs.index_select(1, index).view({C, r.points, 4}) * weight).sum(2);
    if (sphere)
      y = y.view({C, x.size(1), config.patch, config.patch}).transpose(0, 1);
    else
      y = y.view({C, config.patch, config.patch});
    out.push_back(y);
  }
  return torch::stack(out, 0).contiguous();
}

// The learning rate of optimizer step t of T.
double scheduled_lr(const TrainOptions& o, int64_t t, int64_t T) {
  if (o.lr_schedule == LrSchedule::kConstant || T <= 1) return o.lr;
  const double floor = 0.01,
               c = 0.5 * (1 + std::cos(M_PI * static_cast<double>(t) / static_cast<double>(T - 1)));
  return o.lr * (floor + (1 - floor) * c);
}

std::string duration(double s) {
  char b[32];
  if (s >= 60)
    std::snprintf(b, sizeof(b), "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else
    std::snprintf(b, sizeof(b), "%.0fs", s);
  return b;
}

void write_history_csv(const std::string& path, const std::vector<EpochRecord>& h,
                       const std::vector<std::string>& channels) {
  std::ostringstream out;
  out << "epoch,train_loss,train_recon,train_kl,val_loss,val_recon,val_kl,seconds";
  for (const auto& c : channels) out << ",val_recon_" << c;
  out << "\n";
  char line[256];
  for (const auto& r : h) {
    std::snprintf(line, sizeof(line), "%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.3f", r.epoch,
                  r.train_loss, r.train_recon, r.train_kl, r.val_loss, r.val_recon, r.val_kl,
                  r.seconds);
    out << line;
    for (size_t c = 0; c < channels.size(); ++c) {
      std::snprintf(line, sizeof(line), ",%.9g",
                    c < r.val_recon_channels.size() ? r.val_recon_channels[c] : 0.0);
      out << line;
    }
    out << "\n";
  }
  write_file(path, out.str());
}

}  // namespace

std::vector<int64_t> stratified_holdout(const std::vector<std::string>& names, double share,
                                        uint64_t seed) {
  std::map<std::string, std::vector<int64_t>> by_name, classes;
  for (size_t i = 0; i < names.size(); ++i)
    by_name[class_from_name(names[i])].push_back(static_cast<int64_t>(i));
  // Classes of one shape are split as one group (names without a class, e.g. cow, bull).
  for (auto& [name, idx] : by_name) {
    auto& group = classes[idx.size() > 1 ? name : std::string()];
    group.insert(group.end(), idx.begin(), idx.end());
  }
  std::mt19937_64 gen(seed);
  std::vector<int64_t> held;
  for (auto& [name, idx] : classes) {
    shuffle(idx, gen);
    int64_t n = std::llround(share * static_cast<double>(idx.size()));
    if (share > 0 && idx.size() >= 2) n = std::max<int64_t>(n, 1);
    n = std::min<int64_t>(n, static_cast<int64_t>(idx.size()) - (idx.size() >= 2 ? 1 : 0));
    held.insert(held.end(), idx.begin(), idx.begin() + std::max<int64_t>(n, 0));
  }
  std::sort(held.begin(), held.end());
  return held;
}

namespace {

// The stratified split of the stack's shapes (their names recorded in `res`).
struct Split {
  std::vector<int64_t> train, val;
};
Split split_shapes(const RepresentationStack& info, const TrainOptions& o, TrainResult& res) {
  Split s;
  const int64_t N = info.count();
  s.val = stratified_holdout(info.names, o.val_split, o.seed);
  for (int64_t i = 0, k = 0; i < N; ++i)
    if (k < static_cast<int64_t>(s.val.size()) && s.val[static_cast<size_t>(k)] == i)
      ++k;
    else
      s.train.push_back(i);
  if (s.train.size() < 2)
    throw InvalidInputError("train-vae: " + std::to_string(N) +
                            " shapes leave fewer than 2 to "
                            "train on after the validation split");
  for (auto i : s.train) res.train_names.push_back(info.names[static_cast<size_t>(i)]);
  for (auto i : s.val) res.val_names.push_back(info.names[static_cast<size_t>(i)]);
  return s;
}

// The training shapes' mean surface area and vertex count (what sample scales its meshes to).
void shape_means(const RepresentationStack& info, const std::vector<int64_t>& train,
                 VaeConfig& config) {
  config.mean_surface_area = config.mean_vertex_count = 0;
  for (auto i : train) {
    config.mean_surface_area += info.surface_area[static_cast<size_t>(i)];
    config.mean_vertex_count += info.vertex_count[static_cast<size_t>(i)];
  }
  config.mean_surface_area /= static_cast<double>(train.size());
  config.mean_vertex_count /= static_cast<double>(train.size());
}

// What the epochs share: the data, the net, its optimizer and the two random streams.
struct Trainer {
  const TrainOptions& o;
  const VaeConfig& config;
  const Items& items;
  VaeNet& net;
  torch::optim::AdamW& opt;
  at::Generator& noise;
  std::mt19937_64& order_rng;
  const TrainLog& log;
  int64_t n_batches = 0, steps_total = 0;

  // Normalized items idx[lo, hi).
  torch::Tensor batch(const std::vector<int64_t>& idx, size_t lo, size_t hi) const {
    return normalize(
        config, items.get(std::vector<int64_t>(idx.begin() + static_cast<std::ptrdiff_t>(lo),
                                               idx.begin() + static_cast<std::ptrdiff_t>(hi))));
  }

  // One pass over the training shapes in a fresh order; the losses into rec's train fields.
  // `eta` gives the time left after each batch, for the progress lines.
  void train_epoch(int epoch, const std::vector<int64_t>& train, EpochRecord& rec,
                   const std::function<double()>& eta) {
    const int64_t n_train = static_cast<int64_t>(train.size());
    net->train();
    std::vector<int64_t> perm = train;
    shuffle(perm, order_rng);
    for (int64_t b = 0; b < n_batches; ++b) {
      const int64_t step = static_cast<int64_t>(epoch - 1) * n_batches + b;
      const double lr = scheduled_lr(o, step, steps_total);
      for (auto& g : opt.param_groups())
        static_cast<torch::optim::AdamWOptions&>(g.options()).lr(lr);
      const double beta = o.kl_warmup > 0
                              ? o.kl_weight * std::min(1.0, static_cast<double>(step + 1) /
                                                                (o.kl_warmup * n_batches))
                              : o.kl_weight;
      const size_t lo = static_cast<size_t>(b * n_train / n_batches),
                   hi = static_cast<size_t>((b + 1) * n_train / n_batches);
      torch::Tensor x = batch(perm, lo, hi);
      if (o.augment != Augment::kNone)
        x = rotate_batch(config, x, order_rng, o.augment == Augment::kFlips);
      auto [mu, logvar] = net->encode(x);
      const torch::Tensor eps = torch::randn(mu.sizes(), noise, torch::kFloat32);
      const torch::Tensor x_hat = net->decode(mu + torch::exp(0.5 * logvar) * eps);
      const LossTerms t = vae_loss(x, x_hat, mu, logvar, beta, o.free_bits);
      opt.zero_grad();
      t.loss.backward();
      opt.step();
      const double w = static_cast<double>(hi - lo) / static_cast<double>(n_train);
      const double loss = t.loss.item<double>();
      if (!std::isfinite(loss))
        throw SolverError("train-vae: the loss became non-finite at epoch " +
                          std::to_string(epoch) + " (try a smaller --lr)");
      rec.train_loss += w * loss;
      rec.train_recon += w * t.recon.item<double>();
      rec.train_kl += w * t.kl.item<double>();
      if (!o.quiet) {
        char line[160];
        std::snprintf(line, sizeof(line), "epoch %d/%d batch %lld/%lld loss %.5f ETA %s", epoch,
                      o.epochs, static_cast<long long>(b + 1), static_cast<long long>(n_batches),
                      loss, duration(eta()).c_str());
        log(line);
      }
    }
  }

  // The validation shapes decoded at z = μ: their losses, overall and per channel, into rec.
  void validate(const std::vector<int64_t>& val, EpochRecord& rec) {
    torch::NoGradGuard no_grad;
    net->eval();
    const size_t n = val.size();
    for (size_t lo = 0; lo < n; lo += static_cast<size_t>(o.batch)) {
      const size_t hi = std::min(n, lo + static_cast<size_t>(o.batch));
      const torch::Tensor x = batch(val, lo, hi);
      auto [mu, logvar] = net->encode(x);
      const torch::Tensor x_hat = net->decode(mu);
      const LossTerms t = vae_loss(x, x_hat, mu, logvar, o.kl_weight, 0);
      const double w = static_cast<double>(hi - lo) / static_cast<double>(n);
      const torch::Tensor per = channels_first(config, (x_hat - x).pow(2)).mean(1);
      rec.val_recon_channels.resize(static_cast<size_t>(per.size(0)), 0.0);
      for (int64_t c = 0; c < per.size(0); ++c)
        rec.val_recon_channels[static_cast<size_t>(c)] += w * per[c].item<double>();
      rec.val_loss += w * t.loss.item<double>();
      rec.val_recon += w * t.recon.item<double>();
      rec.val_kl += w * t.kl.item<double>();
    }
  }

  // The model directory's files but the checkpoint: weights, the training shapes' latent means
  // and log variances (the fitted prior of bonnet-sample), config and history; res.aggregate.
  void write_model(const ModelFiles& files, const StageFile& stage,
                   const std::vector<int64_t>& train, TrainResult& res) {
    net->eval();
    {
      torch::serialize::OutputArchive ar;
      net->save(ar);
      write_file(stage(files.weights()), archive_bytes(ar));
    }
    {
      torch::NoGradGuard no_grad;
      std::vector<torch::Tensor> mu, logvar;
      for (size_t lo = 0; lo < train.size(); lo += 16) {
        auto [m, v] = net->encode(batch(train, lo, std::min(train.size(), lo + 16)));
        mu.push_back(m);
        logvar.push_back(v);
      }
      const torch::Tensor m = torch::cat(mu, 0), v = torch::cat(logvar, 0);
      res.aggregate = latent_aggregate(m, v);
      H5File f = H5File::create(stage(files.latent()));
      f.write_tensor("mu", from_torch(m), false);
      f.write_tensor("logvar", from_torch(v), false);
      f.write_strings("names", res.train_names);
      f.close();
    }
    write_file(stage(files.config()), nlohmann::json(config).dump(2) + "\n");
    write_history_csv(stage(files.history()), res.history, config.channels);
  }
};

}  // namespace

LatentAggregate latent_aggregate(const torch::Tensor& mu, const torch::Tensor& logvar) {
  const torch::Tensor m = mu.to(torch::kFloat64), lv = logvar.to(torch::kFloat64);
  const torch::Tensor var = lv.exp().mean(0), m2 = m.pow(2).mean(0) + var;  // [Z]
  const torch::Tensor d = m - m.mean(0);
  const torch::Tensor cov = d.t().mm(d) / static_cast<double>(m.size(0));
  const torch::Tensor sorted = std::get<0>(m2.sort());
  LatentAggregate a;
  a.active = static_cast<int>((var < 0.5).sum().item<int64_t>());
  a.second_moment_min = sorted[0].item<double>();
  a.second_moment_max = sorted[-1].item<double>();
  a.second_moment_median = sorted[sorted.size(0) / 2].item<double>();
  a.widest_variance = torch::linalg_eigvalsh(cov).max().item<double>();
  const double trace = cov.trace().item<double>(), frob = cov.pow(2).sum().item<double>();
  a.effective_dimensions = frob > 0 ? trace * trace / frob : 0;
  a.kl_spread = 0.5 * (m2 - 1).sum().item<double>();
  a.kl_narrowness = -0.5 * lv.mean(0).sum().item<double>();
  return a;
}

namespace {

void check(const TrainOptions& o) {
  if (o.epochs < 1) throw InvalidInputError("train-vae: --epochs must be at least 1");
  if (o.batch < 2) throw InvalidInputError("train-vae: --batch must be at least 2 (batch norm)");
  if (!(o.val_split >= 0 && o.val_split < 1))
    throw InvalidInputError("train-vae: --val-split must be in [0, 1)");
  if (!(o.lr > 0) || !(o.kl_weight >= 0))
    throw InvalidInputError("train-vae: --lr must be > 0 and --kl-weight >= 0");
  if (!(o.weight_decay >= 0) || !(o.kl_warmup >= 0) || !(o.free_bits >= 0))
    throw InvalidInputError("train-vae: --weight-decay, --kl-warmup and --free-bits must be >= 0");
}

}  // namespace

TrainResult train_vae(const StackRows& data, const std::string& dataset_sha256,
                      const ModelFiles& files, const TrainOptions& o, const StageFile& stage,
                      const TrainLog& log) {
  check(o);
  const int threads = set_learning_threads(o.threads);
  keep_freed_memory();

  const RepresentationStack& info = data.info();
  TrainResult res;
  res.config = vae_config_for(info.grid, o.latent, o.invariant);
  VaeConfig& config = res.config;
  config.dataset_sha256 = dataset_sha256;

  // Split, stratified by class, deterministic given the seed; statistics of the training part.
  const Split split = split_shapes(info, o, res);
  std::vector<int64_t> all(static_cast<size_t>(info.count()));
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int64_t>(i);
  const Items items(data, all, o.memory_budget);
  res.streamed = items.streamed();
  res.threads = threads;
  channel_statistics(items, split.train, config);
  shape_means(info, split.train, config);

  torch::manual_seed(o.seed);
  VaeNet net(config);
  for (const auto& p : net->parameters()) config.parameters += p.numel();
  torch::optim::AdamW opt(net->parameters(),
                          torch::optim::AdamWOptions(o.lr).weight_decay(o.weight_decay));
  at::Generator noise = at::detail::createCPUGenerator(o.seed + 1);
  std::mt19937_64 order_rng(o.seed + 2);

  const nlohmann::json key = resumable(o, dataset_sha256);
  Checkpoint ck;
  if (o.resume && std::filesystem::exists(files.checkpoint())) {
    ck = load_checkpoint(files.checkpoint(), net, opt, noise, order_rng, key);
    res.resumed_from = ck.epoch;
    log("resuming " + files.checkpoint() + " after epoch " + std::to_string(ck.epoch));
  } else if (o.resume) {
    log("no checkpoint in " + files.dir + ": starting afresh");
  }
  std::filesystem::create_directories(files.dir);

  Trainer trainer{o, config, items, net, opt, noise, order_rng, log};
  // Batches of batch..2·batch−1 shapes, so none has a single one (batch norm needs two).
  trainer.n_batches = std::max<int64_t>(1, static_cast<int64_t>(split.train.size()) / o.batch);
  trainer.steps_total = trainer.n_batches * o.epochs;
  const auto t_start = std::chrono::steady_clock::now();
  int64_t batches_done = 0;
  const int64_t batches_total = trainer.n_batches * (o.epochs - ck.epoch);
  const auto eta = [&] {
    ++batches_done;
    const double el =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return el / static_cast<double>(batches_done) *
           static_cast<double>(batches_total - batches_done);
  };
  for (int epoch = ck.epoch + 1; epoch <= o.epochs; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    EpochRecord rec;
    rec.epoch = epoch;
    trainer.train_epoch(epoch, split.train, rec, eta);
    if (!split.val.empty()) trainer.validate(split.val, rec);
    rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ck.history.push_back(rec);
    ck.epoch = epoch;
    save_checkpoint(files.checkpoint(), net, opt, noise, order_rng, ck, key);
    char line[200];
    std::snprintf(line, sizeof(line),
                  "epoch %d/%d: train %.5f (recon %.5f, KL %.2f), val %.5f (recon %.5f) in %.1f s",
                  epoch, o.epochs, rec.train_loss, rec.train_recon, rec.train_kl, rec.val_loss,
                  rec.val_recon, rec.seconds);
    log(line);
  }
  res.history = ck.history;
  if (!split.val.empty())
    res.best_val_epoch =
        std::min_element(res.history.begin(), res.history.end(), [](const auto& a, const auto& b) {
          return a.val_recon < b.val_recon;
        })->epoch;
  trainer.write_model(files, stage, split.train, res);
  {
    const LatentAggregate& a = res.aggregate;
    char line[320];
    std::snprintf(line, sizeof(line),
                  "codes of the training shapes against N(0, I): %d of %d dimensions active, "
                  "second moment per dimension %.3g..%.3g (median %.3g), widest direction's "
                  "variance %.3g, effective dimensions %.1f, KL %.1f (spread) + %.1f (narrowness)",
                  a.active, config.latent, a.second_moment_min, a.second_moment_max,
                  a.second_moment_median, a.widest_variance, a.effective_dimensions, a.kl_spread,
                  a.kl_narrowness);
    log(line);
  }
  return res;
}

}  // namespace bonnet
