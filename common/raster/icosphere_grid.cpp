#include "raster/icosphere_grid.h"

#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include <Eigen/Dense>

#include "core/errors.h"
#include "mesh/primitives.h"

namespace bonnet {

const IcosphereGrid& IcosphereGrid::get(int level, int patch) {
  static std::mutex m;
  static std::map<std::pair<int, int>, std::unique_ptr<IcosphereGrid>> cache;
  std::lock_guard<std::mutex> lock(m);
  auto& slot = cache[{level, patch}];
  if (!slot) slot = std::make_unique<IcosphereGrid>(level, patch);
  return *slot;
}

IcosphereGrid::IcosphereGrid(int level, int patch) : level_(level), patch_(patch) {
  if (level < 0 || level > 7) throw InvalidInputError("icosphere level must be in 0..7");
  if (patch < 2 || patch > 512) throw InvalidInputError("patch size must be in 2..512");
  IcosphereHierarchy h = icosphere_hierarchy(level);
  vertices_ = std::move(h.vertices);
  faces_ = std::move(h.faces);
  const Eigen::MatrixXi& F = faces_[level];
  const int nf = static_cast<int>(F.rows());
  center_.resize(nf);
  t1_.resize(nf);
  t2_.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = vertices_.row(F(f, 0)), b = vertices_.row(F(f, 1)),
                          c = vertices_.row(F(f, 2));
    center_[f] = (a + b + c).normalized();
    const Eigen::Vector3d d = a - a.dot(center_[f]) * center_[f];
    t1_[f] = d.normalized();
    t2_[f] = center_[f].cross(t1_[f]);
  }
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d uv = patch_coordinates(f, vertices_.row(F(f, k)).transpose());
      half_width_ = std::max({half_width_, std::abs(uv[0]), std::abs(uv[1])});
    }
  grid_points_.resize(static_cast<Eigen::Index>(nf) * patch * patch, 3);
  for (int f = 0; f < nf; ++f)
    for (int i = 0; i < patch; ++i)
      for (int j = 0; j < patch; ++j) {
        const double u = -half_width_ + 2 * half_width_ * j / (patch - 1);
        const double v = -half_width_ + 2 * half_width_ * i / (patch - 1);
        grid_points_.row((static_cast<Eigen::Index>(f) * patch + i) * patch + j) =
            (center_[f] + u * t1_[f] + v * t2_[f]).normalized().transpose();
      }
}

Eigen::Vector2d IcosphereGrid::patch_coordinates(int f, const Eigen::Vector3d& p) const {
  const Eigen::Vector3d x = p / p.dot(center_[f]) - center_[f];
  return {x.dot(t1_[f]), x.dot(t2_[f])};
}

int IcosphereGrid::locate(const Eigen::Vector3d& p) const {
  // A point is in spherical triangle (a, b, c) iff it is on the inner side of the three
  // great circles; pick the child with the largest worst-side margin (robust on edges).
  auto margin = [&](int k, int f) {
    const Eigen::MatrixXi& F = faces_[k];
    const Eigen::Vector3d a = vertices_.row(F(f, 0)), b = vertices_.row(F(f, 1)),
                          c = vertices_.row(F(f, 2));
    return std::min({a.cross(b).dot(p), b.cross(c).dot(p), c.cross(a).dot(p)});
  };
  int best = 0;
  double bm = -INFINITY;
  for (int f = 0; f < 20; ++f) {
    const double m = margin(0, f);
    if (m > bm) {
      bm = m;
      best = f;
    }
  }
  for (int k = 1; k <= level_; ++k) {
    int child = 4 * best;
    bm = -INFINITY;
    for (int c = 4 * best; c < 4 * best + 4; ++c) {
      const double m = margin(k, c);
      if (m > bm) {
        bm = m;
        child = c;
      }
    }
    best = child;
  }
  return best;
}

}  // namespace bonnet
