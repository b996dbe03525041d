#include "recon/dirac.h"

#include <array>
#include <chrono>
#include <cmath>
#include <memory>

#include <Eigen/Sparse>

#include "core/errors.h"
#include "geometry/curvature.h"
#include "geometry/laplacian.h"
#include "geometry/quality.h"
#include "geometry/quaternion.h"
#include "linalg/cholesky.h"
#include "linalg/eigen.h"
#include "mesh/topology.h"
#include "recon/spin.h"

namespace bonnet {

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Trip = Eigen::Triplet<double>;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// E_ij of the half-edge h (in face i): 2H_e + the edge vector of h.
Quaternion edge_quaternion(const Mesh& mesh, HalfedgeHandle h, const Eigen::VectorXd& He) {
  const Eigen::Vector3d e = edge_vector(mesh, h);
  return {2 * He[mesh.edge_handle(h).idx()], e[0], e[1], e[2]};
}

// ---------------------------------------------------------------- face operator

// The pattern of D̂ᵀD̂ + cR over faces, built once per flow: row k of D̂ = D_f − diag(ρ) has
// blocks at face k and its neighbours, so block (a, b) of D̂ᵀD̂ collects conj(D̂_ka)·D̂_kb over
// the faces k next to both; R (face adjacency) lies inside that pattern.
struct FaceSystem {
  QuaternionMatrix matrix;
  struct Row {
    int count = 1;                   // distinct blocks of row k of D̂: face k first
    int column_of_halfedge[3] = {};  // which of them each half-edge of face k feeds
    int slot[4][4] = {};             // slot of block (block a, block b) of this row's square
  };
  std::vector<Row> rows;
  std::vector<std::array<int, 4>> edge_slots;  // interior edges: (i,i), (j,j), (i,j), (j,i)

  explicit FaceSystem(const Mesh& mesh) : matrix(static_cast<int>(mesh.n_faces()), pairs(mesh)) {
    rows.resize(mesh.n_faces());
    for (auto f : mesh.faces()) {
      Row& r = rows[f.idx()];
      int columns[4] = {f.idx(), -1, -1, -1}, k = 0;
      for (auto h : mesh.fh_range(f)) {
        r.column_of_halfedge[k++] = column(mesh, h, columns, r.count);
      }
      for (int a = 0; a < r.count; ++a)
        for (int b = 0; b < r.count; ++b) r.slot[a][b] = matrix.slot(columns[a], columns[b]);
    }
    for (auto e : mesh.edges()) {
      if (mesh.is_boundary(e)) continue;
      const int i = mesh.face_handle(mesh.halfedge_handle(e, 0)).idx();
      const int j = mesh.face_handle(mesh.halfedge_handle(e, 1)).idx();
      edge_slots.push_back(
          {matrix.slot(i, i), matrix.slot(j, j), matrix.slot(i, j), matrix.slot(j, i)});
    }
  }

  // Index among `columns` of the face across h (a boundary edge couples the face to itself, so
  // that constants stay in the kernel: the face's edges still close up).
  static int column(const Mesh& mesh, HalfedgeHandle h, int* columns, int& count) {
    const FaceHandle j = mesh.face_handle(mesh.opposite_halfedge_handle(h));
    if (!j.is_valid()) return 0;
    for (int a = 0; a < count; ++a)
      if (columns[a] == j.idx()) return a;
    columns[count] = j.idx();
    return count++;
  }

  static std::vector<std::pair<int, int>> pairs(const Mesh& mesh) {
    std::vector<std::pair<int, int>> p;
    for (auto f : mesh.faces()) {
      int columns[4] = {f.idx(), -1, -1, -1}, count = 1;
      for (auto h : mesh.fh_range(f)) column(mesh, h, columns, count);
      for (int a = 0; a < count; ++a)
        for (int b = a + 1; b < count; ++b) p.emplace_back(columns[a], columns[b]);
    }
    return p;
  }

  // D̂ᵀD̂ + c_abs R with D̂ = D_f − diag(ρ), R the face-graph Laplacian with dual-edge weights
  // |e|(cot α + cot β)/2 clamped ≥ 0 (its blocks are real).
  const ComplexSparse& assemble(const Mesh& mesh, const Eigen::VectorXd& He,
                                const Eigen::VectorXd& rho, double c_abs) {
    matrix.set_zero();
    for (auto f : mesh.faces()) {
      const Row& r = rows[f.idx()];
      Quaternion d[4];
      double Hi = 0;
      int k = 0;
      for (auto h : mesh.fh_range(f)) {
        Hi += He[mesh.edge_handle(h).idx()];
        Quaternion& dk = d[r.column_of_halfedge[k++]];
        dk = dk + 0.5 * edge_quaternion(mesh, h, He);
      }
      d[0].a -= Hi + rho[f.idx()];
      for (int a = 0; a < r.count; ++a)
        for (int b = 0; b < r.count; ++b) matrix.add(r.slot[a][b], d[a].conj() * d[b]);
    }
    const Eigen::VectorXd w = cotan_weights(mesh);
    int k = 0;
    for (auto e : mesh.edges()) {
      if (mesh.is_boundary(e)) continue;
      const double we = c_abs * std::max(0.0, w[e.idx()] * mesh.calc_edge_length(e));
      const auto& s = edge_slots[k++];
      matrix.add(s[0], we);
      matrix.add(s[1], we);
      matrix.add(s[2], -we);
      matrix.add(s[3], -we);
    }
    return matrix.complex();
  }
};

// New edge vectors from per-face φ (complex form): the two faces' estimates of each edge,
// averaged.
Eigen::MatrixXd face_edges(const Mesh& mesh, const Eigen::VectorXcd& phi,
                           const Eigen::VectorXd& He) {
  Eigen::MatrixXd target(mesh.n_edges(), 3);
  for (auto e : mesh.edges()) {
    const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
    const FaceHandle fi = mesh.face_handle(h0), fj = mesh.face_handle(h1);
    if (!fi.is_valid() || !fj.is_valid()) {
      // Boundary edge: only its own face sees it.
      const auto h = fi.is_valid() ? h0 : h1;
      const Quaternion p = quaternion_at(phi, mesh.face_handle(h).idx());
      const Eigen::Vector3d v = (p.conj() * Quaternion::imaginary(edge_vector(mesh, h)) * p).im();
      target.row(e.idx()) = (fi.is_valid() ? v : Eigen::Vector3d(-v)).transpose();
      continue;
    }
    const Quaternion pi = quaternion_at(phi, fi.idx()), pj = quaternion_at(phi, fj.idx());
    const Eigen::Vector3d from_i = (pi.conj() * edge_quaternion(mesh, h0, He) * pj).im();
    const Eigen::Vector3d from_j = (pj.conj() * edge_quaternion(mesh, h1, He) * pi).im();
    target.row(e.idx()) = (0.5 * (from_i - from_j)).transpose();
  }
  return target;
}

// ---------------------------------------------------------------- vertex operator

// Crane et al. 2011: their Hermitian 4V x 4V matrix E, ρ per face (a function). E is the
// face-summed square A·|D λ − ρ λ|² of linear λ, positive semi-definite, so its smallest
// eigenvalue is taken directly.
const ComplexSparse& vertex_dirac(const Mesh& mesh, const Eigen::VectorXd& rho, VertexBlocks& E) {
  E.matrix.set_zero();
  for (auto f : mesh.faces()) {
    Eigen::Vector3d p[3];
    int k = 0;
    for (auto w : mesh.fv_range(f)) p[k++] = to_eigen(mesh.point(w));
    const double A = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    const double r = rho[f.idx()];
    Quaternion e[3];  // edge opposite corner a, counter-clockwise
    for (int a = 0; a < 3; ++a) e[a] = Quaternion::imaginary(p[(a + 2) % 3] - p[(a + 1) % 3]);
    const auto& slot = E.slots[f.idx()];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        E.matrix.add(slot[3 * a + b], (-1.0 / (4 * A)) * (e[a] * e[b]) + (r / 6.0) * (e[b] - e[a]) +
                                          Quaternion::real(A * r * r / 9.0));
  }
  return E.matrix.complex();
}

// ---------------------------------------------------------------- shared

// What stays from step to step: the patterns, their symbolic factorizations (METIS: a fifth
// less fill than AMD on these systems), the Poisson factor's analysis.
struct Solvers {
  ComplexCholesky eigen{"dirac: eigen solve", Ordering::kMetis};
  ComplexCholesky density{"dirac: density solve", Ordering::kMetis};
  SparseCholesky poisson{"dirac: Poisson solve"};
  std::unique_ptr<FaceSystem> face;
  std::unique_ptr<VertexBlocks> vertex;
};

EigenPair solve(const ComplexSparse& E, const Eigen::VectorXd& m, Eigen::VectorXcd start,
                Solvers& solvers, const DiracOptions& o, DiracStepReport& rep) {
  EigenSolveOptions it;
  it.solver = o.eigensolver;
  it.max_iterations = o.max_inverse_iterations;
  it.tolerance = o.eigen_tolerance;
  EigenPair s = smallest_eigenpair(E, m, std::move(start), solvers.eigen, it, "dirac");
  rep.eigenvalue = s.value;
  rep.second_eigenvalue = s.second_value;
  rep.eigen_residual = s.residual;
  rep.inverse_iterations = s.iterations;
  rep.arpack_fallback = s.fell_back_to_arpack;
  rep.factorization_seconds = s.factorization_seconds;
  rep.solve_seconds = s.solve_seconds;
  return s;
}

// The identity transformation, φ ≡ 1, in complex form (n quaternions).
Eigen::VectorXcd ones(Eigen::Index n) {
  Eigen::VectorXcd y = Eigen::VectorXcd::Zero(2 * n);
  for (Eigen::Index i = 0; i < n; ++i) y[2 * i] = 1;
  return y;
}

// The flow's curvature error: r.W/W of h against h*, both smoothed the same way on `mesh`.
double flow_error(const Mesh& mesh, const Eigen::VectorXd& target_h, int rounds) {
  return relative_willmore(smooth_half_density(mesh, mean_curvature_half_density(mesh), rounds),
                           smooth_half_density(mesh, target_h, rounds));
}

// What a step moves toward. On a disk the constant part of ρ is the cap's bending and stays
// (removing it, as on closed surfaces, left a hemisphere flat); and since h and the conformal
// class leave a disk's shape free (docs/design.md#disks), its target face areas pin |φ|.
struct StepTarget {
  const Eigen::VectorXd& h;
  bool closed = true;
  Eigen::VectorXd areas;  ///< #F: pin |φ| to these (disks, face operator, w > 0), else empty
  int smoothing = 0;      ///< rounds of face averaging of h and h* before ρ (>= 0)
};

// On a disk: the φ near `phi` whose modulus asks for the part p of the log area misfit,
// (E + w M/F) φ = (w M/F) s∘φ/|φ| with s = (A*/A)^{p/4} (area scales as |φ|⁴), a few
// alternations (docs/design.md#disks).
Eigen::VectorXcd pin_density(const ComplexSparse& E, const Eigen::VectorXd& m,
                             const Eigen::VectorXd& A, const Eigen::VectorXd& target_areas,
                             double p, Eigen::VectorXcd phi, const DiracOptions& o,
                             Solvers& solvers) {
  const auto F = A.size();
  const Eigen::VectorXd goal = target_areas * (A.sum() / target_areas.sum());
  const Eigen::ArrayXd scale = (goal.array() / A.array()).pow(0.25 * p);
  const double w = o.density_weight / static_cast<double>(F);
  ComplexSparse K = E;
  for (Eigen::Index i = 0; i < 2 * F; ++i) K.coeffRef(i, i) += w * m[i];
  solvers.density.factorize(K);
  for (int k = 0; k < o.density_iterations; ++k) {
    Eigen::VectorXcd rhs(2 * F);
    for (Eigen::Index i = 0; i < F; ++i) {
      const Eigen::Vector2cd q = phi.segment<2>(2 * i);
      const double n = q.norm();
      rhs.segment<2>(2 * i) =
          w * m[2 * i] * scale[i] * (n > 0 ? Eigen::Vector2cd(q / n) : Eigen::Vector2cd(1.0, 0.0));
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
    // ρ is the gradient of the smoothed error ½|S(h* − h)|², SᵀS(h* − h). S alone has
    // eigenvalues down to about −½ (a face against its neighbours), and a step along S(h* − h)
    // grows those modes by 1 + t/2 (docs/design.md#smoothed-comparison).
    const int k = target.smoothing;
    Eigen::VectorXd rho =
        t * smooth_half_density_transpose(
                mesh, smooth_half_density(mesh, target.h, k) - smooth_half_density(mesh, h, k), k)
                .cwiseProduct(A.cwiseSqrt());
    if (target.closed) rho -= (rho.sum() / A.sum()) * A;
    double max_edge = 0;
    for (auto e : mesh.edges()) max_edge = std::max(max_edge, mesh.calc_edge_length(e));
    if (!solvers.face) solvers.face = std::make_unique<FaceSystem>(mesh);
    const ComplexSparse& E = solvers.face->assemble(mesh, He, rho, c * max_edge);
    Eigen::VectorXd m(2 * F);
    for (int i = 0; i < F; ++i) m.segment<2>(2 * i).setConstant(A[i]);
    rep.assembly_seconds = seconds_since(t0);
    Eigen::VectorXcd phi = solve(E, m, ones(F), solvers, o, rep).vector;
    if (target.areas.size() > 0) {
      const auto t1 = Clock::now();
      phi = pin_density(E, m, A, target.areas, o.density_step > 0 ? o.density_step : t,
                        std::move(phi), o, solvers);
      rep.density_seconds = seconds_since(t1);
    }
    edges = face_edges(mesh, phi, He);
  } else {
    const int V = static_cast<int>(mesh.n_vertices());
    // ρ as a function: the half-density change divided by √A; on closed domains mean removed
    // (Σ ρ A = 0), as for the face operator.
    Eigen::VectorXd rho = t * (target.h - h).cwiseQuotient(A.cwiseSqrt());
    if (target.closed) rho.array() -= rho.dot(A) / A.sum();
    if (!solvers.vertex) solvers.vertex = std::make_unique<VertexBlocks>(mesh);
    const ComplexSparse& E = vertex_dirac(mesh, rho, *solvers.vertex);
    rep.assembly_seconds = seconds_since(t0);
    const EigenPair s = solve(E, Eigen::VectorXd::Ones(2 * V), ones(V), solvers, o, rep);
    edges = vertex_spin_edges(mesh, s.vector);
  }
  t0 = Clock::now();
  Eigen::MatrixXd X = integrate_edge_vectors(mesh, edges, &solvers.poisson);
  rep.poisson_seconds = seconds_since(t0);
  if (!X.allFinite()) throw SolverError("dirac: non-finite vertex positions");
  return X;
}

}  // namespace

double relative_willmore(const Mesh& mesh, const Eigen::VectorXd& target_h) {
  return relative_willmore(mean_curvature_half_density(mesh), target_h);
}

namespace {

// One round of the averaging is S = diag(√A/w) N diag(√A) on half-densities, N the
// face-and-neighbours incidence and w_i the area of face i and its edge neighbours (this).
Eigen::VectorXd neighbourhood_areas(const Mesh& mesh, const Eigen::VectorXd& A) {
  Eigen::VectorXd w = A;
  for (auto f : mesh.faces())
    for (auto g : mesh.ff_range(f)) w[f.idx()] += A[g.idx()];
  return w;
}

}  // namespace

Eigen::VectorXd smooth_half_density(const Mesh& mesh, const Eigen::VectorXd& h, int rounds) {
  if (rounds <= 0) return h;
  const Eigen::VectorXd A = face_areas(mesh), sq = A.cwiseSqrt();
  const Eigen::VectorXd w = neighbourhood_areas(mesh, A);
  Eigen::VectorXd x = h.cwiseQuotient(sq);
  for (int r = 0; r < rounds; ++r) {
    Eigen::VectorXd y(x.size());
    for (auto f : mesh.faces()) {
      const int i = f.idx();
      double s = A[i] * x[i];
      for (auto g : mesh.ff_range(f)) s += A[g.idx()] * x[g.idx()];
      y[i] = s / w[i];
    }
    x = y;
  }
  return x.cwiseProduct(sq);
}

// Sᵀ = diag(√A) N diag(√A/w), with S as in neighbourhood_areas.
Eigen::VectorXd smooth_half_density_transpose(const Mesh& mesh, const Eigen::VectorXd& z,
                                              int rounds) {
  if (rounds <= 0) return z;
  const Eigen::VectorXd A = face_areas(mesh), sq = A.cwiseSqrt();
  const Eigen::VectorXd w = neighbourhood_areas(mesh, A);
  Eigen::VectorXd x = z;
  for (int r = 0; r < rounds; ++r) {
    const Eigen::VectorXd u = x.cwiseProduct(sq).cwiseQuotient(w);
    for (auto f : mesh.faces()) {
      double s = u[f.idx()];
      for (auto g : mesh.ff_range(f)) s += u[g.idx()];
      x[f.idx()] = sq[f.idx()] * s;
    }
  }
  return x;
}

Eigen::Array<bool, Eigen::Dynamic, 1> flow_compressed_faces(
    const Eigen::VectorXd& domain_areas, const Eigen::VectorXd& target_face_areas) {
  const Eigen::Index F = domain_areas.size();
  const bool known = target_face_areas.size() == F && target_face_areas.minCoeff() > 0;
  return compressed_faces(domain_areas, known ? target_face_areas : Eigen::VectorXd::Ones(F));
}

double predicted_step_gain(double f0, double f_full, double f_half) {
  if (!std::isfinite(f_full) || !std::isfinite(f_half)) return INFINITY;
  if (!(f0 > 0)) return 0;
  // f(s) = f0 + g s + a s², s in units of t
  const double a = 2 * f_full - 4 * f_half + 2 * f0;
  const double g = f_full - f0 - a;
  if (!(g < 0) || !(a > 0)) return 0;
  return g * g / (4 * a) / f0;
}

DiracResult dirac_reconstruct(const Mesh& domain, const Eigen::VectorXd& target_h,
                              const DiracOptions& o, const DiracProgress& progress) {
  const int F = static_cast<int>(domain.n_faces());
  if (target_h.size() != F)
    throw InvalidInputError("dirac: target h has " + std::to_string(target_h.size()) +
                            " values for " + std::to_string(F) + " faces");
  if (!target_h.allFinite()) throw InvalidInputError("dirac: target h has non-finite values");
  if (!(target_h.squaredNorm() > 0)) throw InvalidInputError("dirac: target h is zero");
  if (o.step_length == -1 || o.curvature_smoothing == -1 || o.tolerance == -1 ||
      o.density_step == -1)
    throw InvalidInputError(
        "dirac: step length, curvature smoothing, tolerance or density step unset (-1): "
        "resolve_options() decides them");
  if (o.steps < 0 || !(o.step_length > 0) || o.curvature_smoothing < 0 ||
      o.max_inverse_iterations < 1 || o.max_halvings < 0 || !(o.halving_min_gain >= 0) ||
      !(o.regularization >= 0) || !(o.tolerance >= 0) || !(o.density_weight >= 0) ||
      o.density_iterations < 0 || !(o.density_step >= 0))
    throw InvalidInputError(
        "dirac: steps >= 0, step length > 0, curvature smoothing >= 0, halvings >= 0, halving "
        "min gain >= 0, "
        "regularization >= 0, tolerance >= 0, density weight >= 0, density iterations >= 0, "
        "density step >= 0 and iterations >= 1 are required");

  Mesh mesh = domain;
  const Eigen::VectorXd domain_areas = face_areas(domain);
  const double area = o.target_area > 0 ? o.target_area : domain_areas.sum();
  normalize_area(mesh, area);
  DiracResult result;
  const int smoothing = result.curvature_smoothing = o.curvature_smoothing;
  const double full_step = result.step_length = o.step_length;
  double rw = flow_error(mesh, target_h, smoothing);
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
  StepTarget target{target_h, topology(domain).boundary_loops == 0, {}, smoothing};
  if (!target.closed && has_target_areas && o.density_weight > 0 && o.op == SpinOperator::kFace)
    target.areas = o.target_face_areas;
  const Eigen::Array<bool, Eigen::Dynamic, 1> compressed =
      flow_compressed_faces(domain_areas, o.target_face_areas);
  const double compressed_share = compressed.cast<double>().mean();
  const bool limb_free = compressed_share < o.limb_free_below;
  double t = full_step, c = limb_free ? o.limb_free_regularization : o.regularization;
  const double initial_c = c;
  int halvings = 0;
  double last_gain = 1;   // of the last accepted step; the start counts as a large gain
  double rejected = NAN;  // r.W/W of the last rejected try of this step (at twice the current t)
  // Whether a try that raised r.W/W to `rw_next` is retried with t/2: the face operator only
  // after an accepted step that gained halving_min_gain, and a second time only where the two
  // rejected tries predict that gain.
  const auto retry_shorter = [&](double rw_next) {
    if (halvings >= o.max_halvings) return false;
    if (o.op != SpinOperator::kFace) return true;
    return last_gain >= o.halving_min_gain &&
           (halvings == 0 || predicted_step_gain(rw, rejected, rw_next) >= o.halving_min_gain);
  };
  // The current surface's area misfit, std log(A/A*), where target areas are known.
  const auto area_misfit_of = [&](const Mesh& m) {
    return has_target_areas ? log_area_std(face_areas(m).cwiseQuotient(o.target_face_areas)) : NAN;
  };
  double area_misfit = area_misfit_of(mesh);
  auto stiffen = [&]() {
    if (o.op != SpinOperator::kFace || !limb_free || !(c > 0) || o.stiffening == Stiffening::kOff ||
        4 * c > o.max_regularization * (1 + 1e-12))
      return false;
    c *= 4;
    t = full_step;
    halvings = 0;
    last_gain = 1;  // a new operator: its first rejected step may be retried shorter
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
    const double rw_next = flow_error(next, target_h, smoothing);
    rep.relative_willmore = rw_next;
    rep.relative_willmore_faces = relative_willmore(next, target_h);
    rep.area_log_std = area_misfit_of(next);
    rep.displacement = std::sqrt(
        (vertex_matrix(next) - vertex_matrix(mesh)).rowwise().squaredNorm().mean() / area);
    const bool lowers_w = std::isfinite(rw_next) && (rw_next < rw || !o.undo_worse_steps);
    // Past a stall the flow fits what no surface on this mesh has (a tensor's h) by bending the
    // metric: a stiffened step that buys r.W with a worse area misfit is undone and ends the
    // flow (docs/design.md#spin-flow).
    const bool metric_worse = lowers_w && c > initial_c &&
                              o.stiffening == Stiffening::kAreaGuarded && has_target_areas &&
                              !(rep.area_log_std < area_misfit);
    rep.accepted = lowers_w && !metric_worse;
    rep.seconds = seconds_since(t0);
    result.steps.push_back(rep);
    if (progress) progress(rep);
    if (metric_worse) break;
    if (rep.accepted) {
      area_misfit = rep.area_log_std;
      const double gain = last_gain = (rw - rw_next) / rw;
      mesh = std::move(next);
      rw = rw_next;
      ++accepted;
      halvings = 0;
      t = std::min(full_step, 2 * t);  // after a shortened step, try the full one again
      if (gain < o.tolerance && !stiffen()) break;  // converged
    } else if (retry_shorter(rw_next)) {
      rejected = rw_next;
      t *= 0.5;  // overshoot: retry the step shorter
      ++halvings;
    } else if (!stiffen()) {
      break;  // r.W stopped decreasing: keep the previous surface
    }
  }
  result.vertices = vertex_matrix(mesh);
  result.final_relative_willmore = rw;
  const Eigen::VectorXd err = (mean_curvature_half_density(mesh) - target_h).array().square();
  const double W = target_h.squaredNorm();
  result.final_face_relative_willmore = err.sum() / W;
  if (W > 0) result.compressed_relative_willmore = compressed.select(err, 0.0).sum() / W;
  result.compressed_face_share = compressed_share;
  result.min_domain_area_ratio = domain_areas.minCoeff() / domain_areas.mean();
  return result;
}

}  // namespace bonnet
