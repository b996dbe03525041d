#include <catch2/catch.hpp>

#include <map>

#include "../helpers.h"
#include "core/errors.h"
#include "geometry/curvature.h"
#include "geometry/quaternion.h"
#include "io/sha256.h"
#include "mesh/primitives.h"
#include "mesh/topology.h"
#include "param/parameterize.h"
#include "raster/disk_grid.h"
#include "raster/icosphere_grid.h"
#include "raster/representation.h"
#include "remesh/remesh.h"

using namespace bonnet;

namespace {

struct Shape {
  Mesh surface;
  Eigen::MatrixXd aligned;
};

// Remesh (5000) -> conformal map -> canonical alignment, cached per name.
const Shape& prepared(const std::string& name) {
  static std::map<std::string, Shape> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Shape s;
  s.surface = test::remeshed(name);
  const Parameterization p = parameterize(s.surface, {}, name);
  s.aligned = align_parameterization(mesh_from_matrices(p.uv, face_matrix(s.surface)), s.surface,
                                     p.domain, {})
                  .uv;
  return cache[name] = s;
}

// ∫ 𝔡 dA over the sphere from the tensor, by quadrature on a level-6 icosphere.
double integrated_density(const Representation& rep) {
  const Mesh q = icosphere(6);
  Eigen::VectorXd A = face_areas(q);
  A *= 4 * M_PI / A.sum();
  Eigen::MatrixXd C(q.n_faces(), 3);
  for (auto f : q.faces())
    C.row(f.idx()) = to_eigen(q.calc_face_centroid(f)).normalized().transpose();
  const Eigen::MatrixXd v = lookup_sphere(rep, C);
  return (v.col(1).array().exp() * A.array()).sum();
}

// The normalized face barycentres of the aligned mesh (#F x 3), where h is sampled.
Eigen::MatrixXd face_barycentres(const Mesh& surface, const Eigen::MatrixXd& S) {
  Eigen::MatrixXd C(surface.n_faces(), 3);
  for (auto f : surface.faces()) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (auto v : surface.fv_range(f)) c += S.row(v.idx()).transpose();
    C.row(f.idx()) = c.normalized().transpose();
  }
  return C;
}

// Σ h² on the aligned mesh with h looked up from the tensor at the face barycentres.
double willmore_from_tensor(const Representation& rep, const Mesh& surface,
                            const Eigen::MatrixXd& S) {
  return lookup_sphere(rep, face_barycentres(surface, S)).col(0).squaredNorm();
}

double relative_l2(const Tensor& a, const Tensor& b) {
  double num = 0, den = 0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    num += (a.data[i] - b.data[i]) * (a.data[i] - b.data[i]);
    den += b.data[i] * b.data[i];
  }
  return std::sqrt(num / den);
}

}  // namespace

TEST_CASE("icosphere grid: hierarchical numbering, frames, half-width, location", "[raster]") {
  const IcosphereGrid& g = IcosphereGrid::get(2, 32);
  CHECK(g.n_faces() == 320);
  CHECK(&g == &IcosphereGrid::get(2, 32));  // cached
  // Children of face q at level k contain the centre of q's middle child, and lie inside q.
  for (int q = 0; q < 80; ++q)
    for (int c = 4 * q; c < 4 * q + 4; ++c) CHECK(g.locate(g.center(c)) == c);
  const Eigen::MatrixXi& F1 = g.faces(1);
  const Eigen::MatrixXi& F2 = g.faces(2);
  for (int q = 0; q < 80; ++q) {
    // the corner children share corner k of the parent
    for (int k = 0; k < 3; ++k) CHECK(F2(4 * q + k, 0) == F1(q, k));
  }
  for (int f = 0; f < 320; ++f) {
    CHECK(std::abs(g.t1(f).dot(g.center(f))) < 1e-12);
    CHECK(g.t1(f).cross(g.t2(f)).dot(g.center(f)) == Approx(1.0));
  }
  // Every face's corners project inside its patch, and l is tight.
  double worst = 0;
  for (int f = 0; f < 320; ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d uv = g.patch_coordinates(f, g.vertices().row(F2(f, k)).transpose());
      worst = std::max({worst, std::abs(uv[0]), std::abs(uv[1])});
    }
  CHECK(worst == Approx(g.half_width()));
}

TEST_CASE("lookup reproduces a smooth function rasterized on the grid", "[raster]") {
  // A smooth sphere function sampled densely, rasterized, then looked up elsewhere.
  const Mesh s = icosphere(5);
  Eigen::MatrixXd S = vertex_matrix(s);
  Representation rep;
  rep.level = 2;
  rep.patch = 32;
  const IcosphereGrid& g = IcosphereGrid::get(2, 32);
  rep.half_width = g.half_width();
  rep.tensor.shape = {320, 2, 32, 32};
  rep.tensor.data.resize(320 * 2 * 32 * 32);
  auto fn = [](const Eigen::Vector3d& p) { return std::sin(3 * p.x()) + p.y() * p.z(); };
  for (int f = 0; f < 320; ++f)
    for (int ij = 0; ij < 1024; ++ij) {
      const Eigen::Vector3d p = g.grid_points().row(f * 1024 + ij).transpose();
      rep.tensor.data[(f * 2) * 1024 + ij] = static_cast<float>(fn(p));
      rep.tensor.data[(f * 2 + 1) * 1024 + ij] = static_cast<float>(-fn(p));
    }
  const Eigen::MatrixXd v = lookup_sphere(rep, S);
  double err = 0;
  for (Eigen::Index i = 0; i < S.rows(); ++i)
    err = std::max(err, std::abs(v(i, 0) - fn(S.row(i).transpose())));
  CHECK(err < 5e-3);
}

TEST_CASE("rasterize: density integrates to the vertex count, h back to W", "[raster][real]") {
  // Measured (docs/results.md): the 2 % / 3 % hold where the conformal map distorts little
  // (hand); shapes whose limbs the map shrinks by orders of magnitude put many faces inside
  // one grid cell, which no 320 x 32 x 32 grid resolves. Bounds = measured with a margin.
  struct Case {
    const char* name;
    double density_tol, w_tol;
  };
  // W from the tensor with the default h fit (IDW alone: hand 304, homer 127, cow 3065, bull
  // 268, camel 228 of 332, 308, 801, 638, 847): hand 319, homer 182, cow 404, bull 430,
  // camel 403.
  for (const Case c : {Case{"hand", 0.02, 0.06}, Case{"homer", 0.15, 0.45}, Case{"cow", 0.2, 0.6},
                       Case{"bull", 0.2, 0.4}, Case{"camel", 0.4, 0.6}}) {
    INFO(c.name);
    const Shape& s = prepared(c.name);
    const Representation rep = rasterize_sphere(s.surface, s.aligned, {});
    CHECK(rep.tensor.shape == std::vector<int64_t>{320, 2, 32, 32});
    const double n = integrated_density(rep);
    const double W = willmore_energy(mean_curvature_half_density(s.surface));
    const double W2 = willmore_from_tensor(rep, s.surface, s.aligned);
    WARN(c.name << ": integral of density " << n << " for " << s.surface.n_vertices()
                << " vertices; W " << W << ", from the tensor " << W2);
    CHECK(std::abs(n / s.surface.n_vertices() - 1) <= c.density_tol);
    CHECK(std::abs(W2 / W - 1) <= c.w_tol);
  }
}

TEST_CASE("rasterize: the h fit reads h back at the faces closer than IDW", "[raster][real]") {
  // The W-norm of the lookup's error at the face barycentres, Σ_f (lookup − h_f)², relative
  // to W = Σ_f h_f²: the quantity the fit minimizes (docs/design.md#representation).
  for (const char* name : {"hand", "cow"}) {
    INFO(name);
    const Shape& s = prepared(name);
    const Eigen::VectorXd h = mean_curvature_half_density(s.surface);
    const Eigen::MatrixXd C = face_barycentres(s.surface, s.aligned);
    auto error = [&](RasterFit fit) {
      RasterOptions o;
      o.h_fit = fit;
      return (lookup_sphere(rasterize_sphere(s.surface, s.aligned, o), C).col(0) - h)
                 .squaredNorm() /
             h.squaredNorm();
    };
    const double idw = error(RasterFit::kIdw), fit = error(RasterFit::kFit);
    WARN(name << ": lookup error / W: idw " << idw << ", fit " << fit);
    CHECK(fit <= 0.65 * idw);
  }
  RasterOptions bad;
  bad.h_fit = RasterFit::kFit;
  bad.fit_regularization = 0;
  CHECK_THROWS_AS(rasterize_sphere(prepared("hand").surface, prepared("hand").aligned, bad),
                  InvalidInputError);
}

TEST_CASE("rasterize: the log-density fit on limb-free spheres reads 𝔡 back closer than IDW",
          "[raster][real]") {
  // auto fits log 𝔡 where under kLimbFreeBelow of the faces are compressed 100-fold (blobby:
  // none) and keeps IDW on limbs (hand, cow); the fit stays within the range of
  // the vertex values, which exp would otherwise turn into a surplus of points.
  const Shape& b = prepared("blobby");
  const Eigen::VectorXd logd = domain_log_density(b.surface, b.aligned);
  auto error = [&](RasterFit fit, bool* fitted) {
    RasterOptions o;
    o.density_fit = fit;
    const Representation rep = rasterize_sphere(b.surface, b.aligned, o);
    *fitted = rep.density_fitted;
    const Eigen::VectorXd back = lookup_sphere(rep, b.aligned).col(1);
    CHECK(back.minCoeff() >= logd.minCoeff() - 1e-6);
    CHECK(back.maxCoeff() <= logd.maxCoeff() + 1e-6);
    return (back - logd).squaredNorm() / static_cast<double>(logd.size());
  };
  bool fitted_auto = false, fitted_idw = true;
  const double fit = error(RasterFit::kAuto, &fitted_auto);
  const double idw = error(RasterFit::kIdw, &fitted_idw);
  WARN("blobby: mean squared log-density lookup error: idw " << idw << ", fit " << fit);
  CHECK(fitted_auto);
  CHECK_FALSE(fitted_idw);
  CHECK(fit <= 0.5 * idw);
  for (const char* name : {"hand", "cow"}) {
    INFO(name);
    const Representation rep = rasterize_sphere(prepared(name).surface, prepared(name).aligned, {});
    CHECK(rep.compressed_face_share >= kLimbFreeBelow);
    CHECK_FALSE(rep.density_fitted);
  }
}

TEST_CASE("rasterize: landmark-aligned tensors do not see rigid motion or scale",
          "[raster][real]") {
  const Shape& s = prepared("hand");
  const Mesh moved =
      test::transformed(s.surface, test::random_rotation(5), Eigen::Vector3d(-2, 4, 1), 0.31);
  auto tensor = [](const Mesh& m) {
    const Parameterization p = parameterize(m, {}, "hand");
    Eigen::MatrixXd S = p.uv;
    align_sphere_landmarks(S, {17, 2000, 4100});
    return rasterize_sphere(m, S, {}).tensor;
  };
  CHECK(relative_l2(tensor(moved), tensor(s.surface)) <= 0.01);
}

TEST_CASE("rasterize: grid -> mesh -> grid round trip on a smooth shape", "[raster]") {
  Mesh m = icosphere(5);
  for (auto v : m.vertices()) {
    auto p = m.point(v);
    m.set_point(v, {1.4 * p[0], p[1], 0.8 * p[2]});
  }
  const Eigen::MatrixXd S = test::aligned_parameterization(m, "ellipsoid");
  const Representation rep = rasterize_sphere(m, S, {});
  // grid -> mesh: look the tensor up at the samples; mesh -> grid: rasterize those values.
  Eigen::MatrixXd C(m.n_faces(), 3);
  for (auto f : m.faces()) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (auto v : m.fv_range(f)) c += S.row(v.idx()).transpose();
    C.row(f.idx()) = c.normalized().transpose();
  }
  const Eigen::VectorXd h = lookup_sphere(rep, C).col(0);
  const Eigen::VectorXd logd = lookup_sphere(rep, S).col(1);
  const Tensor again = rasterize_values(m, S, h, logd, {});
  CHECK(relative_l2(again, rep.tensor) <= 0.01);
}

TEST_CASE("representation files: round trip, stacking and bad files", "[raster]") {
  const std::string dir = test::scratch_dir("rep");
  Mesh m = icosphere(4);
  const Parameterization p = parameterize(m, {}, "sphere");
  Representation rep = rasterize_sphere(m, p.uv, {});
  write_representation(dir + "/a.h5", rep);
  const Representation back = read_representation(dir + "/a.h5");
  CHECK(back.tensor.data == rep.tensor.data);
  CHECK(back.vertex_count == 2562);
  CHECK(back.half_width == rep.half_width);
  write_representation(dir + "/b.h5", rep);
  CHECK(sha256_file(dir + "/a.h5") == sha256_file(dir + "/b.h5"));
  stack_representations({dir + "/a.h5", dir + "/b.h5"}, {"a", "b"}, dir + "/s.h5");
  const H5File s = H5File::open(dir + "/s.h5");
  CHECK(s.read_tensor("representation", {2, 320, 2, 32, 32}).data.size() == 2 * 320 * 2 * 32 * 32);
  CHECK(s.read_strings("names") == std::vector<std::string>{"a", "b"});
  // Item by item, as training streams a stack: the same values as the full read.
  const StackRows rows(dir + "/s.h5");
  CHECK(rows.info().count() == 2);
  CHECK(rows.info().data.data.empty());
  CHECK(rows.info().grid.tensor.shape == std::vector<int64_t>{320, 2, 32, 32});
  CHECK(rows.rows(1, 1).data == rep.tensor.data);
  CHECK(rows.rows(0, 2).shape == std::vector<int64_t>{2, 320, 2, 32, 32});
  CHECK_THROWS_WITH(rows.rows(1, 2), Catch::Contains("s.h5") && Catch::Contains("outside"));
  const StackRows single(dir + "/a.h5");
  CHECK(single.info().count() == 1);
  CHECK(single.rows(0, 1).data == rep.tensor.data);
  {
    H5File f = H5File::create(dir + "/wrong.h5");
    Tensor t{{320, 2, 16, 16}, std::vector<float>(320 * 2 * 16 * 16, 0.f)};
    f.write_tensor("representation", t);
    f.set_attribute("representation", "domain", std::string("sphere"));
    f.set_attribute("representation", "level", int64_t{2});
    f.set_attribute("representation", "patch", int64_t{32});
  }
  CHECK_THROWS_WITH(read_representation(dir + "/wrong.h5"),
                    Catch::Contains("wrong.h5") && Catch::Contains("shape"));
  CHECK_THROWS_AS(rasterize_sphere(m, p.uv.topRows(100), {}), InvalidInputError);
  Eigen::MatrixXd off = p.uv;
  off.row(3) *= 1.1;
  CHECK_THROWS_WITH(rasterize_sphere(m, off, {}), Catch::Contains("not on the unit sphere"));
}

TEST_CASE("disk grid: symmetric Schwarz–Christoffel map and its inverse", "[raster]") {
  const DiskGrid& g = DiskGrid::get(65);
  const Eigen::MatrixXd& D = g.disk_points();
  auto at = [&](int i, int j) { return Eigen::Vector2d(D(i * 65 + j, 0), D(i * 65 + j, 1)); };
  CHECK(at(32, 32).norm() < 1e-9);
  for (int k = 0; k < 4; ++k) {
    const int i = (k == 0 || k == 1) ? 64 : 0, j = (k == 0 || k == 3) ? 64 : 0;
    const double expected = std::atan2(i == 64 ? 1.0 : -1.0, j == 64 ? 1.0 : -1.0);
    const Eigen::Vector2d z = at(i, j);
    CHECK(std::abs(z.norm() - 1) < 1e-12);
    CHECK(std::abs(std::remainder(std::atan2(z.y(), z.x()) - expected, 2 * M_PI)) < 1e-6);
  }
  // Edge midpoints go to the axes (D4 symmetry).
  CHECK(std::abs(at(32, 64).y()) < 1e-9);
  CHECK(at(32, 64).x() == Approx(1.0));
  // Inverse: grid point -> disk -> square.
  for (int i = 1; i < 64; i += 7)
    for (int j = 1; j < 64; j += 5) {
      const Eigen::Vector2d s = g.square_coordinates(at(i, j));
      CHECK(std::abs(s.x() - (-1 + 2.0 * j / 64)) < 1e-9);
      CHECK(std::abs(s.y() - (-1 + 2.0 * i / 64)) < 1e-9);
    }
}

TEST_CASE("rasterize disk: density integrates to the vertex count", "[raster][real]") {
  const Mesh& m = test::remeshed("mushroom");
  const Eigen::MatrixXd D = test::aligned_parameterization(m, "mushroom");
  const Representation rep = rasterize_disk(m, D, {});
  CHECK(rep.tensor.shape == std::vector<int64_t>{2, 256, 256});
  const Mesh q = disk(150);
  const Eigen::VectorXd A = face_areas(q);
  Eigen::MatrixXd C(q.n_faces(), 3);
  for (auto f : q.faces()) C.row(f.idx()) = to_eigen(q.calc_face_centroid(f)).transpose();
  const double n = (lookup_disk(rep, C).col(1).array().exp() * A.array()).sum() * M_PI / A.sum();
  Eigen::MatrixXd B(m.n_faces(), 3);
  for (auto f : m.faces()) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (auto v : m.fv_range(f)) c += D.row(v.idx()).transpose();
    B.row(f.idx()) = (c / 3).transpose();
  }
  const double W = willmore_energy(mean_curvature_half_density(m));
  const double W2 = lookup_disk(rep, B).col(0).squaredNorm();
  WARN("mushroom: integral of density " << n << " for " << m.n_vertices() << " vertices; W " << W
                                        << ", from the tensor " << W2);
  CHECK(std::abs(n / m.n_vertices() - 1) <= 0.03);
  CHECK(std::abs(W2 / W - 1) <= 0.2);  // IDW smooths the face-to-face variation of h
  write_representation(test::scratch_dir("disk") + "/m.h5", rep);
}

TEST_CASE("blend: channels, area and count interpolate linearly; other grids are refused",
          "[raster]") {
  Representation a, b;
  a.domain = b.domain = "disk";
  a.patch = b.patch = 16;
  a.tensor.shape = b.tensor.shape = {2, 16, 16};
  for (int i = 0; i < 2 * 16 * 16; ++i) {
    a.tensor.data.push_back(static_cast<float>(i % 7));
    b.tensor.data.push_back(static_cast<float>(-2.0 * (i % 5)));
  }
  a.surface_area = 2, b.surface_area = 6;
  a.vertex_count = 1000, b.vertex_count = 3000;
  const Representation r = blend_representations(a, b, 0.25);
  for (size_t i = 0; i < r.tensor.data.size(); ++i)
    CHECK(r.tensor.data[i] == Approx(0.75 * a.tensor.data[i] + 0.25 * b.tensor.data[i]));
  CHECK(r.surface_area == Approx(3));
  CHECK(r.vertex_count == 1500);
  CHECK(blend_representations(a, b, 0).tensor.data == a.tensor.data);
  CHECK(blend_representations(a, b, 1).tensor.data == b.tensor.data);
  b.channels = {"x", "y", "z"};
  CHECK_THROWS_WITH(blend_representations(a, b, 0.5), Catch::Contains("tensors differ"));
  b.channels = a.channels;
  b.domain = "sphere";
  CHECK_THROWS_AS(blend_representations(a, b, 0.5), InvalidInputError);
}

TEST_CASE("rotation resampling: moves a function with the rotation, identity is a no-op",
          "[raster]") {
  const int L = 2, P = 16;
  const IcosphereGrid& g = IcosphereGrid::get(L, P);
  const Eigen::MatrixXd& pts = g.grid_points();
  auto fn = [](const Eigen::Vector3d& p) { return std::sin(2 * p.x()) + p.y() * p.z(); };
  std::vector<float> in(static_cast<size_t>(pts.rows()));
  for (Eigen::Index q = 0; q < pts.rows(); ++q) in[q] = static_cast<float>(fn(pts.row(q)));
  auto apply = [&](const GridResampling& r) {
    std::vector<double> out(static_cast<size_t>(r.points), 0.0);
    for (int64_t s = 0; s < r.points; ++s)
      for (int k = 0; k < 4; ++k) out[s] += r.weight[4 * s + k] * in[r.index[4 * s + k]];
    return out;
  };
  // The identity reads every grid value back: exactly inside a face's own triangle, within
  // the bilinear error where a patch's margin is read from the neighbouring face's patch.
  const std::vector<double> same =
      apply(sphere_rotation_resampling(L, P, Eigen::Matrix3d::Identity()));
  double err0 = 0;
  for (size_t q = 0; q < same.size(); ++q) err0 = std::max(err0, std::abs(same[q] - in[q]));
  CHECK(err0 < 2e-3);
  // A rotation: the value at p is f(Rᵀ p), within the bilinear error of a P = 16 grid.
  std::mt19937_64 gen(3);
  const Eigen::Matrix3d R = random_rotation(gen);
  CHECK((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK(R.determinant() == Approx(1).epsilon(1e-12));
  const GridResampling r = sphere_rotation_resampling(L, P, R);
  const std::vector<double> moved = apply(r);
  double err = 0;
  for (Eigen::Index q = 0; q < pts.rows(); ++q)
    err = std::max(err, std::abs(moved[q] - fn(R.transpose() * pts.row(q).transpose())));
  CHECK(err < 0.02);
  for (int64_t s = 0; s < r.points; ++s)
    CHECK(r.weight[4 * s] + r.weight[4 * s + 1] + r.weight[4 * s + 2] + r.weight[4 * s + 3] ==
          Approx(1).epsilon(1e-6));
  // The disk: a quarter turn moves (x, y) to (−y, x).
  const int n = 32;
  const DiskGrid& d = DiskGrid::get(n);
  std::vector<float> dv(static_cast<size_t>(n * n));
  for (int q = 0; q < n * n; ++q) dv[q] = static_cast<float>(d.disk_points()(q, 0));  // f = x
  const GridResampling quarter = disk_rotation_resampling(n, M_PI / 2);
  double derr = 0;
  for (int q = 0; q < n * n; ++q) {
    double v = 0;
    for (int k = 0; k < 4; ++k) v += quarter.weight[4 * q + k] * dv[quarter.index[4 * q + k]];
    derr = std::max(derr, std::abs(v - d.disk_points()(q, 1)));  // f(R⁻¹ p) = y
  }
  CHECK(derr < 0.05);
}
