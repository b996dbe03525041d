#include "geometry/quality.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "geometry/curvature.h"
#include "geometry/triangle_tree.h"

namespace bonnet {

double log_area_std(const Eigen::VectorXd& areas) {
  if (areas.size() == 0) return 0;
  const double mean = areas.mean();
  const Eigen::ArrayXd l = (areas.array() / mean).log();
  return std::sqrt((l - l.mean()).square().mean());
}

double min_corner_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c) {
  const Eigen::Vector3d p[3] = {a, b, c};
  double worst = M_PI;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
    worst = std::min(worst, std::atan2(u.cross(w).norm(), u.dot(w)));
  }
  return worst;
}

TriangleQuality triangle_quality(const Mesh& mesh) {
  TriangleQuality q;
  std::vector<double> mins;
  mins.reserve(mesh.n_faces());
  q.min_angle_deg = 180;
  for (auto f : mesh.faces()) {
    Eigen::Vector3d p[3];
    int k = 0;
    for (auto v : mesh.fv_range(f)) p[k++] = to_eigen(mesh.point(v));
    const double m = min_corner_angle(p[0], p[1], p[2]) * 180.0 / M_PI;
    mins.push_back(m);
    q.min_angle_deg = std::min(q.min_angle_deg, m);
  }
  if (mins.empty()) return q;
  double sum = 0;
  size_t good = 0;
  for (double m : mins) {
    sum += m;
    if (m >= 20.0) ++good;
  }
  q.mean_min_angle_deg = sum / mins.size();
  q.fraction_min_angle_ge_20 = static_cast<double>(good) / mins.size();
  std::sort(mins.begin(), mins.end());
  q.p01_min_angle_deg = mins[static_cast<size_t>(0.01 * (mins.size() - 1))];
  const Eigen::VectorXd A = face_areas(mesh);
  q.area_log_std = log_area_std(A);
  q.max_area_ratio = A.maxCoeff() / A.minCoeff();
  return q;
}

Eigen::MatrixXd sample_surface(const Mesh& mesh, double spacing) {
  std::vector<Eigen::Vector3d> pts;
  for (auto v : mesh.vertices()) pts.push_back(to_eigen(mesh.point(v)));
  for (auto f : mesh.faces()) {
    Eigen::Vector3d p[3];
    int k = 0;
    for (auto v : mesh.fv_range(f)) p[k++] = to_eigen(mesh.point(v));
    const double longest =
        std::max({(p[1] - p[0]).norm(), (p[2] - p[1]).norm(), (p[0] - p[2]).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(longest / spacing)));
    // Interior and edge lattice points; corners are already in as vertices. Each edge is
    // sampled from both faces, which only duplicates samples.
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        if ((i == n) || (j == n) || (i == 0 && j == 0)) continue;
        const double s = static_cast<double>(i) / n, t = static_cast<double>(j) / n;
        pts.push_back((1 - s - t) * p[0] + s * p[1] + t * p[2]);
      }
  }
  Eigen::MatrixXd S(pts.size(), 3);
  for (size_t i = 0; i < pts.size(); ++i) S.row(i) = pts[i].transpose();
  return S;
}

namespace {
void directed(const Eigen::MatrixXd& samples, const TriangleTree& tree, double& max_d,
              double& mean_d) {
  max_d = 0;
  double sum = 0;
  for (Eigen::Index i = 0; i < samples.rows(); ++i) {
    const double d = std::sqrt(tree.closest(samples.row(i).transpose()).squared_distance);
    max_d = std::max(max_d, d);
    sum += d;
  }
  mean_d = samples.rows() ? sum / samples.rows() : 0;
}
}  // namespace

SurfaceDistance surface_distance(const Mesh& a, const Mesh& b, double spacing) {
  SurfaceDistance d;
  const TriangleTree ta(a), tb(b);
  directed(sample_surface(a, spacing), tb, d.a_to_b_max, d.a_to_b_mean);
  directed(sample_surface(b, spacing), ta, d.b_to_a_max, d.b_to_a_mean);
  return d;
}

double mean_edge_length(const Mesh& mesh) {
  double sum = 0;
  for (auto e : mesh.edges()) sum += mesh.calc_edge_length(e);
  return mesh.n_edges() ? sum / mesh.n_edges() : 0;
}

Eigen::Array<bool, Eigen::Dynamic, 1> compressed_faces(const Eigen::VectorXd& domain_areas,
                                                       const Eigen::VectorXd& surface_areas,
                                                       double ratio) {
  if (domain_areas.size() != surface_areas.size() || domain_areas.size() == 0)
    throw InvalidInputError("compressed_faces: area counts differ or are empty");
  const Eigen::ArrayXd compression =
      (domain_areas / domain_areas.mean()).array() / (surface_areas / surface_areas.mean()).array();
  return compression < ratio;
}

double compressed_face_share(const Eigen::VectorXd& domain_areas,
                             const Eigen::VectorXd& surface_areas, double ratio) {
  return static_cast<double>(compressed_faces(domain_areas, surface_areas, ratio).count()) /
         static_cast<double>(domain_areas.size());
}

}  // namespace bonnet
