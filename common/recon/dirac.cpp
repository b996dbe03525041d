#include "recon/dirac.h"

#include <chrono>
#include <cmath>

#include <Eigen/Sparse>

#include "core/errors.h"
#include "geometry/curvature.h"
#include "geometry/laplacian.h"
#include "geometry/quaternion.h"
#include "linalg/cholesky.h"
#include "linalg/eigen.h"
#include "mesh/topology.h"

namespace bonnet {

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Trip = Eigen::Triplet<double>;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// All 16 entries, zeros included: the sparsity pattern must depend on the connectivity only,
// because the symbolic factorization is reused across steps (a flat disk has H = 0 at the
// first step and not at the second).
void add_block(std::vector<Trip>& t, int i, int j, const Eigen::Matrix4d& B) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t.emplace_back(4 * i + r, 4 * j + c, B(r, c));
}

Eigen::Vector3d edge_vector(const Mesh& mesh, HalfedgeHandle h) {
  return to_eigen(mesh.point(mesh.to_vertex_handle(h))) -
         to_eigen(mesh.point(mesh.from_vertex_handle(h)));
}

// E_ij of the half-edge h (in face i): 2H_e + the edge vector of h.
Quaternion edge_quaternion(const Mesh& mesh, HalfedgeHandle h, const Eigen::VectorXd& He) {
  const Eigen::Vector3d e = edge_vector(mesh, h);
  return {2 * He[mesh.edge_handle(h).idx()], e[0], e[1], e[2]};
}

Quaternion block(const Eigen::VectorXd& x, int i) {
  return Quaternion::from_vector(x.segment<4>(4 * i));
}

// ---------------------------------------------------------------- face operator

// D_f − diag(ρ) (4F x 4F; symmetric on closed meshes).
SpMat face_dirac(const Mesh& mesh, const Eigen::VectorXd& He, const Eigen::VectorXd& rho) {
  std::vector<Trip> t;
  t.reserve(mesh.n_faces() * 4 * 16);
  for (auto f : mesh.faces()) {
    double Hi = 0;
    for (auto h : mesh.fh_range(f)) {
      Hi += He[mesh.edge_handle(h).idx()];
      const FaceHandle j = mesh.face_handle(mesh.opposite_halfedge_handle(h));
      // A boundary edge couples the face to itself, so that constants stay in the kernel
      // (the face's edges still close up); this block is not symmetric, D̂ᵀD̂ is.
      add_block(t, f.idx(), j.is_valid() ? j.idx() : f.idx(),
                0.5 * left_matrix(edge_quaternion(mesh, h, He)));
    }
    add_block(t, f.idx(), f.idx(), -(Hi + rho[f.idx()]) * Eigen::Matrix4d::Identity());
  }
  SpMat D(4 * mesh.n_faces(), 4 * mesh.n_faces());
  D.setFromTriplets(t.begin(), t.end());
  return D;
}

// Face-graph Laplacian ⊗ I₄ with dual-edge-length weights |e|(cot α + cot β)/2, clamped ≥ 0.
SpMat face_regularizer(const Mesh& mesh) {
  const Eigen::VectorXd w = cotan_weights(mesh);
  std::vector<Trip> t;
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const double we = std::max(0.0, w[e.idx()] * mesh.calc_edge_length(e));
    const int i = mesh.face_handle(mesh.halfedge_handle(e, 0)).idx();
    const int j = mesh.face_handle(mesh.halfedge_handle(e, 1)).idx();
    for (int k = 0; k < 4; ++k) {
      t.emplace_back(4 * i + k, 4 * i + k, we);
      t.emplace_back(4 * j + k, 4 * j + k, we);
      t.emplace_back(4 * i + k, 4 * j + k, -we);
      t.emplace_back(4 * j + k, 4 * i + k, -we);
    }
  }
  SpMat R(4 * mesh.n_faces(), 4 * mesh.n_faces());
  R.setFromTriplets(t.begin(), t.end());
  return R;
}

// New edge vectors from per-face φ: the two faces' estimates of each edge, averaged.
Eigen::MatrixXd face_edges(const Mesh& mesh, const Eigen::VectorXd& phi,
                           const Eigen::VectorXd& He) {
  Eigen::MatrixXd target(mesh.n_edges(), 3);
  for (auto e : mesh.edges()) {
    const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
    const FaceHandle fi = mesh.face_handle(h0), fj = mesh.face_handle(h1);
    if (!fi.is_valid() || !fj.is_valid()) {
      // Boundary edge: only its own face sees it.
      const auto h = fi.is_valid() ? h0 : h1;
      const Quaternion p = block(phi, mesh.face_handle(h).idx());
      const Eigen::Vector3d v = (p.conj() * Quaternion::imaginary(edge_vector(mesh, h)) * p).im();
      target.row(e.idx()) = (fi.is_valid() ? v : Eigen::Vector3d(-v)).transpose();
      continue;
    }
    const Quaternion pi = block(phi, fi.idx()), pj = block(phi, fj.idx());
    const Eigen::Vector3d from_i = (pi.conj() * edge_quaternion(mesh, h0, He) * pj).im();
    const Eigen::Vector3d from_j = (pj.conj() * edge_quaternion(mesh, h1, He) * pi).im();
    target.row(e.idx()) = (0.5 * (from_i - from_j)).transpose();
  }
  return target;
}

// ---------------------------------------------------------------- vertex operator

// Crane et al. 2011: the Hermitian 4V x 4V matrix of D − ρ, ρ per face (a function).
SpMat vertex_dirac(const Mesh& mesh, const Eigen::VectorXd& rho) {
  std::vector<Trip> t;
  t.reserve(mesh.n_faces() * 9 * 16);
  for (auto f : mesh.faces()) {
    VertexHandle v[3];
    Eigen::Vector3d p[3];
    int k = 0;
    for (auto w : mesh.fv_range(f)) {
      v[k] = w;
      p[k++] = to_eigen(mesh.point(w));
    }
    const double A = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    const double r = rho[f.idx()];
    Quaternion e[3];  // edge opposite corner a, counter-clockwise
    for (int a = 0; a < 3; ++a) e[a] = Quaternion::imaginary(p[(a + 2) % 3] - p[(a + 1) % 3]);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const Quaternion q = (-1.0 / (4 * A)) * (e[a] * e[b]) + (r / 6.0) * (e[b] - e[a]) +
                             Quaternion::real(A * r * r / 9.0);
        add_block(t, v[a].idx(), v[b].idx(), left_matrix(q));
      }
  }
  SpMat E(4 * mesh.n_vertices(), 4 * mesh.n_vertices());
  E.setFromTriplets(t.begin(), t.end());
  return E;
}

// ---------------------------------------------------------------- shared

struct Solvers {
  SparseCholesky eigen{"dirac: eigen solve"};
  bool analyzed = false;
  SparseCholesky density{"dirac: density solve"};
  bool density_analyzed = false;
};

EigenPair solve(const SpMat& E, const Eigen::VectorXd& m, const Eigen::VectorXd& start,
                Solvers& solvers, const DiracOptions& o, DiracStepReport& rep) {
  InverseIteration it;
  it.max_iterations = o.max_inverse_iterations;
  it.tolerance = o.eigen_tolerance;
  EigenPair s = smallest_eigenpair(E, m, start, solvers.eigen, solvers.analyzed, it, "dirac");
  rep.eigenvalue = s.value;
  rep.eigen_residual = s.residual;
  rep.inverse_iterations = s.iterations;
  rep.factorization_seconds = s.factorization_seconds;
  rep.solve_seconds = s.solve_seconds;
  return s;
}

// What a step moves toward. On a disk the constant part of ρ is the cap's bending and stays
// (removing it, as on closed surfaces, left a hemisphere flat); and since h and the conformal
// class leave a disk's shape free (docs/design.md#disks), its target face areas pin |φ|.
struct StepTarget {
  const Eigen::VectorXd& h;
  bool closed = true;
  Eigen::VectorXd areas;  ///< #F: pin |φ| to these (disks, face operator, w > 0), else empty
};

// On a disk: the φ near `phi` whose modulus makes the face areas t of the way to the target,
// (E + w M/F) φ = (w M/F) s∘φ/|φ| with s = (A*/A)^{t/4} (area scales as |φ|⁴), a few
// alternations (docs/design.md#disks).
Eigen::VectorXd pin_density(const SpMat& E, const Eigen::VectorXd& m, const Eigen::VectorXd& A,
                            const Eigen::VectorXd& target_areas, double t, Eigen::VectorXd phi,
                            const DiracOptions& o, Solvers& solvers) {
  const auto F = A.size();
  const Eigen::VectorXd goal = target_areas * (A.sum() / target_areas.sum());
  const Eigen::ArrayXd scale = (goal.array() / A.array()).pow(0.25 * t);
  const double w = o.density_weight / static_cast<double>(F);
  SpMat K = E;
  for (Eigen::Index i = 0; i < 4 * F; ++i) K.coeffRef(i, i) += w * m[i];
  if (!solvers.density_analyzed) {
    solvers.density.compute(K);
    solvers.density_analyzed = true;
  } else {
    solvers.density.factorize(K);
  }
  for (int k = 0; k < o.density_iterations; ++k) {
    Eigen::VectorXd rhs(4 * F);
    for (Eigen::Index i = 0; i < F; ++i) {
      const Eigen::Vector4d q = phi.segment<4>(4 * i);
      const double n = q.norm();
      rhs.segment<4>(4 * i) =
          w * m[4 * i] * scale[i] * (n > 0 ? Eigen::Vector4d(q / n) : Eigen::Vector4d::UnitX());
    }
    phi = solvers.density.solve(rhs);
  }
  return phi;
}

// One flow step of length t from `mesh`: the new positions (not yet normalized).
Eigen::MatrixXd spin_step(const Mesh& mesh, const StepTarget& target, double t, double c,
                          const DiracOptions& o, Solvers& solvers, DiracStepReport& rep) {
  auto t0 = Clock::now();
  const Eigen::VectorXd He = edge_mean_curvature(mesh);
  const Eigen::VectorXd A = face_areas(mesh);
  const Eigen::VectorXd h = mean_curvature_half_density(mesh);
  Eigen::MatrixXd edges;
  if (o.op == SpinOperator::kFace) {
    const int F = static_cast<int>(mesh.n_faces());
    Eigen::VectorXd rho = t * (target.h - h).cwiseProduct(A.cwiseSqrt());
    if (target.closed) rho -= (rho.sum() / A.sum()) * A;
    const SpMat D = face_dirac(mesh, He, rho);
    double max_edge = 0;
    for (auto e : mesh.edges()) max_edge = std::max(max_edge, mesh.calc_edge_length(e));
    const SpMat E = SpMat(D.transpose() * D) + (c * max_edge) * face_regularizer(mesh);
    Eigen::VectorXd m(4 * F), start = Eigen::VectorXd::Zero(4 * F);
    for (int i = 0; i < F; ++i) {
      m.segment<4>(4 * i).setConstant(A[i]);
      start[4 * i] = 1;
    }
    rep.assembly_seconds = seconds_since(t0);
    Eigen::VectorXd phi = solve(E, m, start, solvers, o, rep).vector;
    if (target.areas.size() > 0) {
      const auto t1 = Clock::now();
      phi = pin_density(E, m, A, target.areas, t, std::move(phi), o, solvers);
      rep.density_seconds = seconds_since(t1);
    }
    edges = face_edges(mesh, phi, He);
  } else {
    const int V = static_cast<int>(mesh.n_vertices());
    // ρ as a function: the half-density change divided by √A; on closed domains mean removed
    // (Σ ρ A = 0), as for the face operator.
    Eigen::VectorXd rho = t * (target.h - h).cwiseQuotient(A.cwiseSqrt());
    if (target.closed) rho.array() -= rho.dot(A) / A.sum();
    const SpMat Dv = vertex_dirac(mesh, rho);
    const SpMat E = Dv.transpose() * Dv;  // smallest |eigenvalue| of Dv, positive semi-definite
    Eigen::VectorXd m = Eigen::VectorXd::Ones(4 * V), start = Eigen::VectorXd::Zero(4 * V);
    for (int i = 0; i < V; ++i) start[4 * i] = 1;
    rep.assembly_seconds = seconds_since(t0);
    const EigenPair s = solve(E, m, start, solvers, o, rep);
    edges = vertex_spin_edges(mesh, s.vector);
  }
  t0 = Clock::now();
  Eigen::MatrixXd X = integrate_edge_vectors(mesh, edges);
  rep.poisson_seconds = seconds_since(t0);
  if (!X.allFinite()) throw SolverError("dirac: non-finite vertex positions");
  return X;
}

}  // namespace

Eigen::MatrixXd vertex_spin_edges(const Mesh& mesh, const Eigen::VectorXd& phi) {
  Eigen::MatrixXd target(mesh.n_edges(), 3);
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    const Quaternion a = block(phi, mesh.from_vertex_handle(h).idx());
    const Quaternion b = block(phi, mesh.to_vertex_handle(h).idx());
    const Quaternion x = Quaternion::imaginary(edge_vector(mesh, h));
    const Quaternion q = (1.0 / 3.0) * (a.conj() * x * a) + (1.0 / 6.0) * (a.conj() * x * b) +
                         (1.0 / 6.0) * (b.conj() * x * a) + (1.0 / 3.0) * (b.conj() * x * b);
    target.row(e.idx()) = q.im().transpose();
  }
  return target;
}

Eigen::MatrixXd integrate_edge_vectors(const Mesh& mesh, const Eigen::MatrixXd& target) {
  const int n = static_cast<int>(mesh.n_vertices());
  const Eigen::VectorXd w = cotan_weights(mesh);
  const double floor = 1e-3 * w.cwiseAbs().mean();
  std::vector<Trip> t;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, 3);
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
    const double we = std::max(w[e.idx()], floor);
    t.emplace_back(a, a, we);
    t.emplace_back(b, b, we);
    t.emplace_back(a, b, -we);
    t.emplace_back(b, a, -we);
    B.row(a) -= we * target.row(e.idx());
    B.row(b) += we * target.row(e.idx());
  }
  SpMat L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  // Fix vertex 0: drop its row and column.
  const SpMat Lr = L.bottomRightCorner(n - 1, n - 1);
  SparseCholesky chol("dirac: Poisson solve");
  chol.compute(Lr);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(n, 3);
  X.bottomRows(n - 1) = chol.solve(B.bottomRows(n - 1));
  return X;
}

double relative_willmore(const Mesh& mesh, const Eigen::VectorXd& target_h) {
  return relative_willmore(mean_curvature_half_density(mesh), target_h);
}

DiracResult dirac_reconstruct(const Mesh& domain, const Eigen::VectorXd& target_h,
                              const DiracOptions& o, const DiracProgress& progress) {
  const int F = static_cast<int>(domain.n_faces());
  if (target_h.size() != F)
    throw InvalidInputError("dirac: target h has " + std::to_string(target_h.size()) +
                            " values for " + std::to_string(F) + " faces");
  if (!target_h.allFinite()) throw InvalidInputError("dirac: target h has non-finite values");
  if (!(target_h.squaredNorm() > 0)) throw InvalidInputError("dirac: target h is zero");
  if (o.steps < 0 || !(o.step_length > 0) || o.max_inverse_iterations < 1 || o.max_halvings < 0 ||
      !(o.regularization >= 0) || !(o.tolerance >= 0) || !(o.density_weight >= 0) ||
      o.density_iterations < 0)
    throw InvalidInputError(
        "dirac: steps >= 0, step length > 0, halvings >= 0, regularization >= 0, tolerance >= 0, "
        "density weight >= 0, density iterations >= 0 and iterations >= 1 are required");

  Mesh mesh = domain;
  const Eigen::VectorXd domain_areas = face_areas(domain);
  const Eigen::VectorXd domain_share = domain_areas / domain_areas.mean();
  const double area = o.target_area > 0 ? o.target_area : domain_areas.sum();
  normalize_area(mesh, area);
  DiracResult result;
  double rw = relative_willmore(mesh, target_h);
  result.initial_relative_willmore = rw;
  Solvers solvers;
  // The flow runs until r.W/W stops improving. A step that raises r.W is retried with t/2; when
  // that fails max_halvings times, or an accepted step gains less than `tolerance`, a flow on a
  // limb-free domain goes on with 4x the regularization until it would pass
  // max_regularization. Limb-free domains start stiffer too: there the weak regularizer stalls
  // at a fixed point on folded surfaces and on teeth, while on compressed limbs a stiffer
  // operator smooths the limbs away (docs/notes.md).
  const bool has_target_areas =
      o.target_face_areas.size() == F && o.target_face_areas.minCoeff() > 0;
  Eigen::VectorXd compression = domain_share;
  if (has_target_areas)
    compression = compression.cwiseQuotient(o.target_face_areas / o.target_face_areas.mean());
  StepTarget target{target_h, topology(domain).boundary_loops == 0, {}};
  if (!target.closed && has_target_areas && o.density_weight > 0 && o.op == SpinOperator::kFace)
    target.areas = o.target_face_areas;
  const bool limb_free = static_cast<double>((compression.array() < 0.01).count()) <
                         o.limb_free_below * static_cast<double>(F);
  double t = o.step_length, c = limb_free ? o.limb_free_regularization : o.regularization;
  int halvings = 0;
  auto stiffen = [&]() {
    if (o.op != SpinOperator::kFace || !limb_free || !(c > 0) ||
        4 * c > o.max_regularization * (1 + 1e-12))
      return false;
    c *= 4;
    t = o.step_length;
    halvings = 0;
    return true;
  };
  for (int accepted = 0; accepted < o.steps;) {
    const auto t0 = Clock::now();
    DiracStepReport rep;
    rep.step_length = t;
    rep.regularization = c;
    Mesh next = mesh;
    set_vertex_matrix(next, spin_step(mesh, target, t, c, o, solvers, rep));
    normalize_area(next, area);
    const double rw_next = relative_willmore(next, target_h);
    rep.relative_willmore = rw_next;
    rep.accepted = std::isfinite(rw_next) && (rw_next < rw || !o.undo_worse_steps);
    rep.seconds = seconds_since(t0);
    result.steps.push_back(rep);
    if (progress) progress(rep);
    if (rep.accepted) {
      const double gain = (rw - rw_next) / rw;
      mesh = std::move(next);
      rw = rw_next;
      ++accepted;
      halvings = 0;
      t = std::min(o.step_length, 2 * t);  // after a shortened step, try the full one again
      if (gain < o.tolerance && !stiffen()) break;  // converged
    } else if (halvings < o.max_halvings) {
      t *= 0.5;  // overshoot: retry the step shorter
      ++halvings;
    } else if (!stiffen()) {
      break;  // r.W stopped decreasing: keep the previous surface
    }
  }
  result.vertices = vertex_matrix(mesh);
  result.final_relative_willmore = rw;
  const Eigen::VectorXd& a = domain_share;
  const Eigen::VectorXd err = (mean_curvature_half_density(mesh) - target_h).array().square();
  const double W = target_h.squaredNorm();
  int compressed = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (a[i] < 0.01) {
      ++compressed;
      if (W > 0) result.compressed_relative_willmore += err[i] / W;
    }
  result.compressed_face_fraction = static_cast<double>(compressed) / a.size();
  result.min_domain_area_ratio = a.minCoeff();
  return result;
}

}  // namespace bonnet
