#include "eval/generation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>

#include <Eigen/Dense>
#include <nanoflann.hpp>

#include "core/errors.h"
#include "eval/cluster.h"
#include "eval/rigid.h"
#include "geometry/curvature.h"
#include "geometry/quality.h"

namespace bonnet {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using KDTree = nanoflann::KDTreeEigenMatrixAdaptor<Points>;

// One shape ready for comparison: its points at unit RMS radius, their k-d tree, its second
// moment (for the PCA starts).
struct Cloud {
  Points P;
  Eigen::Matrix3d moment;
  std::unique_ptr<KDTree> tree;
};

// In place: the tree refers to c.P.
void build_cloud(Cloud& c, const Mesh& m, int points) {
  const Eigen::MatrixXd X = vertex_matrix(m).rowwise() - area_weighted_centroid(m);
  const Eigen::MatrixXi F = face_matrix(m);
  c.moment = surface_second_moment(X, F);
  const double scale = 1 / std::sqrt(c.moment.trace());
  c.moment *= scale * scale;
  const Mesh unit = mesh_from_matrices(X * scale, F);
  const double spacing = std::sqrt(face_areas(unit).sum() / points);
  c.P = subsample(sample_surface(unit, spacing), points);
  c.tree = std::make_unique<KDTree>(3, std::cref(c.P), 10);
  c.tree->index->buildIndex();
}

// Mean distance (or squared distance) of the rows of Q to the nearest point of `to`.
double mean_nearest(const Cloud& to, const Eigen::MatrixXd& Q, bool squared,
                    Eigen::MatrixXd* feet = nullptr) {
  double s = 0;
  for (Eigen::Index i = 0; i < Q.rows(); ++i) {
    const Eigen::Vector3d q = Q.row(i).transpose();
    KDTree::IndexType j;
    double d2;
    nanoflann::KNNResultSet<double, KDTree::IndexType> nearest(1);
    nearest.init(&j, &d2);
    to.tree->index->findNeighbors(nearest, q.data(), nanoflann::SearchParams(10));
    s += squared ? d2 : std::sqrt(d2);
    if (feet) feet->row(i) = to.P.row(static_cast<Eigen::Index>(j));
  }
  return s / static_cast<double>(Q.rows());
}

// CD-L1 of b aligned onto a.
double aligned_chamfer(const Cloud& a, const Cloud& b, const std::vector<Eigen::Matrix3d>& grid,
                       int icp_iterations) {
  std::vector<Eigen::Matrix3d> starts = pca_frame_rotations(a.moment, b.moment);
  starts.insert(starts.end(), grid.begin(), grid.end());
  const Eigen::MatrixXd coarse = subsample(b.P, 128), fine = subsample(b.P, 512);
  std::vector<std::pair<double, size_t>> ranked;
  for (size_t s = 0; s < starts.size(); ++s)
    ranked.push_back({mean_nearest(a, coarse * starts[s].transpose(), true), s});
  std::partial_sort(ranked.begin(), ranked.begin() + 2, ranked.end());
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < 2; ++r) {
    Eigen::Matrix3d R = starts[ranked[static_cast<size_t>(r)].second];
    Eigen::MatrixXd feet(fine.rows(), 3);
    for (int it = 0; it < icp_iterations; ++it) {
      mean_nearest(a, fine * R.transpose(), true, &feet);
      R = best_rotation(fine, feet);
    }
    const Eigen::MatrixXd B = b.P * R.transpose(), A = a.P * R;  // A into b's frame: Rᵀa
    best = std::min(best, 0.5 * (mean_nearest(a, B, false) + mean_nearest(b, A, false)));
  }
  return best;
}

}  // namespace

GenerationScores judge_generation(const Eigen::MatrixXd& SR, const Eigen::MatrixXd& RR,
                                  const Eigen::MatrixXd& SS, const std::vector<int>& labels,
                                  const std::vector<std::string>& classes, int k) {
  GenerationScores g;
  g.count = SR.rows();
  const Eigen::Index ns = SR.rows(), nr = SR.cols();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<bool> covered(static_cast<size_t>(nr), false);
  std::vector<double> s_near, r_near;
  for (const auto& c : classes) g.class_mix[c] = 0;
  const int kk = static_cast<int>(std::min<Eigen::Index>(k, nr));
  for (Eigen::Index i = 0; i < ns; ++i) {
    std::vector<std::pair<double, Eigen::Index>> d;
    for (Eigen::Index j = 0; j < nr; ++j) d.emplace_back(SR(i, j), j);
    std::partial_sort(d.begin(), d.begin() + kk, d.end());
    covered[static_cast<size_t>(d[0].second)] = true;
    s_near.push_back(d[0].first);
    g.nearest.push_back(d[0].second);
    g.nearest_distance.push_back(d[0].first);
    std::vector<int> votes(classes.size(), 0);
    for (int r = 0; r < kk; ++r) ++votes[static_cast<size_t>(labels[d[r].second])];
    const int top = *std::max_element(votes.begin(), votes.end());
    for (int r = 0; r < kk; ++r)  // the majority; a tie to the tied class with the nearest member
      if (votes[static_cast<size_t>(labels[d[r].second])] == top) {
        g.class_mix[classes[static_cast<size_t>(labels[d[r].second])]] +=
            1 / static_cast<double>(ns);
        break;
      }
  }
  g.coverage = static_cast<double>(std::count(covered.begin(), covered.end(), true)) /
               static_cast<double>(nr);
  for (Eigen::Index j = 0; j < nr; ++j) {
    g.mmd += SR.col(j).minCoeff() / static_cast<double>(nr);
    double m = inf;
    for (Eigen::Index i = 0; i < nr; ++i)
      if (i != j) m = std::min(m, RR(i, j));
    r_near.push_back(m);
  }
  g.sample_to_reference = median(s_near);
  g.reference_to_reference = median(r_near);
  // 1-NNA: each pooled shape classified by the origin of its nearest other shape.
  int right = 0;
  for (Eigen::Index i = 0; i < ns; ++i) {
    double same = inf;
    for (Eigen::Index j = 0; j < ns; ++j)
      if (j != i) same = std::min(same, SS(i, j));
    right += same < SR.row(i).minCoeff();
  }
  for (Eigen::Index j = 0; j < nr; ++j)
    right += r_near[static_cast<size_t>(j)] < SR.col(j).minCoeff();
  g.one_nna = right / static_cast<double>(ns + nr);
  return g;
}

GenerationScores nearest_references(const Eigen::MatrixXd& SR) {
  GenerationScores g;
  g.count = SR.rows();
  for (Eigen::Index i = 0; i < SR.rows(); ++i) {
    Eigen::Index j;
    g.nearest_distance.push_back(SR.row(i).minCoeff(&j));
    g.nearest.push_back(j);
  }
  g.sample_to_reference = median(g.nearest_distance);
  return g;
}

nlohmann::json to_json(const GenerationScores& g, const std::string& space) {
  nlohmann::json j = {
      {"count", g.count}, {"sample_to_reference_median", g.sample_to_reference}, {"space", space}};
  if (!g.class_mix.empty())
    j.update({{"class_mix", g.class_mix},
              {"coverage", g.coverage},
              {"mmd", g.mmd},
              {"one_nna", g.one_nna},
              {"reference_to_reference_median", g.reference_to_reference}});
  if (!g.nearest_name.empty()) {
    j["nearest"] = nlohmann::json::array();
    for (size_t i = 0; i < g.nearest_name.size(); ++i)
      j["nearest"].push_back(
          {{"reference", g.nearest_name[i]}, {"distance", g.nearest_distance[i]}});
  }
  return j;
}

namespace {

void check(const SetChamferOptions& o) {
  if (o.points < 128 || o.rotations < 0 || o.icp_iterations < 0)
    throw InvalidInputError(
        "evaluate: --set-points >= 128, --set-rotations >= 0 and --set-icp-iterations >= 0 "
        "are required");
}

// D(i, j) for the given pairs of clouds a[i], b[j], spread over o.threads.
void chamfer_pairs(const std::vector<Cloud>& a, const std::vector<Cloud>& b,
                   const std::vector<std::pair<Eigen::Index, Eigen::Index>>& pairs,
                   const SetChamferOptions& o, const PairProgress& progress, Eigen::MatrixXd& D) {
  const std::vector<Eigen::Matrix3d> grid = uniform_rotations(o.rotations);
  std::atomic<size_t> next{0}, done{0};
  std::mutex report;
  auto work = [&] {
    for (size_t p; (p = next++) < pairs.size();) {
      const auto [i, j] = pairs[p];
      D(i, j) = aligned_chamfer(a[static_cast<size_t>(i)], b[static_cast<size_t>(j)], grid,
                                o.icp_iterations);
      const size_t d = ++done;
      if (progress && (d % 1000 == 0 || d == pairs.size())) {
        std::lock_guard<std::mutex> lock(report);
        progress(static_cast<int64_t>(d), static_cast<int64_t>(pairs.size()));
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, o.threads); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

std::vector<Cloud> clouds_of(const std::vector<Mesh>& meshes, int points) {
  std::vector<Cloud> clouds(meshes.size());
  for (size_t i = 0; i < meshes.size(); ++i) build_cloud(clouds[i], meshes[i], points);
  return clouds;
}

}  // namespace

Eigen::MatrixXd pairwise_chamfer(const std::vector<Mesh>& meshes, const SetChamferOptions& o,
                                 const PairProgress& progress) {
  check(o);
  const Eigen::Index n = static_cast<Eigen::Index>(meshes.size());
  const std::vector<Cloud> clouds = clouds_of(meshes, o.points);
  std::vector<std::pair<Eigen::Index, Eigen::Index>> pairs;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) pairs.push_back({i, j});
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  chamfer_pairs(clouds, clouds, pairs, o, progress, D);
  return D.triangularView<Eigen::StrictlyUpper>().toDenseMatrix() +
         D.triangularView<Eigen::StrictlyUpper>().transpose().toDenseMatrix();
}

Eigen::MatrixXd cross_chamfer(const std::vector<Mesh>& a, const std::vector<Mesh>& b,
                              const SetChamferOptions& o, const PairProgress& progress) {
  check(o);
  const std::vector<Cloud> ca = clouds_of(a, o.points), cb = clouds_of(b, o.points);
  std::vector<std::pair<Eigen::Index, Eigen::Index>> pairs;
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j)
      pairs.push_back({static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)});
  Eigen::MatrixXd D(static_cast<Eigen::Index>(a.size()), static_cast<Eigen::Index>(b.size()));
  chamfer_pairs(ca, cb, pairs, o, progress, D);
  return D;
}

GenerationScores judge_generated_meshes(const std::vector<Mesh>& samples,
                                        const std::vector<Mesh>& references,
                                        const std::vector<std::string>& names,
                                        const SetChamferOptions& o, bool nearest_only,
                                        const PairProgress& progress) {
  if (samples.size() < 2 || references.size() < 2)
    throw InvalidInputError("evaluate: --generated and --references need at least 2 meshes each");
  if (o.k < 1) throw InvalidInputError("evaluate: --k must be >= 1");
  if (nearest_only) {
    GenerationScores g = nearest_references(cross_chamfer(samples, references, o, progress));
    for (const Eigen::Index j : g.nearest) g.nearest_name.push_back(names[static_cast<size_t>(j)]);
    return g;
  }
  const ShapeClasses class_of(o.classes);
  std::vector<std::string> classes;
  for (const auto& n : names) classes.push_back(class_of(n));
  std::sort(classes.begin(), classes.end());
  classes.erase(std::unique(classes.begin(), classes.end()), classes.end());
  if (classes.size() < 2)
    throw InvalidInputError("evaluate: the references form fewer than 2 classes");
  std::vector<int> labels;
  for (const auto& n : names)
    labels.push_back(static_cast<int>(
        std::lower_bound(classes.begin(), classes.end(), class_of(n)) - classes.begin()));
  std::vector<Mesh> all = references;
  all.insert(all.end(), samples.begin(), samples.end());
  const Eigen::MatrixXd D = pairwise_chamfer(all, o, progress);
  const Eigen::Index nr = static_cast<Eigen::Index>(references.size()),
                     ns = static_cast<Eigen::Index>(samples.size());
  GenerationScores g = judge_generation(D.bottomLeftCorner(ns, nr), D.topLeftCorner(nr, nr),
                                        D.bottomRightCorner(ns, ns), labels, classes, o.k);
  for (const Eigen::Index j : g.nearest) g.nearest_name.push_back(names[static_cast<size_t>(j)]);
  return g;
}

}  // namespace bonnet
