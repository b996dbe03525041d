#include "eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <nanoflann.hpp>

#include "core/errors.h"
#include "eval/rigid.h"
#include "geometry/curvature.h"
#include "geometry/quality.h"
#include "geometry/triangle_tree.h"

namespace bonnet {

namespace {

using Vec3 = Eigen::Vector3d;

// Mean squared distance of points to a surface, and the nearest points.
double closest_all(const TriangleTree& tree, const Eigen::MatrixXd& P, Eigen::MatrixXd* Q) {
  double s = 0;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const auto hit = tree.closest(P.row(i).transpose());
    s += hit.squared_distance;
    if (Q) Q->row(i) = hit.point.transpose();
  }
  return s / static_cast<double>(P.rows());
}

// Distances of points P to the surface `tree`: mean, mean squared, maximum.
struct Directed {
  double mean = 0, mean2 = 0, max = 0;
};
Directed directed(const TriangleTree& t, const Eigen::MatrixXd& P) {
  Directed d;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const double d2 = t.closest(P.row(i).transpose()).squared_distance;
    d.mean += std::sqrt(d2);
    d.mean2 += d2;
    d.max = std::max(d.max, std::sqrt(d2));
  }
  d.mean /= static_cast<double>(P.rows());
  d.mean2 /= static_cast<double>(P.rows());
  return d;
}

// ICP of points P (moved by R) onto surface `tree`; returns the refined R and, in `error`,
// the final mean squared distance.
Eigen::Matrix3d icp(const TriangleTree& tree, const Eigen::MatrixXd& P, Eigen::Matrix3d R,
                    int iterations, double* error) {
  Eigen::MatrixXd Q(P.rows(), 3);
  for (int it = 0; it < iterations; ++it) {
    closest_all(tree, P * R.transpose(), &Q);
    R = best_rotation(P, Q);
  }
  if (error) *error = closest_all(tree, P * R.transpose(), nullptr);
  return R;
}

// Point-to-plane ICP (rotation only: both shapes are centred) of points P onto the surface
// (tree, unit face normals N), from R until the update is below 1e-12 rad or `iterations`.
// Point-to-point ICP converges linearly and slowly near the optimum (a cvt mesh embedded on
// the very surface it is compared with kept a visible CD-L1 after 200 iterations); point to
// plane converges in a few.
Eigen::Matrix3d icp_point_to_plane(const TriangleTree& tree, const Eigen::MatrixXd& N,
                                   const Eigen::MatrixXd& P, Eigen::Matrix3d R, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Vec3 Jtr = Vec3::Zero();
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const Vec3 p = R * P.row(i).transpose();
      const auto hit = tree.closest(p);
      const Vec3 n = N.row(hit.face).transpose();
      const Vec3 j = p.cross(n);
      JtJ += j * j.transpose();
      Jtr += j * (p - hit.point).dot(n);
    }
    const Vec3 w = -JtJ.ldlt().solve(Jtr);
    if (!w.allFinite()) break;
    const double angle = w.norm();
    if (angle > 0) R = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * R;
    if (angle < 1e-12) break;
  }
  return R;
}

// The coarse stages of the rotation search: each of `count` uniform rotations refined by two
// ICP iterations of ~200 of B's points, the best 64 by four more of ~300 points, against A's
// face planes (a k-d tree of the face centroids, then the distance to that face's plane: no
// sampling floor, and cheap); returns the `keep` best. Why a grid at all: a folded near-sphere
// has nearly equal PCA eigenvalues, so its frames are arbitrary, and ICP from a wrong start
// stops in a fold-scale local minimum. ICP comes back from about 15°, and every rotation lies
// within 16° of one of the 2400; fewer first-stage points ranked the right start out on a
// finer folded shape (docs/design.md#metrics; the figures in docs/notes.md, 2026-12-16).
std::vector<Eigen::Matrix3d> coarse_rotations(const Eigen::MatrixXd& A, const Eigen::MatrixXi& Fa,
                                              const Eigen::MatrixXd& normals,
                                              const Eigen::MatrixXd& B, int count, int keep) {
  using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  using KDTree = nanoflann::KDTreeEigenMatrixAdaptor<Points>;
  Points centroids(Fa.rows(), 3);
  for (Eigen::Index f = 0; f < Fa.rows(); ++f)
    centroids.row(f) = (A.row(Fa(f, 0)) + A.row(Fa(f, 1)) + A.row(Fa(f, 2))) / 3.0;
  KDTree tree(3, std::cref(centroids), 10);
  tree.index->buildIndex();
  // `iterations` ICP steps of P from each rotation; the `best` by final mean squared distance.
  auto stage = [&](std::vector<Eigen::Matrix3d> rotations, const Eigen::MatrixXd& P, int iterations,
                   int best) {
    Eigen::MatrixXd Q(P.rows(), 3);
    auto project = [&](const Eigen::Matrix3d& R) {  // Q: P's feet on the nearest face planes
      double sum = 0;
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        const Vec3 p = R * P.row(i).transpose();
        KDTree::IndexType f;
        double d2;
        nanoflann::KNNResultSet<double, KDTree::IndexType> nearest(1);
        nearest.init(&f, &d2);
        tree.index->findNeighbors(nearest, p.data(), nanoflann::SearchParams(0, 0.5f));
        const Vec3 n = normals.row(f).transpose();
        const double d = (p - centroids.row(f).transpose()).dot(n);
        Q.row(i) = (p - d * n).transpose();
        sum += d * d;
      }
      return sum / static_cast<double>(P.rows());
    };
    std::vector<std::pair<double, size_t>> scored;
    for (size_t c = 0; c < rotations.size(); ++c) {
      for (int it = 0; it < iterations; ++it) {
        project(rotations[c]);
        rotations[c] = best_rotation(P, Q);
      }
      scored.push_back({project(rotations[c]), c});
    }
    const size_t n = std::min<size_t>(static_cast<size_t>(best), scored.size());
    std::partial_sort(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(n),
                      scored.end());
    std::vector<Eigen::Matrix3d> out;
    for (size_t k = 0; k < n; ++k) out.push_back(rotations[scored[k].second]);
    return out;
  };
  return stage(stage(uniform_rotations(count), subsample(B, 200), 2, 64), subsample(B, 300), 4,
               keep);
}

struct Aligned {
  Eigen::MatrixXd B;  // B's vertices in A's frame (A centred)
  Eigen::MatrixXd A;  // A's vertices, centred
  double scale = 1;
  bool same = false;
};

Aligned align(const Mesh& a, const Mesh& b, const EvalOptions& o) {
  if (o.samples < 1 || o.icp_iterations < 0 || o.rotation_samples < 0)
    throw InvalidInputError(
        "evaluate: samples >= 1, icp iterations >= 0 and rotation samples >= 0 are required");
  Aligned r;
  r.A = vertex_matrix(a).rowwise() - area_weighted_centroid(a);
  Eigen::MatrixXd B = vertex_matrix(b).rowwise() - area_weighted_centroid(b);
  const Eigen::MatrixXi Fa = face_matrix(a), Fb = face_matrix(b);
  const Eigen::Matrix3d MA = surface_second_moment(r.A, Fa);
  Eigen::Matrix3d MB = surface_second_moment(B, Fb);
  r.scale = std::sqrt(MA.trace() / MB.trace());  // RMS radii of the surfaces
  MB *= r.scale * r.scale;
  B *= r.scale;
  r.same = a.n_vertices() == b.n_vertices() && Fa.rows() == Fb.rows() && Fa == Fb;
  if (r.same) {
    r.B = B * best_rotation(B, r.A).transpose();
    return r;
  }
  const TriangleTree tree(r.A, Fa);
  // A subsample of B's vertices drives the rotation search.
  const Eigen::MatrixXd S = subsample(B, 1500);
  // Normals of the centred copy: those of `a` differ by rounding, enough to move the ICP's end.
  const Eigen::MatrixXd N = face_normals(mesh_from_matrices(r.A, Fa));
  // Candidates: the 24 proper signed permutations between the PCA frames, and the best of a
  // uniform grid (coarse_rotations says why); each gets 4 point-to-point ICP iterations.
  std::vector<Eigen::Matrix3d> candidates = pca_frame_rotations(MA, MB);
  if (o.rotation_samples > 0)
    for (const auto& R : coarse_rotations(r.A, Fa, N, B, o.rotation_samples, 8))
      candidates.push_back(R);
  std::vector<std::pair<double, Eigen::Matrix3d>> starts;
  for (const auto& R0 : candidates) {
    double err;
    const Eigen::Matrix3d R = icp(tree, S, R0, 4, &err);
    starts.push_back({err, R});
  }
  std::stable_sort(starts.begin(), starts.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  // The 4 best distinct starts go to convergence (point to plane), and the one with the lowest
  // mean distance both ways (what CD-L1 measures) wins: ICP minimizes B's squared distances to
  // A alone, and on a result far from A that preferred an alignment with a higher CD-L1.
  const TriangleTree tree_b(B, Fb);
  const Eigen::MatrixXd SA = subsample(r.A, 1500);
  std::vector<Eigen::Matrix3d> taken;
  Eigen::Matrix3d best = Eigen::Matrix3d::Identity();
  double best_score = INFINITY;
  for (const auto& start : starts) {
    if (taken.size() == 4) break;
    bool distinct = true;  // more than 2° from every start taken
    for (const auto& T : taken)
      distinct = distinct && Eigen::AngleAxisd(start.second * T.transpose()).angle() > 0.035;
    if (!distinct) continue;
    taken.push_back(start.second);
    const Eigen::Matrix3d R = icp_point_to_plane(tree, N, S, start.second, o.icp_iterations);
    // B's points rotated onto A, and A's points rotated back into B's frame (x·R = Rᵀx).
    const double score = directed(tree, S * R.transpose()).mean + directed(tree_b, SA * R).mean;
    if (score < best_score) {
      best_score = score;
      best = R;
    }
  }
  r.B = B * best.transpose();
  return r;
}

}  // namespace

Eigen::MatrixXd aligned_vertices(const Mesh& a, const Mesh& b, const EvalOptions& o) {
  return align(a, b, o).B.rowwise() + area_weighted_centroid(a);
}

ShapeMetrics evaluate_shapes(const Mesh& a, const Mesh& b, const EvalOptions& o) {
  const Aligned al = align(a, b, o);
  ShapeMetrics m;
  m.same_connectivity = al.same;
  m.alignment = al.same ? "procrustes" : "pca+icp";
  m.scale = al.scale;
  const Mesh A = mesh_from_matrices(al.A, face_matrix(a));
  const Mesh B = mesh_from_matrices(al.B, face_matrix(b));
  const double diag = bounding_box_diagonal(A);
  const double spacing = std::sqrt(face_areas(A).sum() / o.samples);
  const Eigen::MatrixXd SA = sample_surface(A, spacing), SB = sample_surface(B, spacing);
  const TriangleTree ta(A), tb(B);
  const Directed ab = directed(tb, SA), ba = directed(ta, SB);
  m.chamfer_l1 = 0.5 * (ab.mean + ba.mean) / diag;
  m.chamfer_l2 = 0.5 * (ab.mean2 + ba.mean2) / (diag * diag);
  m.hausdorff = std::max(ab.max, ba.max) / diag;
  const Eigen::VectorXd ha = mean_curvature_half_density(a), hb = mean_curvature_half_density(b);
  m.willmore_a = ha.squaredNorm();
  m.willmore_b = hb.squaredNorm();
  if (al.same) {
    m.willmore_difference = (ha - hb).squaredNorm();
    m.relative_willmore = relative_willmore(hb, ha);
  }
  m.area_log_std_a = log_area_std(face_areas(a));
  m.area_log_std_b = log_area_std(face_areas(b));
  return m;
}

nlohmann::json to_json(const ShapeMetrics& m) {
  nlohmann::json j = {
      {"alignment", m.alignment},
      {"same_connectivity", m.same_connectivity},
      {"chamfer_l1", m.chamfer_l1},
      {"chamfer_l2", m.chamfer_l2},
      {"hausdorff", m.hausdorff},
      {"area_log_std_reference", m.area_log_std_a},
      {"area_log_std", m.area_log_std_b},
      {"scale_applied", m.scale},
      {"willmore_reference", m.willmore_a},
      {"willmore", m.willmore_b},
      {"note",
       "after centring, RMS-radius scaling and rigid alignment of B onto A; distances relative "
       "to A's bounding-box diagonal; CD-L1 = (mean NN A->B + B->A)/2, CD-L2 the squared "
       "variant / diag^2"}};
  if (m.same_connectivity) {
    j["relative_willmore"] = m.relative_willmore;
    j["willmore_difference"] = m.willmore_difference;
  }
  return j;
}

}  // namespace bonnet
