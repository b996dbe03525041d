#include "render/tensor_image.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "raster/icosphere_grid.h"

namespace bonnet {

namespace {

const double kH = std::sqrt(3.0) / 2;  // net triangle height

// Barycentric coordinates of q in triangle c (sign-exact enough for a picture).
Eigen::Vector3d barycentric(const std::array<Eigen::Vector2d, 3>& c, const Eigen::Vector2d& q) {
  const Eigen::Vector2d a = c[1] - c[0], b = c[2] - c[0], r = q - c[0];
  const double det = a.x() * b.y() - a.y() * b.x();
  const double l1 = (r.x() * b.y() - r.y() * b.x()) / det;
  const double l2 = (a.x() * r.y() - a.y() * r.x()) / det;
  return {1 - l1 - l2, l1, l2};
}

IcosahedronNet build_net() {
  const IcosphereGrid& g = IcosphereGrid::get(0, 2);
  const Eigen::MatrixXi& F = g.faces(0);
  const Eigen::MatrixXd& V = g.vertices();
  // North = vertex 0; its ring in counter-clockwise order from the faces (0, a, b).
  const int north = 0;
  int next[12];
  std::fill(std::begin(next), std::end(next), 0);
  auto face_with = [&](int a, int b, int exclude) {  // the third vertex of the face a → b
    for (int f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k)
        if (F(f, k) == a && F(f, (k + 1) % 3) == b && F(f, (k + 2) % 3) != exclude)
          return F(f, (k + 2) % 3);
    return -1;
  };
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) == north) next[F(f, (k + 1) % 3)] = F(f, (k + 2) % 3);
  int upper[5] = {}, lower[5] = {};
  for (int k = 0; k < 3; ++k)  // face 0 or any face at the north vertex
    for (int f = F.rows() - 1; f >= 0; --f)
      if (F(f, k) == north) upper[0] = F(f, (k + 1) % 3);
  for (int k = 1; k < 5; ++k) upper[k] = next[upper[k - 1]];
  // Band: the face across edge u_k → u_{k+1} from the north cap has edge u_{k+1} → u_k.
  for (int k = 0; k < 5; ++k) lower[k] = face_with(upper[(k + 1) % 5], upper[k], north);
  int south = -1;
  for (int v = 0; v < 12; ++v) {
    bool used = v == north;
    for (int k = 0; k < 5; ++k) used = used || v == upper[k] || v == lower[k];
    if (!used) south = v;
  }
  if (south < 0 || (V.row(north) + V.row(south)).norm() > 1e-9)
    throw SolverError("render: icosahedron net construction failed");
  IcosahedronNet net;
  int t = 0;
  auto add = [&](Eigen::Vector2d a, int va, Eigen::Vector2d b, int vb, Eigen::Vector2d c, int vc) {
    net.corners[t] = {a, b, c};
    net.vertices[t] = {va, vb, vc};
    ++t;
  };
  for (int k = 0; k < 5; ++k) {
    const int k1 = (k + 1) % 5;
    const Eigen::Vector2d u0(k, kH), u1(k + 1, kH), l0(k + 0.5, 0), l1(k + 1.5, 0);
    add({k + 0.5, 2 * kH}, north, u0, upper[k], u1, upper[k1]);  // north cap
    add(u0, upper[k], l0, lower[k], u1, upper[k1]);              // band, pointing down
    add(u1, upper[k1], l0, lower[k], l1, lower[k1]);             // band, pointing up
    add(l0, lower[k], {k + 1, -kH}, south, l1, lower[k1]);       // south cap
  }
  // Every net triangle must be a face of the icosahedron with the same orientation.
  for (int f = 0; f < 20; ++f) {
    const auto& v = net.vertices[f];
    if (v[0] < 0 || v[1] < 0 || v[2] < 0)
      throw SolverError("render: icosahedron net construction failed");
    const Eigen::Vector3d a = V.row(v[0]), b = V.row(v[1]), c = V.row(v[2]);
    if (!((b - a).cross(c - a).dot(a) > 0))
      throw SolverError("render: icosahedron net construction failed");
  }
  return net;
}

// Channel c of tensor element i: sphere [F, C, P, P], disk [C, n, n].
int channel_of(const Representation& rep, size_t i) {
  const size_t C = rep.channels.size();
  const size_t block =
      is_sphere(rep) ? static_cast<size_t>(rep.patch) * rep.patch : rep.tensor.data.size() / C;
  return static_cast<int>((i / block) % C);
}

// The 98th percentile of |h| over the tensor's values (1 without an h channel).
double h_percentile(const Representation& rep) {
  const auto it = std::find(rep.channels.begin(), rep.channels.end(), "h");
  if (it == rep.channels.end()) return 1;
  const int h = static_cast<int>(it - rep.channels.begin());
  std::vector<double> a;
  for (size_t i = 0; i < rep.tensor.data.size(); ++i)
    if (channel_of(rep, i) == h) a.push_back(std::abs(rep.tensor.data[i]));
  if (a.empty()) return 1;
  const size_t k = static_cast<size_t>(0.98 * (a.size() - 1));
  std::nth_element(a.begin(), a.begin() + k, a.end());
  return a[k] > 0 ? a[k] : 1;
}

}  // namespace

const IcosahedronNet& IcosahedronNet::get() {
  static const IcosahedronNet net = build_net();
  return net;
}

bool IcosahedronNet::sphere_point(const Eigen::Vector2d& q, Eigen::Vector3d& p) const {
  const Eigen::MatrixXd& V = IcosphereGrid::get(0, 2).vertices();
  for (int f = 0; f < 20; ++f) {
    const Eigen::Vector3d b = barycentric(corners[f], q);
    if (b.minCoeff() < -1e-12) continue;
    p = (b[0] * V.row(vertices[f][0]) + b[1] * V.row(vertices[f][1]) + b[2] * V.row(vertices[f][2]))
            .transpose()
            .normalized();
    return true;
  }
  return false;
}

TensorLayout::TensorLayout(const Representation& rep, int panel_height)
    : sphere(is_sphere(rep)), height(panel_height) {
  width = sphere ? static_cast<int>(std::lround(panel_height * 5.5 / (3 * kH))) : panel_height;
  text_scale = std::max(1, panel_height / 160);
  top = 20 * text_scale;
  bar = 60 + 30 * text_scale;
}

Eigen::Vector2d TensorLayout::panel_point(int x, int y) const {
  const double u = (x + 0.5) / width, v = (y + 0.5) / height;
  if (sphere) return {5.5 * u, 2 * kH - 3 * kH * v};
  return {2 * u - 1, 1 - 2 * v};
}

Image render_tensor(const Representation& rep, const std::string& caption, int panel_height,
                    double range, double* h_range) {
  if (panel_height < 40) throw InvalidInputError("render: --tensor-height must be >= 40");
  const TensorLayout L(rep, panel_height);
  const int pw = L.width, ph = L.height;
  // Pixel centres of the panel -> sampling points; -1 marks background.
  std::vector<int> index(static_cast<size_t>(pw) * ph, -1);
  Eigen::MatrixXd values;
  if (L.sphere) {
    const IcosahedronNet& net = IcosahedronNet::get();
    std::vector<Eigen::Vector3d> pts;
    for (int y = 0; y < ph; ++y)
      for (int x = 0; x < pw; ++x) {
        Eigen::Vector3d p;
        if (!net.sphere_point(L.panel_point(x, y), p)) continue;
        index[static_cast<size_t>(y) * pw + x] = static_cast<int>(pts.size());
        pts.push_back(p);
      }
    Eigen::MatrixXd P(pts.size(), 3);
    for (size_t i = 0; i < pts.size(); ++i) P.row(i) = pts[i].transpose();
    values = lookup_sphere(rep, P);
  } else {
    // The stored grid as is: the nearest grid point of each pixel.
    const int n = rep.patch, C = static_cast<int>(rep.tensor.shape[0]);
    values.resize(static_cast<Eigen::Index>(pw) * ph, C);
    for (int y = 0; y < ph; ++y)
      for (int x = 0; x < pw; ++x) {
        const Eigen::Vector2d q = L.panel_point(x, y);
        const int j =
            std::clamp(static_cast<int>(std::lround((q.x() + 1) / 2 * (n - 1))), 0, n - 1);
        const int i =
            std::clamp(static_cast<int>(std::lround((q.y() + 1) / 2 * (n - 1))), 0, n - 1);
        const int k = y * pw + x;
        index[k] = k;
        for (int c = 0; c < C; ++c)
          values(k, c) = rep.tensor.data[(static_cast<size_t>(c) * n + i) * n + j];
      }
  }
  const int C = static_cast<int>(values.cols());
  const int ts = L.text_scale, bar = L.bar, top = L.top;
  Image im;
  im.width = C * (pw + bar) + 8;
  im.height = top + ph + 14 * ts;
  im.rgb.assign(3 * static_cast<size_t>(im.width) * im.height, 255);
  if (h_range) *h_range = 0;
  const auto stored = channel_ranges(rep);
  for (int c = 0; c < C; ++c) {
    const std::string name = c < static_cast<int>(rep.channels.size()) ? rep.channels[c] : "?";
    const Eigen::VectorXd v = values.col(c);
    const bool diverging = name == "h";
    // Sequential channels span the tensor's own range (not the pixels'), so the bar's ends are
    // the stored extremes.
    auto [lo, hi] =
        c < static_cast<int>(stored.size()) ? stored[c] : std::pair<double, double>(0, 1);
    if (diverging) {
      hi = range > 0 ? range : h_percentile(rep);
      lo = -hi;
      if (h_range) *h_range = hi;
    }
    if (!(hi > lo)) hi = lo + 1;
    const int ox = L.panel_x(c);
    for (int y = 0; y < ph; ++y)
      for (int x = 0; x < pw; ++x) {
        const int k = index[static_cast<size_t>(y) * pw + x];
        if (k < 0) continue;
        const double t = (v[k] - lo) / (hi - lo);
        put_pixel(im, ox + x, top + y,
                  diverging ? diverging_color(2 * t - 1) : sequential_color(t));
      }
    draw_color_bar(im, ox + pw + 10, top + ph / 6, std::max(8, bar / 6), ph - ph / 3, lo, hi,
                   diverging, name == "log_density" ? "LOG D" : name, ts);
  }
  draw_text(im, 6, 4 * ts, caption, ts, {0, 0, 0});
  return im;
}

TensorPicture render_tensor_file(const TensorPictureOptions& o, double range) {
  const RepresentationStack stack = read_representation_stack(o.path);
  const int64_t n = stack.count();
  if (o.index < -1 || o.index >= n)
    throw InvalidInputError(o.path + ": index " + std::to_string(o.index) + " outside its " +
                            std::to_string(n) + " items");
  std::vector<int64_t> items;
  if (o.index >= 0) {
    items.push_back(o.index);
  } else {
    if (n > 16)
      throw InvalidInputError(o.path + ": " + std::to_string(n) +
                              " items; draw at most 16 at once (--index k)");
    for (int64_t k = 0; k < n; ++k) items.push_back(k);
  }
  TensorPicture pic;
  pic.domain = stack.grid.domain;
  pic.channels = stack.grid.channels;
  const int C = static_cast<int>(pic.channels.size());
  pic.channel_min.assign(C, INFINITY);
  pic.channel_max.assign(C, -INFINITY);
  std::vector<Representation> reps;
  size_t item_size = 1;  // the grid carries one item's shape, not its data
  for (int64_t d : stack.grid.tensor.shape) item_size *= static_cast<size_t>(d);
  for (int64_t k : items) {
    Representation rep = stack.grid;
    rep.tensor.data.assign(stack.data.data.begin() + k * item_size,
                           stack.data.data.begin() + (k + 1) * item_size);
    const auto ranges = channel_ranges(rep);
    for (int c = 0; c < C; ++c) {
      pic.channel_min[c] = std::min(pic.channel_min[c], ranges[c].first);
      pic.channel_max[c] = std::max(pic.channel_max[c], ranges[c].second);
    }
    reps.push_back(std::move(rep));
    pic.names.push_back(stack.names[k]);
  }
  // One h range for every row, so they compare: the largest of the rows' own.
  double shared = range;
  if (!(shared > 0))
    for (const Representation& rep : reps) shared = std::max(shared, h_percentile(rep));
  std::vector<Image> rows;
  for (size_t r = 0; r < reps.size(); ++r) {
    const std::string caption = pic.names[r] + " (" + pic.domain + ")";
    rows.push_back(render_tensor(reps[r], caption, o.panel_height, shared, &pic.h_range));
  }
  pic.image = contact_sheet(rows, 1);
  pic.inputs = {o.path};
  pic.quality = {{"width", pic.image.width},
                 {"height", pic.image.height},
                 {"tensor", o.path},
                 {"domain", pic.domain},
                 {"items", pic.names},
                 {"channels", pic.channels},
                 {"h_range", pic.h_range},
                 {"channel_min", pic.channel_min},
                 {"channel_max", pic.channel_max}};
  return pic;
}

}  // namespace bonnet
