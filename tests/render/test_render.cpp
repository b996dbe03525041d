#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "../helpers.h"
#include "core/enum_names.h"
#include "core/errors.h"
#include "mesh/primitives.h"
#include "raster/icosphere_grid.h"
#include "render/render.h"
#include "render/tensor_image.h"

using namespace bonnet;

namespace {
bool is_white(const Eigen::Vector3i& p) {
  return p == Eigen::Vector3i(255, 255, 255);
}
}  // namespace

TEST_CASE("render: a sphere's silhouette is the fitted disk, shaded, no colour bar", "[render]") {
  const Mesh s = icosphere(4);
  RenderOptions o;
  o.width = o.height = 200;
  o.color = ColorBy::kNone;
  const Image im = render_mesh(vertex_matrix(s), face_matrix(s), {}, o);
  int inside = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) inside += is_white(im.pixel(x, y)) ? 0 : 1;
  // The sphere is scaled to a radius of 0.92 · 100 pixels.
  const double expected = M_PI * 92.0 * 92.0;
  CHECK(inside == Approx(expected).epsilon(0.03));
  // Lambert shading: the lit side is brighter than the rim.
  CHECK(im.pixel(100, 100)[0] > im.pixel(100, 12)[0]);
}

TEST_CASE("render: h colours: a convex ellipsoid is red only, with a colour bar", "[render]") {
  Mesh m = icosphere(4);
  for (auto v : m.vertices()) {
    const auto p = m.point(v);
    m.set_point(v, {1.5 * p[0], p[1], 0.8 * p[2]});
  }
  RenderOptions o;
  o.width = o.height = 300;
  const Eigen::VectorXd h = face_colors(m, ColorBy::kH);
  CHECK(h.minCoeff() > 0);
  const Image im = render_mesh(vertex_matrix(m), face_matrix(m), h, o);
  int reddish = 0, bluish = 0;
  const int plot = o.width - std::max(70, o.width / 7);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < plot; ++x) {
      const Eigen::Vector3i p = im.pixel(x, y);
      if (is_white(p)) continue;
      reddish += p[0] > p[2] + 8 ? 1 : 0;
      bluish += p[2] > p[0] + 8 ? 1 : 0;
    }
  CHECK(reddish > 1000);
  CHECK(bluish == 0);
  // The colour bar column holds both ends of the diverging map.
  bool red = false, blue = false;
  for (int y = 0; y < im.height; ++y)
    for (int x = plot; x < im.width; ++x) {
      const Eigen::Vector3i p = im.pixel(x, y);
      red = red || (p[0] > 150 && p[2] < 80);
      blue = blue || (p[2] > 150 && p[0] < 100);
    }
  CHECK(red);
  CHECK(blue);
}

TEST_CASE("render: contact sheet tiles pictures; bad sizes are rejected", "[render]") {
  const Mesh s = icosphere(2);
  RenderOptions o;
  o.width = 64;
  o.height = 48;
  o.caption = "a, b";
  const Image a = render_mesh(vertex_matrix(s), face_matrix(s), face_colors(s, ColorBy::kH), o);
  const Image sheet = contact_sheet({a, a, a}, 2);
  CHECK(sheet.width == 128);
  CHECK(sheet.height == 96);
  CHECK(sheet.pixel(70, 10) == a.pixel(6, 10));
  o.width = 4;
  CHECK_THROWS_AS(render_mesh(vertex_matrix(s), face_matrix(s), {}, o), InvalidInputError);
  CHECK_THROWS_AS(parse_enum<ColorBy>("rainbow", "--color"), InvalidInputError);
}

namespace {

// A representation whose channels are analytic fields of the grid point: sphere h = z and
// log density = x; disk h = y and log density = x (square coordinates).
Representation analytic(const std::string& domain) {
  Representation rep;
  rep.domain = domain;
  if (domain == "sphere") {
    const IcosphereGrid& g = IcosphereGrid::get(2, 16);
    rep.level = 2;
    rep.patch = 16;
    rep.half_width = g.half_width();
    const int F = g.n_faces(), P = 16;
    rep.tensor.shape = {F, 2, P, P};
    rep.tensor.data.resize(static_cast<size_t>(F) * 2 * P * P);
    for (int f = 0; f < F; ++f)
      for (int i = 0; i < P; ++i)
        for (int j = 0; j < P; ++j) {
          const Eigen::Vector3d p = g.grid_points().row((f * P + i) * P + j);
          rep.tensor.data[((f * 2 + 0) * P + i) * P + j] = static_cast<float>(p.z());
          rep.tensor.data[((f * 2 + 1) * P + i) * P + j] = static_cast<float>(p.x());
        }
  } else {
    const int n = 64;
    rep.patch = n;
    rep.tensor.shape = {2, n, n};
    rep.tensor.data.resize(2 * n * n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        rep.tensor.data[(0 * n + i) * n + j] = static_cast<float>(-1 + 2.0 * i / (n - 1));
        rep.tensor.data[(1 * n + i) * n + j] = static_cast<float>(-1 + 2.0 * j / (n - 1));
      }
  }
  return rep;
}

// The panel pixel of channel c that maximizes score(rgb), as the point it shows.
template <class Score>
Eigen::Vector2d extreme_point(const Image& im, const TensorLayout& L, int c, Score score) {
  double best = -INFINITY;
  Eigen::Vector2d at(NAN, NAN);
  for (int y = 0; y < L.height; ++y)
    for (int x = 0; x < L.width; ++x) {
      const Eigen::Vector3i p = im.pixel(L.panel_x(c) + x, L.top + y);
      if (p == Eigen::Vector3i(255, 255, 255)) continue;
      const double s = score(p.cast<double>());
      if (s > best) {
        best = s;
        at = L.panel_point(x, y);
      }
    }
  return at;
}

}  // namespace

TEST_CASE("render: the icosahedron net covers each face once, viewed from outside", "[render]") {
  const IcosahedronNet& net = IcosahedronNet::get();
  std::set<std::set<int>> faces;
  for (const auto& v : net.vertices) faces.insert({v[0], v[1], v[2]});
  CHECK(faces.size() == 20);
  // Corners go to their vertices; an apex of the top row is vertex 0 (north).
  const Eigen::MatrixXd& V = IcosphereGrid::get(0, 2).vertices();
  for (int f = 0; f < 20; ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d q =
          net.corners[f][k] * 0.999999 +
          0.000001 / 3 * (net.corners[f][0] + net.corners[f][1] + net.corners[f][2]);
      Eigen::Vector3d p;
      REQUIRE(net.sphere_point(q, p));
      CHECK((p - V.row(net.vertices[f][k]).transpose()).norm() < 1e-4);
    }
  Eigen::Vector3d p;
  CHECK_FALSE(net.sphere_point({0.05, 1.7}, p));  // between two top triangles
}

TEST_CASE("render --tensor: an analytic field shows its known extremes", "[render]") {
  for (const std::string domain : {"sphere", "disk"}) {
    INFO(domain);
    const Representation rep = analytic(domain);
    double hr = 0;
    const Image im = render_tensor(rep, "analytic", 200, 0, &hr);
    const TensorLayout L(domain, 200);
    CHECK(im.width == 2 * (L.width + L.bar) + 8);
    CHECK(hr == Approx(0.98).margin(0.03));  // 98th percentile of |z| (or |y|)
    // Channel h (diverging): reddest pixel at h = +1, bluest at −1.
    const Eigen::Vector2d red = extreme_point(im, L, 0, [](auto c) { return c[0] - c[2]; });
    const Eigen::Vector2d blue = extreme_point(im, L, 0, [](auto c) { return c[2] - c[0]; });
    // Channel log density (sequential, dark to yellow): brightest at x = +1, darkest at −1.
    const Eigen::Vector2d hi = extreme_point(im, L, 1, [](auto c) { return c[0] + c[1]; });
    const Eigen::Vector2d lo = extreme_point(im, L, 1, [](auto c) { return -c[0] - c[1]; });
    if (domain == "sphere") {
      Eigen::Vector3d p;
      REQUIRE(IcosahedronNet::get().sphere_point(red, p));
      CHECK(p.z() > 0.95);
      REQUIRE(IcosahedronNet::get().sphere_point(blue, p));
      CHECK(p.z() < -0.95);
      REQUIRE(IcosahedronNet::get().sphere_point(hi, p));
      CHECK(p.x() > 0.95);
      REQUIRE(IcosahedronNet::get().sphere_point(lo, p));
      CHECK(p.x() < -0.95);
    } else {
      CHECK(red.y() > 0.95);
      CHECK(blue.y() < -0.95);
      CHECK(hi.x() > 0.95);
      CHECK(lo.x() < -0.95);
    }
  }
}
