#include <random>

#include <catch2/catch.hpp>

#include "../helpers.h"
#include "core/errors.h"
#include "eval/predictors.h"
#include "raster/icosphere_grid.h"
#include "raster/representation.h"

using namespace bonnet;

namespace {

// Items of a level-2, P = 4 sphere grid: h = its class's pattern + 0.3·α·q (α ~ N(0, 1), q one
// shared direction), log 𝔡 = 1 + small noise. Written as single files and stacked by name.
std::string write_stack(const std::string& dir, const std::string& stack,
                        const std::vector<std::string>& names, uint64_t seed) {
  const int64_t F = 320, P = 4, n = F * 2 * P * P;
  std::mt19937_64 pattern_gen(1);  // the same patterns in every stack
  std::normal_distribution<float> g(0, 1);
  std::vector<float> a(n), b(n), q(n);
  for (int64_t i = 0; i < n; ++i)
    a[i] = g(pattern_gen), b[i] = g(pattern_gen), q[i] = g(pattern_gen);
  std::mt19937_64 gen(seed);
  std::vector<std::string> files;
  for (const auto& name : names) {
    Representation rep;
    rep.level = 2;
    rep.patch = static_cast<int>(P);
    rep.half_width = IcosphereGrid::get(2, static_cast<int>(P)).half_width();
    rep.vertex_count = 1000;
    rep.surface_area = 1;
    rep.tensor.shape = {F, 2, P, P};
    rep.tensor.data.resize(static_cast<size_t>(n));
    const std::vector<float>& pattern = name[0] == 'a' ? a : b;
    const float alpha = 0.3f * g(gen);
    for (int64_t i = 0; i < n; ++i) {
      const bool h = (i / (P * P)) % 2 == 0;
      rep.tensor.data[static_cast<size_t>(i)] = h ? pattern[i] + alpha * q[i] : 1 + 0.1f * g(gen);
    }
    files.push_back(dir + "/" + name + ".h5");
    write_representation(files.back(), rep);
  }
  stack_representations(files, names, dir + "/" + stack);
  return dir + "/" + stack;
}

}  // namespace

TEST_CASE("predictors: the class mean, PCA per channel and a compared stack", "[eval]") {
  const std::string dir = test::scratch_dir("predictors");
  const std::string train =
      write_stack(dir, "train.h5", {"a_0", "a_1", "a_2", "a_3", "b_0", "b_1", "b_2", "b_3"}, 2);
  const std::string test = write_stack(dir, "test.h5", {"a_4", "b_4", "b_5"}, 3);
  PredictorOptions o;
  o.pca_dims = {1, 2, 50};
  o.compare = {test};
  const PredictorReport r = reference_predictors(train, test, o);
  REQUIRE(r.channels == std::vector<std::string>{"h", "log_density"});
  CHECK(r.train_count == 8);
  CHECK(r.test_count == 3);
  REQUIRE(r.rows.size() == 6);
  auto row = [&](const std::string& name) {
    for (const auto& e : r.rows)
      if (e.predictor == name) return e;
    FAIL("no row " << name);
    return r.rows.front();
  };
  // h: the patterns differ by far more than α·q, so the class mean leaves only α·q.
  const double mean_h = row("training mean").mse[0], class_h = row("class mean").mse[0];
  CHECK(mean_h > 0.5);
  CHECK(class_h < 0.5 * mean_h);
  // The centred training h spans {a − b, q}: two components reproduce any held-out h.
  CHECK(row("pca 1 per channel").mse[0] > 1e-3);
  CHECK(row("pca 2 per channel").mse[0] < 1e-6);
  // Capped at the training count − 1, directions without variance dropped.
  CHECK(row("pca 7 per channel").mse[0] < 1e-6);
  // log 𝔡 is noise around its mean: the mean's error is the noise plus that of an 8-item mean
  // (1 + 1/8 in normalized units), and no predictor does better.
  CHECK(row("training mean").mse[1] == Approx(1.125).margin(0.03));
  CHECK(row("pca 7 per channel").mse[1] >= 0.9 * row("training mean").mse[1]);
  // Every held-out item predicted by itself.
  CHECK(row(test).mse[0] == 0);
  CHECK(row(test).by_class.at("a")[0] == 0);
  CHECK(row("class mean").by_class.size() == 2);

  PredictorOptions missing;
  missing.compare = {train};
  CHECK_THROWS_AS(reference_predictors(train, test, missing), InvalidInputError);
  const std::string only_a = write_stack(dir, "only-a.h5", {"a_5", "a_6"}, 4);
  CHECK_THROWS_AS(reference_predictors(only_a, test, {}), InvalidInputError);  // no class b
}
