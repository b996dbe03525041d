#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

#include "../helpers.h"
#include "core/errors.h"
#include "flow_options.h"
#include "geometry/curvature.h"
#include "mesh/primitives.h"
#include "param/parameterize.h"
#include "recon/dirac.h"

using namespace bonnet;

namespace {
// Max vertex distance after the best similarity transform (Procrustes with scale), relative
// to the bounding-box diagonal of B.
double procrustes_error(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::RowVector3d ca = A.colwise().mean(), cb = B.colwise().mean();
  const Eigen::MatrixXd X = A.rowwise() - ca, Y = B.rowwise() - cb;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(X.transpose() * Y,
                                        Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  const double s = (svd.singularValues().asDiagonal() * D).trace() / X.squaredNorm();
  const Eigen::MatrixXd Z = s * X * R.transpose();
  const double diag = (B.colwise().maxCoeff() - B.colwise().minCoeff()).norm();
  return (Z - Y).rowwise().norm().maxCoeff() / diag;
}

Mesh ellipsoid() {
  Mesh m = icosphere(4);
  for (auto v : m.vertices()) {
    const auto p = m.point(v);
    m.set_point(v, {2.0 * p[0], p[1], 0.7 * p[2]});
  }
  return m;
}
// The upper half of an icosphere (faces with centroid z > 0): a disk of constant H.
Mesh hemisphere(int level) {
  const Mesh s = icosphere(level);
  const Eigen::MatrixXd V = vertex_matrix(s);
  const Eigen::MatrixXi F = face_matrix(s);
  std::vector<int> index(V.rows(), -1), kept;
  std::vector<Eigen::RowVector3i> faces;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (V(F(f, 0), 2) + V(F(f, 1), 2) + V(F(f, 2), 2) <= 0) continue;
    Eigen::RowVector3i g;
    for (int k = 0; k < 3; ++k) {
      int& i = index[F(f, k)];
      if (i < 0) {
        i = static_cast<int>(kept.size());
        kept.push_back(F(f, k));
      }
      g[k] = i;
    }
    faces.push_back(g);
  }
  Eigen::MatrixXd W(kept.size(), 3);
  for (size_t i = 0; i < kept.size(); ++i) W.row(i) = V.row(kept[i]);
  Eigen::MatrixXi G(faces.size(), 3);
  for (size_t f = 0; f < faces.size(); ++f) G.row(f) = faces[f];
  return mesh_from_matrices(W, G);
}
}  // namespace

TEST_CASE("dirac: a vanishing step reproduces the domain", "[recon]") {
  const Mesh m = ellipsoid();
  DiracOptions o;
  o.steps = 1;
  o.step_length = 1e-12;
  o.undo_worse_steps = false;  // r.W does not move: keep the step to compare it
  const DiracResult r =
      dirac_reconstruct(m, mean_curvature_half_density(m), test::resolved_for_own_target(o));
  REQUIRE(r.steps.size() == 1);
  CHECK(r.steps[0].eigen_residual < 1e-10);
  CHECK(procrustes_error(r.vertices, vertex_matrix(m)) < 1e-9);
}

TEST_CASE("dirac: an ellipsoid rebuilt from its conformal sphere and its h", "[recon]") {
  const Mesh m = ellipsoid();
  const Eigen::VectorXd h = mean_curvature_half_density(m);
  // Canonical Möbius centring first: the flow starts best from balanced areas.
  const Eigen::MatrixXd S = test::aligned_parameterization(m, "ellipsoid");
  const Mesh sphere = mesh_from_matrices(S, face_matrix(m));
  DiracOptions o;
  o.step_length = 1;
  o.target_area = face_areas(m).sum();
  const DiracResult r = dirac_reconstruct(sphere, h, test::resolved_for_own_target(o));
  REQUIRE(!r.steps.empty());
  CHECK(r.initial_relative_willmore > 0.4);
  CHECK(r.steps[0].relative_willmore < 0.03);  // one step, t = 1
  double best = 1;
  for (const auto& s : r.steps) best = std::min(best, s.relative_willmore);
  CHECK(best <= 0.01);
  CHECK(procrustes_error(r.vertices, vertex_matrix(m)) <= 0.01);
  CHECK(face_areas(mesh_from_matrices(r.vertices, face_matrix(m))).sum() == Approx(o.target_area));
  // The per-step report: no target areas here, so no area misfit; the unsmoothed error is the
  // flow's own (no averaging for a target of the domain's own tessellation); the first step
  // moves the sphere most.
  for (const auto& s : r.steps) {
    CHECK(std::isnan(s.area_log_std));
    CHECK(s.relative_willmore_faces == Approx(s.relative_willmore));
    CHECK(s.displacement > 0);
    CHECK(s.displacement <= r.steps[0].displacement);
  }
}

TEST_CASE("dirac: unset options are resolved in one place, and the flow takes no -1", "[recon]") {
  // Unsmoothed, ρ carries the face-to-face part of the error at full weight and a step of 0.5
  // moved the metric too far on the worst tooth (docs/notes.md): 0.25 there, 0.5 after the
  // averaging. A target from a tensor is compared after one round (two on a limb-free disk,
  // whose areas are then pinned twice the misfit), one of the domain's own tessellation
  // without.
  const Mesh m = ellipsoid();
  const Eigen::VectorXd h = mean_curvature_half_density(m);
  DiracTarget own;
  own.h = h;
  own.own_tessellation = true;
  own.closed = true;
  DiracTarget tensor = own;
  tensor.own_tessellation = false;
  tensor.face_areas = face_areas(m);
  const DiracOptions a = resolve_options({}, own), b = resolve_options({}, tensor);
  CHECK(a.curvature_smoothing == 0);
  CHECK(a.step_length == 0.25);
  CHECK(a.density_step == 0);  // the pin follows the step
  CHECK(a.target_area == 0);   // no target areas: the domain's area is kept
  CHECK(b.curvature_smoothing == 1);
  CHECK(b.step_length == 0.5);
  CHECK(b.density_step == 0);
  DiracTarget disk = tensor;
  disk.closed = false;
  const DiracOptions d = resolve_options({}, disk);
  CHECK(d.curvature_smoothing == 2);
  CHECK(d.step_length == 0.5);
  CHECK(d.density_step == 2);
  disk.compressed_share = 0.1;  // compressed parts: the sphere's rule
  const DiracOptions e = resolve_options({}, disk);
  CHECK(e.curvature_smoothing == 1);
  CHECK(e.density_step == 0);
  CHECK(b.target_area == Approx(face_areas(m).sum()));
  CHECK(b.target_face_areas.size() == static_cast<Eigen::Index>(m.n_faces()));
  DiracOptions given;
  given.curvature_smoothing = 1;
  given.step_length = 0.3;
  given.target_area = 2;
  const DiracOptions c = resolve_options(given, tensor);
  CHECK(c.curvature_smoothing == 1);
  CHECK(c.step_length == 0.3);
  CHECK(c.target_area == 2);
  DiracOptions one_step = a;
  one_step.steps = 1;
  const DiracResult r = dirac_reconstruct(m, h, one_step);
  CHECK(r.step_length == 0.25);
  REQUIRE(!r.steps.empty());
  CHECK(r.steps[0].step_length == r.step_length);
  CHECK_THROWS_AS(dirac_reconstruct(m, h, DiracOptions{}), InvalidInputError);
  one_step.step_length = -2;
  CHECK_THROWS_AS(dirac_reconstruct(m, h, one_step), InvalidInputError);
}

TEST_CASE("dirac: bad input", "[recon]") {
  const Mesh m = icosphere(2);
  CHECK_THROWS(dirac_reconstruct(m, Eigen::VectorXd::Zero(3), {}));
  DiracOptions o;
  o.max_inverse_iterations = 1;
  o.eigen_tolerance = 0;
  Eigen::VectorXd h = mean_curvature_half_density(m);
  h.head(40).array() += 3.0;  // far from the domain: one inverse iteration cannot converge
  // The ARPACK fallback gets its own restarts, so the starved inverse iteration is rescued...
  DiracResult r;
  CHECK_NOTHROW(r = dirac_reconstruct(m, h, test::resolved_for_own_target(o)));
  CHECK(std::any_of(r.steps.begin(), r.steps.end(),
                    [](const DiracStepReport& s) { return s.arpack_fallback; }));
  // ...while ARPACK itself held to one restart at a zero tolerance cannot converge.
  o.eigensolver = Eigensolver::kArpack;
  CHECK_THROWS_AS(dirac_reconstruct(m, h, test::resolved_for_own_target(o)), SolverError);
}

TEST_CASE("dirac: a hemisphere rebuilt from its disk map and its h (disk domains)", "[recon]") {
  // Regression: ρ's mean was removed on disks as on closed surfaces; for a cap of constant H
  // that is all of ρ, and the disk stayed flat (r.W/W 0.81 after 30 steps at 5k vertices).
  const Mesh cap = hemisphere(4);
  const Parameterization p = parameterize(cap, {}, "hemisphere");
  REQUIRE(p.domain == Domain::kDisk);
  const Mesh domain = mesh_from_matrices(p.uv, face_matrix(cap));
  DiracOptions o;
  o.target_area = face_areas(cap).sum();
  o.target_face_areas = face_areas(cap);
  const Eigen::VectorXd h = mean_curvature_half_density(cap);
  const DiracResult r = dirac_reconstruct(domain, h, test::resolved_for_own_target(o));
  const double pinned = procrustes_error(r.vertices, vertex_matrix(cap));
  WARN("hemisphere " << cap.n_vertices() << " v: r.W/W " << r.final_relative_willmore
                     << ", Procrustes " << pinned);
  CHECK(r.initial_relative_willmore > 0.99);
  CHECK(r.final_relative_willmore < 0.002);
  CHECK(pinned < 0.035);  // max vertex error, of the diagonal
  // The area misfit each step reports (std log(A/A*)) is what the pin lowers.
  REQUIRE(r.steps.size() > 1);
  CHECK(r.steps.front().area_log_std > 0);
  CHECK(r.steps.back().area_log_std < r.steps.front().area_log_std);
  // Without the area pin h alone leaves the disk's metric free: the cap comes out further off.
  o.density_weight = 0;
  const DiracResult free = dirac_reconstruct(domain, h, test::resolved_for_own_target(o));
  const double unpinned = procrustes_error(free.vertices, vertex_matrix(cap));
  WARN("hemisphere without the area pin: r.W/W " << free.final_relative_willmore << ", Procrustes "
                                                 << unpinned);
  CHECK(pinned < unpinned);
}

TEST_CASE("dirac: the smoothed comparison's step follows its gradient", "[recon]") {
  // The flow's smoothed error is |S(h* − h)|². S has eigenvalues down to about −½ (a face
  // against its three neighbours), so a step along S(h* − h) grows those modes; a step along
  // SᵀS(h* − h) cannot (docs/design.md#smoothed-comparison).
  const Mesh m = ellipsoid();  // uneven face areas: S is not symmetric
  const auto F = static_cast<Eigen::Index>(m.n_faces());
  std::mt19937 gen(7);
  std::normal_distribution<double> n01;
  Eigen::VectorXd x(F), z(F);
  for (Eigen::Index i = 0; i < F; ++i) x[i] = n01(gen), z[i] = n01(gen);
  for (int rounds : {1, 2}) {
    const double lhs = smooth_half_density(m, x, rounds).dot(z);
    const double rhs = x.dot(smooth_half_density_transpose(m, z, rounds));
    CHECK(std::abs(lhs - rhs) < 1e-10 * std::abs(lhs));
  }
  CHECK(smooth_half_density_transpose(m, z, 0) == z);
  // Power iteration on I − S: its largest eigenvalue is 1 − λ_min(S).
  Eigen::VectorXd v = x.normalized();
  double mu = 0;
  for (int it = 0; it < 300; ++it) {
    const Eigen::VectorXd w = v - smooth_half_density(m, v, 1);
    mu = v.dot(w);
    v = w.normalized();
  }
  WARN("smallest eigenvalue of one round of smoothing ≈ " << 1 - mu);
  CHECK(1 - mu < -0.3);
}

TEST_CASE("dirac: a stalled flow stiffens as --stiffening says", "[recon]") {
  // The ellipsoid from its sphere: a limb-free closed domain, so the flow starts stiff and,
  // once it stalls, may go on stiffer.
  const Mesh m = ellipsoid();
  const Eigen::VectorXd h = mean_curvature_half_density(m);
  const Mesh sphere =
      mesh_from_matrices(test::aligned_parameterization(m, "ellipsoid"), face_matrix(m));
  DiracOptions o;
  o.steps = 40;
  o.tolerance = 0.05;  // stall early, to reach the stiffened steps in a few steps
  o.target_area = face_areas(m).sum();
  const auto run = [&](Stiffening s, const Eigen::VectorXd& target_areas) {
    o.stiffening = s;
    o.target_face_areas = target_areas;
    return dirac_reconstruct(sphere, h, test::resolved_for_own_target(o));
  };
  const auto stiffened = [](const DiracStepReport& s, const DiracResult& r) {
    return s.regularization > r.steps.front().regularization;
  };
  const auto count_stiffened = [&](const DiracResult& r) {
    return std::count_if(r.steps.begin(), r.steps.end(),
                         [&](const auto& s) { return stiffened(s, r); });
  };
  const Eigen::VectorXd areas = face_areas(m);
  const DiracResult off = run(Stiffening::kOff, areas), always = run(Stiffening::kAlways, areas);
  CHECK(count_stiffened(off) == 0);
  REQUIRE(count_stiffened(always) > 0);
  // Toward the ellipsoid's own areas the stiffened steps bring the metric closer: the guard
  // keeps them all.
  const DiracResult kept = run(Stiffening::kAreaGuarded, areas);
  CHECK(kept.steps.size() == always.steps.size());
  CHECK(kept.final_relative_willmore == always.final_relative_willmore);
  for (const auto& s : kept.steps)
    if (stiffened(s, kept)) CHECK(s.accepted);
  // Toward the sphere's areas (a metric the ellipsoid does not have) every step moves the
  // metric away: the first stiffened step is undone and ends the flow where `off` ends.
  const DiracResult stopped = run(Stiffening::kAreaGuarded, face_areas(sphere));
  REQUIRE(count_stiffened(stopped) == 1);
  CHECK_FALSE(stopped.steps.back().accepted);
  CHECK(stopped.steps.back().relative_willmore < off.final_relative_willmore);  // r.W fell
  CHECK(stopped.steps.back().area_log_std > stopped.steps[stopped.steps.size() - 2].area_log_std);
  CHECK(stopped.final_relative_willmore == off.final_relative_willmore);
}

TEST_CASE("dirac: a second halving only where the two rejected tries predict a gain", "[recon]") {
  // f(s) = 1 − 0.2 s + 0.5 s²: both tries (s = 1/2, 1) above f(0), its minimum 2 % below at s =
  // 0.2.
  const auto f = [](double s) { return 1 - 0.2 * s + 0.5 * s * s; };
  CHECK(predicted_step_gain(1, f(1), f(0.5)) == Approx(0.02).epsilon(1e-12));
  // Armadillo's last three tries at 10k (r.W/W 0.4383, then 0.5361 at t, 0.4615 at t/2): the
  // model's best is under 0.02 % (the quarter step, tried before, was rejected too).
  CHECK(predicted_step_gain(0.4383, 0.5361, 0.4615) < 2e-4);
  CHECK(predicted_step_gain(1, 1.5, 1.2) == 0);         // ascends at 0 (g > 0)
  CHECK(predicted_step_gain(0.58, 0.94, 2.36) == 0);    // concave through the tries: no minimum
  CHECK(std::isinf(predicted_step_gain(1, NAN, 1.1)));  // a non-finite try: no model, retry
}
