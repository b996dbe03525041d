#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "../helpers.h"
#include "core/enum_names.h"
#include "core/errors.h"
#include "io/hdf5.h"
#include "mesh/primitives.h"
#include "raster/icosphere_grid.h"
#include "render/latent_plot.h"
#include "render/plot.h"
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

TEST_CASE("render: captions split at commas, a backslash keeps one; sizes parse", "[render]") {
  using V = std::vector<std::string>;
  CHECK(split_captions("a,b") == V{"a", "b"});
  CHECK(split_captions("a,,b,") == V{"a", "", "b"});
  CHECK(split_captions("") == V{});
  CHECK(split_captions("N(0\\, I) 0,fitted") == V{"N(0, I) 0", "fitted"});
  CHECK(split_captions("a\\b") == V{"a\\b"});
  CHECK(picture_size("640x520", 200) == std::pair<int, int>(640, 520));
  CHECK_THROWS_WITH(picture_size("100x300", 200), Catch::Contains(">= 200x200"));
  CHECK_THROWS_AS(picture_size("400", 1), InvalidInputError);
}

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
    const TensorLayout L(rep, 200);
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

TEST_CASE("render: a triangle sheet puts row i half a picture in", "[render]") {
  std::vector<Image> pics;
  for (int k = 0; k < 6; ++k) {
    Image im;
    im.width = 10;
    im.height = 8;
    im.rgb.assign(3 * 80, static_cast<uint8_t>(20 * k));
    pics.push_back(im);
  }
  const Image t = triangle_sheet(pics);  // rows of 3, 2, 1
  CHECK(t.width == 30);
  CHECK(t.height == 24);
  CHECK(t.pixel(25, 2) == Eigen::Vector3i(40, 40, 40));     // row 0, third
  CHECK(t.pixel(2, 10) == Eigen::Vector3i(255, 255, 255));  // row 1 starts at x = 5
  CHECK(t.pixel(7, 10) == Eigen::Vector3i(60, 60, 60));
  CHECK(t.pixel(12, 20) == Eigen::Vector3i(100, 100, 100));  // the apex at x = 10
  pics.pop_back();
  CHECK_THROWS_AS(triangle_sheet(pics), InvalidInputError);
}

TEST_CASE("render: a scatter plot draws each point where its data put it, one colour per class",
          "[render]") {
  std::vector<PlotSeries> series(3);
  const double pts[3][2][2] = {{{0, 0}, {1, 0.5}}, {{3, 1}, {2, 2}}, {{-1, 3}, {0.5, 2.5}}};
  for (int c = 0; c < 3; ++c) {
    series[c].label = "class " + std::to_string(c);
    series[c].rgb = category_color(c);
    series[c].line = false;
    for (const auto& p : pts[c]) series[c].x.push_back(p[0]), series[c].y.push_back(p[1]);
  }
  PlotOptions o;
  o.title = "scatter";
  PlotFrame frame;
  const Image im = plot(series, o, &frame);
  std::set<std::array<int, 3>> colors;
  for (int c = 0; c < 3; ++c) {
    colors.insert({category_color(c)[0], category_color(c)[1], category_color(c)[2]});
    for (const auto& p : pts[c])
      CHECK(im.pixel(frame.pixel_x(p[0]), frame.pixel_y(p[1])) == category_color(c));
  }
  CHECK(colors.size() == 3);
  // Nothing else inside the axes is drawn in a class colour (the legend is outside them).
  int stray = 0;
  for (int y = frame.top + 2; y < frame.bottom - 2; ++y)
    for (int x = frame.left + 2; x < frame.right - 2; ++x) {
      const Eigen::Vector3i px = im.pixel(x, y);
      bool near = false;
      for (int c = 0; c < 3; ++c)
        for (const auto& p : pts[c])
          near |= std::abs(x - frame.pixel_x(p[0])) <= 4 && std::abs(y - frame.pixel_y(p[1])) <= 4;
      for (int c = 0; c < 3; ++c) stray += !near && px == category_color(c);
    }
  CHECK(stray == 0);
}

TEST_CASE("render --latent: classes from names, PCA points and the silhouette", "[render]") {
  // Three classes of 4 codes in 5 dimensions, spread along the first two axes.
  const std::vector<std::string> names = {"a_0", "a_1", "a_2", "a_3", "b-0", "b-1",
                                          "b-2", "b-3", "c07", "c08", "c09", "c10"};
  Tensor mu{{12, 5}, {}};
  for (int i = 0; i < 12; ++i)
    for (int k = 0; k < 5; ++k)
      mu.data.push_back(static_cast<float>((k == i / 4 ? 10.0 : 0.0) + 0.1 * ((i * 7 + k) % 5)));
  const std::string path = test::scratch_dir("render_latent") + "/latent.h5";
  {
    H5File f = H5File::create(path);
    f.write_tensor("mu", mu, false);
    f.write_strings("names", names);
  }
  CHECK(class_from_name("four-lobed_07") == "four-lobed");
  CHECK(class_from_name("cow") == "cow");
  const LatentPicture pic = render_latent_files({path, path}, {"curvature"}, {}, 640, 520);
  REQUIRE(pic.classes == std::vector<std::string>{"a", "b", "c"});
  REQUIRE(pic.panels.size() == 2);
  CHECK(pic.image.width == 1280);
  const LatentPanel& p = pic.panels[0];
  CHECK(p.title == "curvature");
  CHECK(pic.panels[1].title == path);
  CHECK(p.labels == std::vector<int>{0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2});
  CHECK(p.silhouette > 0.9);
  CHECK(p.silhouette_plane > 0.9);
  CHECK(p.pc_variance[0] + p.pc_variance[1] > 0.9);
  // A class map overrides the names; a name it lacks is an error naming the file.
  std::map<std::string, std::string> map;
  for (size_t i = 0; i < names.size(); ++i) map[names[i]] = i % 2 ? "odd" : "even";
  const LatentPicture mixed = render_latent_files({path}, {}, map, 640, 520);
  CHECK(mixed.classes == std::vector<std::string>{"even", "odd"});
  CHECK(mixed.panels[0].silhouette < 0.1);
  map.erase("c10");
  CHECK_THROWS_WITH(render_latent_files({path}, {}, map, 640, 520),
                    Catch::Contains("latent.h5") && Catch::Contains("c10"));
}
