#include "render/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/errors.h"

namespace bonnet {

namespace {

void set_pixel(Image& im, int x, int y, const Eigen::Vector3i& c) {
  if (x < 0 || y < 0 || x >= im.width || y >= im.height) return;
  uint8_t* p = &im.rgb[3 * (static_cast<size_t>(y) * im.width + x)];
  for (int k = 0; k < 3; ++k) p[k] = static_cast<uint8_t>(c[k]);
}

// A 2-pixel wide line (Bresenham on both offsets).
void draw_line(Image& im, int x0, int y0, int x1, int y1, const Eigen::Vector3i& c) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    set_pixel(im, x0, y0, c);
    set_pixel(im, x0 + 1, y0, c);
    set_pixel(im, x0, y0 + 1, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

void draw_marker(Image& im, int x, int y, const Eigen::Vector3i& c) {
  for (int dy = -3; dy <= 3; ++dy)
    for (int dx = -3; dx <= 3; ++dx)
      if (dx * dx + dy * dy <= 10) set_pixel(im, x + dx, y + dy, c);
}

// "Nice" tick spacing (1, 2 or 5 × 10^k) for about `n` ticks over [lo, hi].
double tick_step(double lo, double hi, int n) {
  const double raw = (hi - lo) / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

std::string tick_label(double v) {
  char b[32];
  if (v != 0 && (std::abs(v) >= 1e4 || std::abs(v) < 1e-2))
    std::snprintf(b, sizeof(b), "%.0e", v);
  else
    std::snprintf(b, sizeof(b), "%.3g", v);
  return b;
}

}  // namespace

int PlotFrame::pixel_x(double x) const {
  return left + static_cast<int>((x - x0) / (x1 - x0) * (right - left));
}

int PlotFrame::pixel_y(double y) const {
  return bottom - static_cast<int>((y - y0) / (y1 - y0) * (bottom - top));
}

Eigen::Vector3i category_color(int k) {
  static const int tab10[10][3] = {
      {31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
      {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
  const int* c = tab10[((k % 10) + 10) % 10];
  return {c[0], c[1], c[2]};
}

Image plot(const std::vector<PlotSeries>& series, const PlotOptions& o, PlotFrame* frame_out) {
  auto ty = [&](double y) { return o.log_y ? std::log10(y) : y; };
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (o.log_y && !(s.y[i] > 0))) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, ty(s.y[i]));
      y1 = std::max(y1, ty(s.y[i]));
    }
  if (!(x0 <= x1)) throw InvalidInputError("plot: no finite point to draw");
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  const double px = 0.05 * (x1 - x0), py = 0.05 * (y1 - y0);
  x0 -= px, x1 += px, y0 -= py, y1 += py;

  Image im;
  im.width = o.width;
  im.height = o.height;
  im.rgb.assign(3 * static_cast<size_t>(im.width) * im.height, 255);
  const Eigen::Vector3i black(0, 0, 0), grey(220, 220, 220);
  // A scatter plot keeps its legend right of the axes, where it hides no point.
  size_t widest = 0;
  bool scatter = !series.empty();
  for (const auto& s : series) widest = std::max(widest, s.label.size()), scatter &= !s.line;
  const int legend_width = static_cast<int>(widest) * 6 + 40;
  const int left = 90, top = 50, bottom = o.height - 60;
  const int right = o.width - 20 - (scatter ? legend_width : 0);
  PlotFrame frame{x0, x1, y0, y1, left, right, top, bottom};
  if (frame_out) *frame_out = frame;
  auto sx = [&](double x) { return frame.pixel_x(x); };
  auto sy = [&](double y) { return frame.pixel_y(y); };

  // Grid, ticks and labels.
  const double xs = tick_step(x0, x1, 8);
  for (double x = std::ceil(x0 / xs) * xs; x <= x1; x += xs) {
    const int X = sx(x);
    for (int Y = top; Y <= bottom; ++Y) set_pixel(im, X, Y, grey);
    for (int Y = bottom; Y < bottom + 6; ++Y) set_pixel(im, X, Y, black);
    const std::string l = tick_label(std::abs(x) < 1e-12 * xs ? 0.0 : x);
    draw_text(im, X - static_cast<int>(l.size()) * 6 / 2, bottom + 10, l, 1, black);
  }
  // Log axis: ticks at 1, 2, 5 × 10^k when the data span less than two decades.
  std::vector<double> yticks;  // in axis units (log10 on a log axis)
  if (o.log_y && y1 - y0 < 2) {
    for (int k = static_cast<int>(std::floor(y0)); k <= static_cast<int>(std::ceil(y1)); ++k)
      for (double m : {1.0, 2.0, 5.0}) {
        const double t = k + std::log10(m);
        if (t >= y0 && t <= y1) yticks.push_back(t);
      }
  } else {
    const double ys =
        o.log_y ? std::max(1.0, std::round(tick_step(y0, y1, 6))) : tick_step(y0, y1, 6);
    for (double y = std::ceil(y0 / ys) * ys; y <= y1; y += ys)
      yticks.push_back(std::abs(y) < 1e-12 * ys ? 0.0 : y);
  }
  for (double y : yticks) {
    const int Y = sy(y);
    for (int X = left; X <= right; ++X) set_pixel(im, X, Y, grey);
    for (int X = left - 6; X < left; ++X) set_pixel(im, X, Y, black);
    const std::string l = tick_label(o.log_y ? std::pow(10.0, y) : y);
    draw_text(im, left - 10 - static_cast<int>(l.size()) * 6, Y - 3, l, 1, black);
  }
  for (int X = left; X <= right; ++X) set_pixel(im, X, bottom, black), set_pixel(im, X, top, black);
  for (int Y = top; Y <= bottom; ++Y) set_pixel(im, left, Y, black), set_pixel(im, right, Y, black);

  // Data.
  for (const auto& s : series) {
    int px_prev = 0, py_prev = 0;
    bool have_prev = false;
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (o.log_y && !(s.y[i] > 0))) {
        have_prev = false;
        continue;
      }
      const int X = sx(s.x[i]), Y = sy(ty(s.y[i]));
      if (s.line && have_prev) draw_line(im, px_prev, py_prev, X, Y, s.rgb);
      if (!s.line || s.x.size() < 40) draw_marker(im, X, Y, s.rgb);
      px_prev = X, py_prev = Y, have_prev = true;
    }
  }

  // Title and axis labels.
  draw_text(im, (o.width - static_cast<int>(o.title.size()) * 12) / 2, 15, o.title, 2, black);
  draw_text(im, (left + right - static_cast<int>(o.x_label.size()) * 6) / 2, bottom + 30, o.x_label,
            1, black);
  draw_text(im, 8, top - 16, o.y_label, 1, black);
  // The legend: inside the axes on a white box (lines), or right of them (scatter).
  const int legend_right = scatter ? o.width - 8 : right - 4;
  if (!series.empty()) {
    const int bx0 = legend_right - legend_width + 4, bx1 = legend_right;
    const int by0 = top + 4, by1 = top + 12 + 14 * static_cast<int>(series.size());
    for (int Y = by0; Y <= by1; ++Y)
      for (int X = bx0; X <= bx1; ++X)
        set_pixel(
            im, X, Y,
            Y == by0 || Y == by1 || X == bx0 || X == bx1 ? grey : Eigen::Vector3i(255, 255, 255));
  }
  int ly = top + 10;
  for (const auto& s : series) {
    const int lx = legend_right - legend_width + 10;
    for (int k = 0; k < 16; ++k)
      set_pixel(im, lx + k, ly + 3, s.rgb), set_pixel(im, lx + k, ly + 4, s.rgb);
    draw_marker(im, lx + 8, ly + 3, s.rgb);
    draw_text(im, lx + 22, ly, s.label, 1, black);
    ly += 14;
  }
  return im;
}

}  // namespace bonnet
