#include "param/mobius.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <nanoflann.hpp>

#include "core/errors.h"
#include "geometry/triangle_tree.h"
#include "mesh/primitives.h"

namespace bonnet {

namespace {

using cd = std::complex<double>;

// Normalized face centres on the sphere (or plain centres in the disk), #F x 3.
Eigen::MatrixXd face_centres(const Mesh& mesh, const Eigen::MatrixXd& X, bool normalize) {
  Eigen::MatrixXd C(mesh.n_faces(), 3);
  for (auto f : mesh.faces()) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (auto v : mesh.fv_range(f)) c += X.row(v.idx()).transpose();
    c /= 3.0;
    if (normalize) c.normalize();
    C.row(f.idx()) = c.transpose();
  }
  return C;
}

Eigen::VectorXd normalized_weights(const Mesh& mesh, const Eigen::VectorXd& w) {
  if (w.size() != static_cast<Eigen::Index>(mesh.n_faces()))
    throw InvalidInputError("centering: face weights do not match the face count");
  if (!(w.minCoeff() >= 0) || !(w.sum() > 0))
    throw InvalidInputError("centering: face weights must be non-negative with a positive sum");
  return w / w.sum();
}

// Homogeneous coordinates [p : q] of a point of the unit sphere under stereographic projection
// from the north pole (z = p/q), picking the form that is well conditioned at that point.
std::array<cd, 2> homogeneous(const Eigen::Vector3d& x) {
  if (x[2] <= 0) return {cd(x[0], x[1]), cd(1 - x[2], 0)};
  return {cd(1 + x[2], 0), cd(x[0], -x[1])};
}

Eigen::Vector3d from_homogeneous(const std::array<cd, 2>& h) {
  const cd zw = h[0] * std::conj(h[1]);
  const double a = std::norm(h[0]), b = std::norm(h[1]);
  return Eigen::Vector3d(2 * zw.real(), 2 * zw.imag(), a - b) / (a + b);
}

using Mat2c = Eigen::Matrix<cd, 2, 2>;

// The Möbius matrix sending P1 -> 0, P2 -> 1, P3 -> ∞ (cross-ratio form).
Mat2c to_standard(const std::array<std::array<cd, 2>, 3>& P) {
  auto det = [](const std::array<cd, 2>& a, const std::array<cd, 2>& b) {
    return a[0] * b[1] - a[1] * b[0];
  };
  const cd d23 = det(P[1], P[2]), d21 = det(P[1], P[0]);
  Mat2c M;
  M << d23 * P[0][1], -d23 * P[0][0], d21 * P[2][1], -d21 * P[2][0];
  return M;
}

}  // namespace

namespace {

// The iteration both centerings share: μ = Σ m_T c_T over the face centres C (normalized to the
// sphere when `on_sphere`), stop below the tolerance, otherwise `step(C, m, μ)` moves X and
// leaves in C the face centres of the moved X.
template <class Step>
CenteringReport centering_loop(const Mesh& mesh, Eigen::MatrixXd& X,
                               const Eigen::VectorXd& face_weights, const CenteringOptions& options,
                               bool on_sphere, const char* what, const Step& step) {
  const Eigen::VectorXd m = normalized_weights(mesh, face_weights);
  CenteringReport r;
  Eigen::MatrixXd C = face_centres(mesh, X, on_sphere);
  for (int it = 0;; ++it) {
    const Eigen::Vector3d mu = C.transpose() * m;
    if (it == 0) r.initial_mu = mu.norm();
    r.final_mu = mu.norm();
    r.iterations = it;
    if (mu.norm() < options.tolerance) return r;
    if (it == options.max_iterations)
      throw SolverError(std::string(what) + " did not converge: |μ| = " +
                        std::to_string(mu.norm()) + " after " + std::to_string(it) + " iterations");
    if (!step(C, m, mu)) return r;
  }
}

}  // namespace

CenteringReport center_sphere(const Mesh& mesh, Eigen::MatrixXd& S,
                              const Eigen::VectorXd& face_weights,
                              const CenteringOptions& options) {
  return centering_loop(
      mesh, S, face_weights, options, true, "Möbius centering",
      [&](Eigen::MatrixXd& C, const Eigen::VectorXd& m, const Eigen::Vector3d& mu) {
        Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
        for (Eigen::Index f = 0; f < C.rows(); ++f) {
          const Eigen::Vector3d c = C.row(f).transpose();
          D += 2 * m[f] * (Eigen::Matrix3d::Identity() - c * c.transpose());
        }
        Eigen::Vector3d c = -(D.transpose() * D).ldlt().solve(D.transpose() * mu);
        const double len = c.norm();
        if (!(len > 0)) return false;
        c *= std::tanh(std::min(len, 2.0)) / len;
        // Backtracking: a step that does not lower |μ| is shortened (the weights can sit on
        // faces the map compressed a millionfold, where the linearization is poor).
        Eigen::MatrixXd T(S.rows(), 3), CT;
        for (int tries = 0;; ++tries) {
          const double c2 = c.squaredNorm();
          for (Eigen::Index i = 0; i < S.rows(); ++i) {
            const Eigen::Vector3d p = S.row(i).transpose() + c;
            T.row(i) = ((1 - c2) * p / p.squaredNorm() + c).normalized().transpose();
          }
          CT = face_centres(mesh, T, true);
          const Eigen::Vector3d next = CT.transpose() * m;
          if (next.norm() < mu.norm() || tries == 20) break;
          c *= 0.5;
        }
        S = std::move(T);
        C = std::move(CT);
        return true;
      });
}

CenteringReport center_disk(const Mesh& mesh, Eigen::MatrixXd& D,
                            const Eigen::VectorXd& face_weights, const CenteringOptions& options) {
  const auto step = [&](Eigen::MatrixXd& C, const Eigen::VectorXd&, const Eigen::Vector3d& mu) {
    // Moving a to the current centroid is a Newton-like step (the automorphism's derivative at
    // 0 is ≈ identity for small a); damped so that |a| stays well inside.
    cd a(mu[0], mu[1]);
    if (std::abs(a) > 0.5) a *= 0.5 / std::abs(a);
    for (Eigen::Index i = 0; i < D.rows(); ++i) {
      const cd z(D(i, 0), D(i, 1));
      cd w = (z - a) / (1.0 - std::conj(a) * z);
      if (std::abs(std::abs(z) - 1) < 1e-12) w /= std::abs(w);  // keep the circle exact
      D(i, 0) = w.real();
      D(i, 1) = w.imag();
    }
    C = face_centres(mesh, D, false);
    return true;
  };
  return centering_loop(mesh, D, face_weights, options, false, "disk centering", step);
}

MomentFrame moment_frame(const Mesh& mesh, const Eigen::MatrixXd& X,
                         const Eigen::VectorXd& face_weights, bool sphere) {
  const Eigen::VectorXd m = normalized_weights(mesh, face_weights);
  Eigen::MatrixXd C = face_centres(mesh, X, sphere);
  if (!sphere) C.col(2).setZero();
  const Eigen::Matrix3d M = C.transpose() * m.asDiagonal() * C;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);  // ascending
  MomentFrame r;
  for (int k = 0; k < 3; ++k) {
    r.eigenvalues[k] = eig.eigenvalues()[2 - k];
    r.R.row(k) = eig.eigenvectors().col(2 - k).transpose();
  }
  // Σ m_T (ĉ_T·e)³ along row k of R.
  auto third_moment = [&](int k) {
    return m.dot((C * r.R.row(k).transpose()).array().cube().matrix());
  };
  auto flip = [&](int k) {
    r.R.row(k) *= -1;
    r.third_moments[k] *= -1;
  };
  // Row k turned so that its third moment is >= 0.
  auto sign_by_third_moment = [&](int k) {
    r.third_moments[k] = third_moment(k);
    if (r.third_moments[k] < 0) flip(k);
  };
  if (!sphere) {
    // In the plane: the largest axis, signed; the second follows as z × e1, the third is z
    // (its eigenvalue 0), so only the first sign is free.
    Eigen::Vector3d e1 = r.R.row(0).transpose();
    e1.z() = 0;
    r.R.row(0) = e1.normalized().transpose();
    sign_by_third_moment(0);
    r.R.row(1) = Eigen::Vector3d(-r.R(0, 1), r.R(0, 0), 0).transpose();
    r.R.row(2) = Eigen::Vector3d::UnitZ().transpose();
    r.eigenvalues[2] = 0;
    r.third_moments[1] = third_moment(1);
    return r;
  }
  for (int k = 0; k < 3; ++k) sign_by_third_moment(k);
  if (r.R.determinant() < 0) {
    // A rotation, not a reflection: give up the sign that is least determined.
    Eigen::Index k = 0;
    r.third_moments.minCoeff(&k);
    flip(static_cast<int>(k));
  }
  return r;
}

std::array<Eigen::Vector3d, 3> sphere_landmark_targets() {
  const double s = std::sqrt(3.0) / 2;
  return {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-0.5, s, 0), Eigen::Vector3d(-0.5, -s, 0)};
}

void align_sphere_landmarks(Eigen::MatrixXd& S, const std::array<int, 3>& l,
                            const std::array<Eigen::Vector3d, 3>& targets) {
  for (int k = 0; k < 3; ++k)
    if (l[k] < 0 || l[k] >= S.rows())
      throw InvalidInputError("landmark vertex " + std::to_string(l[k]) + " out of range");
  if (l[0] == l[1] || l[1] == l[2] || l[0] == l[2])
    throw InvalidInputError("landmarks must be three distinct vertices");
  std::array<std::array<cd, 2>, 3> P, Q;
  for (int k = 0; k < 3; ++k) {
    P[k] = homogeneous(S.row(l[k]).transpose());
    Q[k] = homogeneous(targets[k]);
  }
  const Mat2c M = to_standard(Q).inverse() * to_standard(P);
  for (Eigen::Index i = 0; i < S.rows(); ++i) {
    const auto h = homogeneous(S.row(i).transpose());
    const Eigen::Matrix<cd, 2, 1> v = M * Eigen::Matrix<cd, 2, 1>(h[0], h[1]);
    S.row(i) = from_homogeneous({v[0], v[1]}).normalized().transpose();
  }
  for (int k = 0; k < 3; ++k) S.row(l[k]) = targets[k].normalized().transpose();  // exact
}

void align_disk_landmarks(Eigen::MatrixXd& D, int first, int second) {
  if (first < 0 || second < 0 || first >= D.rows() || second >= D.rows() || first == second)
    throw InvalidInputError("disk landmarks must be two distinct vertices in range");
  const cd a(D(first, 0), D(first, 1));
  if (!(std::abs(a) < 1 - 1e-12))
    throw InvalidInputError("the first disk landmark lies on the boundary circle");
  auto f0 = [&](const cd& z) { return (z - a) / (1.0 - std::conj(a) * z); };
  const cd z2 = f0(cd(D(second, 0), D(second, 1)));
  if (std::abs(z2) == 0)
    throw InvalidInputError("the two disk landmarks coincide in the parameterization");
  const cd rot = std::conj(z2) / std::abs(z2);  // e^{−i arg z2}
  for (Eigen::Index i = 0; i < D.rows(); ++i) {
    const cd z(D(i, 0), D(i, 1));
    cd w = rot * f0(z);
    if (std::abs(std::abs(z) - 1) < 1e-12) w /= std::abs(w);
    D(i, 0) = w.real();
    D(i, 1) = w.imag();
    D(i, 2) = 0;
  }
  D(first, 0) = D(first, 1) = 0;
  D(second, 1) = 0;
}

namespace {

// Values of a per-face function at unit directions: the face whose flat triangle is closest.
Eigen::VectorXd sample_on_directions(const Mesh& mesh, const Eigen::MatrixXd& S,
                                     const Eigen::VectorXd& f, const Eigen::MatrixXd& dirs) {
  const TriangleTree tree(S, face_matrix(mesh));
  Eigen::VectorXd out(dirs.rows());
  for (Eigen::Index k = 0; k < dirs.rows(); ++k)
    out[k] = f[tree.closest(dirs.row(k).transpose()).face];
  return out;
}

double correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::ArrayXd x = a.array() - a.mean(), y = b.array() - b.mean();
  const double d = std::sqrt((x * x).sum() * (y * y).sum());
  return d > 0 ? (x * y).sum() / d : 0;
}

}  // namespace

Eigen::Matrix3d register_rotation(const Mesh& mesh, const Eigen::MatrixXd& S,
                                  const Eigen::VectorXd& f, const Mesh& ref_mesh,
                                  const Eigen::MatrixXd& ref_S, const Eigen::VectorXd& ref_f,
                                  double* score) {
  // Both functions sampled densely (10242 directions); the score reads the reference on fewer
  // (162 for the coarse search, 642 while the fields are smoothed over 0.15 rad or more, 2562
  // after) and the moving function at the nearest dense sample.
  using Matrix3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const Matrix3 dense = vertex_matrix(icosphere(5));
  const Eigen::MatrixXd fine_probes = vertex_matrix(icosphere(4)),
                        mid_probes = vertex_matrix(icosphere(3)),
                        coarse_probes = vertex_matrix(icosphere(2));
  const Eigen::VectorXd h = sample_on_directions(mesh, S, f, dense);
  const Eigen::VectorXd ref_dense = sample_on_directions(ref_mesh, ref_S, ref_f, dense);
  using KD = nanoflann::KDTreeEigenMatrixAdaptor<Matrix3>;
  KD kd(3, std::cref(dense), 10);
  kd.index->buildIndex();
  auto nearest = [&](const Eigen::Vector3d& q) {
    KD::IndexType idx;
    double d2;
    kd.query(q.data(), 1, &idx, &d2);
    return static_cast<Eigen::Index>(idx);
  };
  // A field of fine folds correlates with itself only within a fraction of a fold's width, so
  // a search over 3000 rotations (about 17° apart) on the raw values lands in a wrong basin
  // even for the same surface sampled again. The search therefore runs on the fields
  // smoothed at a width sigma (radians) and is refined while sigma shrinks to 0: weights
  // exp(−(d/σ)²) over the cap d < 0.75σ (d the chord, close to the angle), normalized per
  // direction and shared by both fields.
  auto smoother = [&](double sigma) {
    std::vector<Eigen::Triplet<double>> w;
    const double chord = 2 * std::sin(std::min(M_PI / 2, 0.75 * sigma));
    nanoflann::SearchParams unsorted;
    unsorted.sorted = false;
    std::vector<std::pair<KD::IndexType, double>> found;
    for (Eigen::Index k = 0; k < dense.rows(); ++k) {
      found.clear();
      kd.index->radiusSearch(dense.row(k).data(), chord * chord, found, unsorted);
      const size_t row = w.size();
      double total = 0;
      for (const auto& [j, d2] : found) {
        w.emplace_back(k, static_cast<Eigen::Index>(j), std::exp(-d2 / (sigma * sigma)));
        total += w.back().value();
      }
      for (size_t q = row; q < w.size(); ++q)
        w[q] = Eigen::Triplet<double>(w[q].row(), w[q].col(), w[q].value() / total);
    }
    Eigen::SparseMatrix<double, Eigen::RowMajor> W(dense.rows(), dense.rows());
    W.setFromTriplets(w.begin(), w.end());
    return W;
  };
  auto at = [&](const Eigen::VectorXd& v, const Eigen::MatrixXd& dirs) {
    Eigen::VectorXd out(dirs.rows());
    for (Eigen::Index k = 0; k < dirs.rows(); ++k) out[k] = v[nearest(dirs.row(k).transpose())];
    return out;
  };

  // score(R): correlation of ref(d) with f(Rᵀd), i.e. of the reference with R·S.
  auto evaluate_on = [&](const Eigen::Matrix3d& R, const Eigen::MatrixXd& dirs,
                         const Eigen::VectorXd& ref, const Eigen::VectorXd& moving) {
    Eigen::VectorXd v(dirs.rows());
    for (Eigen::Index k = 0; k < dirs.rows(); ++k)
      v[k] = moving[nearest(R.transpose() * dirs.row(k).transpose())];
    return correlation(ref, v);
  };
  std::mt19937 gen(12345);
  std::normal_distribution<double> n01;
  auto random_rotation = [&] {
    Eigen::Quaterniond q(n01(gen), n01(gen), n01(gen), n01(gen));
    return q.normalized().toRotationMatrix();
  };
  constexpr double sigmas[] = {0.3, 0.15, 0.075, 0};
  Eigen::SparseMatrix<double, Eigen::RowMajor> W = smoother(sigmas[0]);
  const Eigen::VectorXd ref_smooth = W * ref_dense;
  Eigen::VectorXd moving = W * h;
  // Coarse search on 162 directions; its 16 best candidates are scored again on 642, so a
  // coarse near-tie cannot pick the wrong basin.
  const Eigen::VectorXd coarse_g = at(ref_smooth, coarse_probes);
  const Eigen::MatrixXd* probes = &mid_probes;
  Eigen::VectorXd g = at(ref_smooth, *probes);
  std::vector<std::pair<double, Eigen::Matrix3d>> candidates;
  candidates.emplace_back(evaluate_on(Eigen::Matrix3d::Identity(), coarse_probes, coarse_g, moving),
                          Eigen::Matrix3d::Identity());
  for (int t = 0; t < 3000; ++t) {
    const Eigen::Matrix3d R = random_rotation();
    candidates.emplace_back(evaluate_on(R, coarse_probes, coarse_g, moving), R);
  }
  const size_t keep = std::min<size_t>(16, candidates.size());
  std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(keep),
                    candidates.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  Eigen::Matrix3d best = candidates[0].second;
  double best_score = -std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < keep; ++c) {
    const double s = evaluate_on(candidates[c].second, *probes, g, moving);
    if (s > best_score) {
      best_score = s;
      best = candidates[c].second;
    }
  }
  // Local refinement at each width: random small rotations with a shrinking angle, down to a
  // tenth of the width (the raw field: 1e-3 rad, well inside the dense samples' 2° spacing).
  for (size_t level = 0; level < std::size(sigmas); ++level) {
    if (level > 0) {
      probes = sigmas[level] >= 0.15 ? &mid_probes : &fine_probes;
      if (sigmas[level] > 0) W = smoother(sigmas[level]);
      g = at(sigmas[level] > 0 ? Eigen::VectorXd(W * ref_dense) : ref_dense, *probes);
      moving = sigmas[level] > 0 ? Eigen::VectorXd(W * h) : h;
      best_score = evaluate_on(best, *probes, g, moving);
    }
    const double start = level == 0 ? 0.1 : std::max(0.5 * sigmas[level - 1], 0.02);
    for (double angle = start; angle > (sigmas[level] > 0 ? 0.1 * sigmas[level] : 1e-3);
         angle *= 0.7)
      for (int t = 0; t < 30; ++t) {
        Eigen::Vector3d axis(n01(gen), n01(gen), n01(gen));
        const Eigen::Matrix3d R =
            Eigen::AngleAxisd(angle * n01(gen), axis.normalized()).toRotationMatrix() * best;
        const double s = evaluate_on(R, *probes, g, moving);
        if (s > best_score) {
          best_score = s;
          best = R;
        }
      }
  }
  if (score) *score = best_score;
  return best;
}

double register_disk_rotation(const Mesh& mesh, const Eigen::MatrixXd& D, const Eigen::VectorXd& f,
                              const Mesh& ref_mesh, const Eigen::MatrixXd& ref_D,
                              const Eigen::VectorXd& ref_f, double* score) {
  constexpr int kRings = 32, kAngles = 720;
  // Ring k at the radius splitting the disk into equal-area annuli (and inside 0.98, where
  // both maps have triangles), so every grid point stands for the same area.
  Eigen::MatrixXd grid(kRings * kAngles, 3);
  for (int k = 0; k < kRings; ++k) {
    const double r = 0.98 * std::sqrt((k + 0.5) / kRings);
    for (int a = 0; a < kAngles; ++a) {
      const double t = 2 * M_PI * a / kAngles;
      grid.row(k * kAngles + a) << r * std::cos(t), r * std::sin(t), 0;
    }
  }
  const Eigen::VectorXd g = sample_on_directions(ref_mesh, ref_D, ref_f, grid);
  const Eigen::VectorXd h = sample_on_directions(mesh, D, f, grid);
  // R(θ)·D shows at angle a the value f had at a − j (θ = j steps).
  Eigen::VectorXd v(grid.rows());
  int best_j = 0;
  double best = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < kAngles; ++j) {
    for (int k = 0; k < kRings; ++k)
      for (int a = 0; a < kAngles; ++a)
        v[k * kAngles + a] = h[k * kAngles + (a - j + kAngles) % kAngles];
    const double s = correlation(g, v);
    if (s > best) best = s, best_j = j;
  }
  if (score) *score = best;
  return 2 * M_PI * best_j / kAngles;
}

}  // namespace bonnet
