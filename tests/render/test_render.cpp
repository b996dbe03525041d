#include <catch2/catch.hpp>

#include <cmath>

#include "../helpers.h"
#include "core/enum_names.h"
#include "core/errors.h"
#include "mesh/primitives.h"
#include "render/render.h"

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
