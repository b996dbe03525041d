#include "render/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <png.h>
#include <Eigen/Geometry>

#include "core/errors.h"
#include "geometry/curvature.h"
#include "render/font.h"

namespace bonnet {

namespace {

using Vec3 = Eigen::Vector3d;

Vec3 lerp(const Vec3& a, const Vec3& b, double t) {
  return a + (b - a) * t;
}

void put(Image& im, int x, int y, const Vec3& c) {
  if (x < 0 || y < 0 || x >= im.width || y >= im.height) return;
  uint8_t* p = &im.rgb[3 * (static_cast<size_t>(y) * im.width + x)];
  for (int k = 0; k < 3; ++k) p[k] = static_cast<uint8_t>(std::clamp(std::lround(c[k]), 0L, 255L));
}

std::string label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

}  // namespace

Eigen::Vector3d diverging_color(double t) {
  t = std::clamp(t, -1.0, 1.0);
  const Vec3 blue(59, 76, 192), white(236, 236, 236), red(180, 4, 38);
  return t < 0 ? lerp(white, blue, -t) : lerp(white, red, t);
}

Eigen::Vector3d sequential_color(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const Vec3 a(68, 1, 84), b(33, 145, 140), c(253, 231, 37);
  return t < 0.5 ? lerp(a, b, 2 * t) : lerp(b, c, 2 * t - 1);
}

void put_pixel(Image& im, int x, int y, const Eigen::Vector3d& rgb) {
  put(im, x, y, rgb);
}

void draw_color_bar(Image& im, int x, int y, int w, int h, double bottom, double top,
                    bool diverging_map, const std::string& title, int ts) {
  for (int r = 0; r <= h; ++r) {
    const double t = 1 - static_cast<double>(r) / h;  // 1 at the top
    const Vec3 c = diverging_map ? diverging_color(2 * t - 1) : sequential_color(t);
    for (int k = x; k < x + w; ++k) put(im, k, y + r, c);
  }
  const Eigen::Vector3i black(0, 0, 0);
  draw_text(im, x + w + 4, y - 3 * ts, label(top), ts, black);
  draw_text(im, x + w + 4, y + h / 2 - 3 * ts, label(0.5 * (top + bottom)), ts, black);
  draw_text(im, x + w + 4, y + h - 3 * ts, label(bottom), ts, black);
  draw_text(im, x, y - 14 * ts, title, ts, black);
}

Eigen::Vector3i Image::pixel(int x, int y) const {
  const uint8_t* p = &rgb[3 * (static_cast<size_t>(y) * width + x)];
  return {p[0], p[1], p[2]};
}

Eigen::VectorXd face_colors(const Mesh& mesh, ColorBy color) {
  if (color == ColorBy::kH) return mean_curvature_half_density(mesh);
  if (color == ColorBy::kNone) return {};
  const Eigen::VectorXd d = log_vertex_density(mesh);
  Eigen::VectorXd v(mesh.n_faces());
  for (auto f : mesh.faces()) {
    double s = 0;
    for (auto w : mesh.fv_range(f)) s += d[w.idx()];
    v[f.idx()] = s / 3;
  }
  return v;
}

double automatic_range(const Eigen::VectorXd& values, ColorBy color) {
  if (values.size() == 0) return 1;
  std::vector<double> x(values.data(), values.data() + values.size());
  if (color == ColorBy::kH)
    for (double& y : x) y = std::abs(y);
  std::sort(x.begin(), x.end());
  const double r = x[static_cast<size_t>(0.98 * (x.size() - 1))];
  return r > 0 ? r : 1;
}

Image render_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXd& values,
                  const RenderOptions& o) {
  if (o.width < 16 || o.height < 16 || o.width > 16384 || o.height > 16384)
    throw InvalidInputError("render: image size must be between 16 and 16384 pixels");
  Image im;
  im.width = o.width;
  im.height = o.height;
  im.rgb.assign(3 * static_cast<size_t>(o.width) * o.height, 255);
  const bool colored = o.color != ColorBy::kNone && values.size() == F.rows();
  int bar = colored && o.color_bar ? std::max(70, o.width / 7) : 0;
  int text = o.caption.empty() ? 0 : std::max(16, o.height / 25);
  if (2 * bar > o.width) bar = 0;  // too small a picture for a colour bar or a caption
  if (2 * text > o.height) text = 0;
  const int W = o.width - bar, H = o.height - text;

  const double az = o.azimuth_deg * M_PI / 180, el = o.elevation_deg * M_PI / 180;
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(el, Vec3::UnitX()) * Eigen::AngleAxisd(-az, Vec3::UnitY()))
          .toRotationMatrix();
  const Vec3 lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
  const Vec3 centre = 0.5 * (lo + hi);
  double radius = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    radius = std::max(radius, (V.row(i).transpose() - centre).norm());
  if (!(radius > 0)) radius = 1;
  const double scale = 0.92 * 0.5 * std::min(W, H) / radius;
  Eigen::MatrixXd P(V.rows(), 3);  // screen x, y (down), depth (toward the viewer)
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const Vec3 q = R * (V.row(i).transpose() - centre);
    P.row(i) << 0.5 * W + scale * q.x(), 0.5 * H - scale * q.y(), q.z();
  }
  const double range = colored ? (o.range > 0 ? o.range : automatic_range(values, o.color)) : 1;
  double vmin = 0, vmax = 1;
  if (colored && o.color == ColorBy::kDensity) {
    std::vector<double> x(values.data(), values.data() + values.size());
    std::sort(x.begin(), x.end());
    vmin = x[static_cast<size_t>(0.02 * (x.size() - 1))];
    vmax = x[static_cast<size_t>(0.98 * (x.size() - 1))];
    if (!(vmax > vmin)) vmax = vmin + 1;
  }
  const Vec3 light = Vec3(0.3, 0.5, 1.0).normalized();
  std::vector<double> depth(static_cast<size_t>(W) * H, -std::numeric_limits<double>::infinity());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Vec3 a = P.row(F(f, 0)), b = P.row(F(f, 1)), c = P.row(F(f, 2));
    const Vec3 n = (R * (V.row(F(f, 1)) - V.row(F(f, 0))).transpose())
                       .cross(R * (V.row(F(f, 2)) - V.row(F(f, 0))).transpose());
    if (!(n.norm() > 0)) continue;
    const double shade = 0.3 + 0.7 * std::abs(n.normalized().dot(light));
    Vec3 base(200, 200, 200);
    if (colored) {
      const double v = values[f];
      base = o.color == ColorBy::kH ? diverging_color(v / range)
                                    : sequential_color((v - vmin) / (vmax - vmin));
    }
    const Vec3 col = base * shade;
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (area == 0) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(W - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(H - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) / area;
        const double w1 = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) / area;
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double z = w0 * a.z() + w1 * b.z() + w2 * c.z();
        double& d = depth[static_cast<size_t>(y) * W + x];
        if (z <= d) continue;
        d = z;
        put(im, x, y, col);
      }
  }
  if (bar > 0) {
    const double top = o.color == ColorBy::kH ? range : vmax;
    const double bottom = o.color == ColorBy::kH ? -range : vmin;
    draw_color_bar(im, W + bar / 6, H / 5, std::max(8, bar / 5), H - 2 * (H / 5), bottom, top,
                   o.color == ColorBy::kH, o.color == ColorBy::kH ? "H" : "LOG D",
                   std::max(1, o.height / 400));
  }
  if (text > 0)
    draw_text(im, 8, H + (text - 7 * (text / 10)) / 2, o.caption, std::max(1, text / 10),
              {0, 0, 0});
  return im;
}

void draw_text(Image& im, int x, int y, const std::string& s, int scale,
               const Eigen::Vector3i& rgb) {
  const Vec3 c = rgb.cast<double>();
  for (size_t i = 0; i < s.size(); ++i) {
    const uint8_t* rows = glyph_rows(s[i]);
    const int gx = x + static_cast<int>(i) * 6 * scale;
    for (int r = 0; r < 7; ++r)
      for (int b = 0; b < 5; ++b)
        if (rows[r] >> (4 - b) & 1)
          for (int dy = 0; dy < scale; ++dy)
            for (int dx = 0; dx < scale; ++dx) put(im, gx + b * scale + dx, y + r * scale + dy, c);
  }
}

Image contact_sheet(const std::vector<Image>& images, int columns) {
  if (images.empty()) throw InvalidInputError("render: no pictures to tile");
  columns = std::max(1, std::min(columns, static_cast<int>(images.size())));
  const int rows = (static_cast<int>(images.size()) + columns - 1) / columns;
  const int w = images[0].width, h = images[0].height;
  Image sheet;
  sheet.width = w * columns;
  sheet.height = h * rows;
  sheet.rgb.assign(3 * static_cast<size_t>(sheet.width) * sheet.height, 255);
  for (size_t k = 0; k < images.size(); ++k) {
    const Image& im = images[k];
    if (im.width != w || im.height != h) throw InvalidInputError("render: pictures differ in size");
    const int ox = static_cast<int>(k % columns) * w, oy = static_cast<int>(k / columns) * h;
    for (int y = 0; y < h; ++y)
      std::copy_n(&im.rgb[3 * static_cast<size_t>(y) * w], 3 * w,
                  &sheet.rgb[3 * (static_cast<size_t>(oy + y) * sheet.width + ox)]);
  }
  return sheet;
}

Image triangle_sheet(const std::vector<Image>& images) {
  const int n = static_cast<int>(images.size());
  int k = 0;
  while ((k + 1) * (k + 2) / 2 < n) ++k;
  if ((k + 1) * (k + 2) / 2 != n)
    throw InvalidInputError("render: a triangle sheet needs 1, 3, 6, 10, ... pictures, got " +
                            std::to_string(n));
  const int w = images[0].width, h = images[0].height;
  Image sheet;
  sheet.width = w * (k + 1);
  sheet.height = h * (k + 1);
  sheet.rgb.assign(3 * static_cast<size_t>(sheet.width) * sheet.height, 255);
  int at = 0;
  for (int row = 0; row <= k; ++row)
    for (int col = 0; col <= k - row; ++col, ++at) {
      const Image& im = images[static_cast<size_t>(at)];
      if (im.width != w || im.height != h)
        throw InvalidInputError("render: pictures differ in size");
      const int ox = col * w + row * w / 2, oy = row * h;  // each row half a picture in
      for (int y = 0; y < h; ++y)
        std::copy_n(&im.rgb[3 * static_cast<size_t>(y) * w], 3 * w,
                    &sheet.rgb[3 * (static_cast<size_t>(oy + y) * sheet.width + ox)]);
    }
  return sheet;
}

void write_png(const std::string& path, const Image& im) {
  FILE* fp = std::fopen(path.c_str(), "wb");
  if (!fp) throw IOError(file_message(path, "cannot open for writing"));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    throw IOError(file_message(path, "cannot write PNG (disk full or file size limit?)"));
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, im.width, im.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < im.height; ++y)
    png_write_row(png, const_cast<png_bytep>(&im.rgb[3 * static_cast<size_t>(y) * im.width]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(fp) != 0)
    throw IOError(file_message(path, "cannot write (disk full or file size limit?)"));
}

}  // namespace bonnet
