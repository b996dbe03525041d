#include "raster/disk_grid.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <memory>
#include <mutex>

#include "core/errors.h"
#include "param/conformal_map.h"

namespace bonnet {

const DiskGrid& DiskGrid::get(int n) {
  static std::mutex m;
  static std::map<int, std::unique_ptr<DiskGrid>> cache;
  std::lock_guard<std::mutex> lock(m);
  auto& slot = cache[n];
  if (!slot) slot = std::make_unique<DiskGrid>(n);
  return *slot;
}

DiskGrid::DiskGrid(int n) : n_(n) {
  if (n < 3 || n > 2048) throw InvalidInputError("disk grid size must be in 3..2048");
  square_.resize(static_cast<Eigen::Index>(n) * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      square_.row(i * n + j) << -1 + 2.0 * j / (n - 1), -1 + 2.0 * i / (n - 1), 0.0;
  // Triangulate each cell along the diagonal that points at the centre, keeping the D4
  // symmetry of the square.
  faces_.resize(2 * (n - 1) * (n - 1), 3);
  int t = 0;
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j, b = a + 1, c = a + n, d = c + 1;
      const bool same_sign = (2 * i + 1 < n - 1) == (2 * j + 1 < n - 1);
      if (same_sign) {
        faces_.row(t++) << a, b, d;
        faces_.row(t++) << a, d, c;
      } else {
        faces_.row(t++) << a, b, c;
        faces_.row(t++) << b, d, c;
      }
    }
  const Mesh square = mesh_from_matrices(square_, faces_);
  DiskMapOptions opt;
  opt.max_iterations = 60;
  disk_ = disk_conformal_map(square, opt);
  // Normalize with the disk automorphism z -> e^{iθ}(z − a)/(1 − āz): a = image of the square's
  // centre (mean of the central vertex or the four around it: exact by symmetry), θ putting
  // the (1, 1) corner at e^{iπ/4}.
  using cd = std::complex<double>;
  auto at = [&](int i, int j) { return cd(disk_(i * n + j, 0), disk_(i * n + j, 1)); };
  const int h = n / 2;
  const cd a =
      n % 2 ? at(h, h) : 0.25 * (at(h - 1, h - 1) + at(h - 1, h) + at(h, h - 1) + at(h, h));
  auto f = [&](const cd& z) { return (z - a) / (1.0 - std::conj(a) * z); };
  const cd c = f(at(n - 1, n - 1));
  const cd rot = std::polar(1.0, M_PI / 4) * std::conj(c) / std::abs(c);
  for (Eigen::Index k = 0; k < disk_.rows(); ++k) {
    cd z = rot * f(cd(disk_(k, 0), disk_(k, 1)));
    const bool on_circle = std::abs(std::abs(cd(disk_(k, 0), disk_(k, 1))) - 1) < 1e-12;
    if (on_circle) z /= std::abs(z);
    disk_(k, 0) = z.real();
    disk_(k, 1) = z.imag();
  }
  tree_ = std::make_unique<TriangleTree>(disk_, faces_);
  bins_n_ = n - 1;
  std::vector<std::vector<int>> bins(static_cast<size_t>(bins_n_) * bins_n_);
  for (Eigen::Index f = 0; f < faces_.rows(); ++f) {
    Eigen::Vector2d lo(1, 1), hi(-1, -1);
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(disk_.row(faces_(f, k)).head<2>().transpose());
      hi = hi.cwiseMax(disk_.row(faces_(f, k)).head<2>().transpose());
    }
    const int b0 = bin_of(lo[0], lo[1]), b1 = bin_of(hi[0], hi[1]);
    for (int by = b0 / bins_n_; by <= b1 / bins_n_; ++by)
      for (int bx = b0 % bins_n_; bx <= b1 % bins_n_; ++bx)
        bins[static_cast<size_t>(by * bins_n_ + bx)].push_back(static_cast<int>(f));
  }
  bin_start_.assign(1, 0);
  for (const auto& b : bins) {
    bin_faces_.insert(bin_faces_.end(), b.begin(), b.end());
    bin_start_.push_back(static_cast<int>(bin_faces_.size()));
  }
}

int DiskGrid::bin_of(double x, double y) const {
  const auto axis = [&](double v) {
    return std::clamp(static_cast<int>(std::floor((v + 1) / 2 * bins_n_)), 0, bins_n_ - 1);
  };
  return axis(y) * bins_n_ + axis(x);
}

Eigen::Vector2d DiskGrid::square_coordinates(const Eigen::Vector2d& z) const {
  const Eigen::Vector3d p(z[0], z[1], 0);
  // The triangle that contains p (its closest point is p's own projection), else the tree's.
  int face = -1;
  const int bin = bin_of(z[0], z[1]);
  for (int k = bin_start_[static_cast<size_t>(bin)]; k < bin_start_[static_cast<size_t>(bin) + 1];
       ++k) {
    const int f = bin_faces_[static_cast<size_t>(k)];
    const Eigen::Vector2d a = disk_.row(faces_(f, 0)).head<2>(),
                          b = disk_.row(faces_(f, 1)).head<2>(),
                          c = disk_.row(faces_(f, 2)).head<2>();
    const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
      return u[0] * v[1] - u[1] * v[0];
    };
    if (cross(b - a, z - a) >= 0 && cross(c - b, z - b) >= 0 && cross(a - c, z - c) >= 0) {
      face = f;
      break;
    }
  }
  Eigen::Vector3d q;
  if (face >= 0) {
    q = closest_point_on_triangle(p, disk_.row(faces_(face, 0)), disk_.row(faces_(face, 1)),
                                  disk_.row(faces_(face, 2)));
  } else {
    const TriangleTree::Hit hit = tree_->closest(p);
    face = hit.face;
    q = hit.point;
  }
  const Eigen::Vector3d a = disk_.row(faces_(face, 0)), b = disk_.row(faces_(face, 1)),
                        c = disk_.row(faces_(face, 2));
  // Barycentric coordinates of the closest point, then the same combination in the square.
  const double area = (b - a).cross(c - a).z();
  const double wa = (b - q).cross(c - q).z() / area, wb = (c - q).cross(a - q).z() / area;
  const double wc = 1 - wa - wb;
  const Eigen::Vector3d s = wa * square_.row(faces_(face, 0)).transpose() +
                            wb * square_.row(faces_(face, 1)).transpose() +
                            wc * square_.row(faces_(face, 2)).transpose();
  return {s[0], s[1]};
}

}  // namespace bonnet
