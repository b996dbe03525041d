#include "recon/dirac.h"

#include <chrono>
#include <cmath>

#include <Eigen/Sparse>

#include "core/errors.h"
#include "geometry/curvature.h"
#include "geometry/laplacian.h"
#include "geometry/quaternion.h"
#include "linalg/cholesky.h"

namespace bonnet {

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Trip = Eigen::Triplet<double>;

void add_block(std::vector<Trip>& t, int i, int j, const Eigen::Matrix4d& B) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      if (B(r, c) != 0) t.emplace_back(4 * i + r, 4 * j + c, B(r, c));
}

// E_ij of the half-edge h (in face i): 2H_e + the edge vector of h.
Quaternion edge_quaternion(const Mesh& mesh, HalfedgeHandle h, const Eigen::VectorXd& He) {
  const Eigen::Vector3d e = to_eigen(mesh.point(mesh.to_vertex_handle(h))) -
                            to_eigen(mesh.point(mesh.from_vertex_handle(h)));
  return {2 * He[mesh.edge_handle(h).idx()], e[0], e[1], e[2]};
}

// The face-based Dirac operator D_f (4F x 4F, symmetric).
SpMat dirac_operator(const Mesh& mesh, const Eigen::VectorXd& He, const Eigen::VectorXd& rho) {
  std::vector<Trip> t;
  t.reserve(mesh.n_faces() * 4 * 16);
  for (auto f : mesh.faces()) {
    double Hi = 0;
    for (auto h : mesh.fh_range(f)) {
      const auto g = mesh.opposite_halfedge_handle(h);
      const FaceHandle j = mesh.face_handle(g);
      Hi += He[mesh.edge_handle(h).idx()];
      add_block(t, f.idx(), j.idx(), 0.5 * left_matrix(edge_quaternion(mesh, h, He)));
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

// Least-squares positions from per-edge target vectors (along halfedge 0 of each edge):
// minimize Σ w_e |x_b − x_a − ẽ_e|² with clamped cotan weights, vertex 0 fixed.
Eigen::MatrixXd integrate_edges(const Mesh& mesh, const Eigen::MatrixXd& target) {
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

void set_positions(Mesh& mesh, const Eigen::MatrixXd& X) {
  for (auto v : mesh.vertices()) mesh.set_point(v, to_openmesh(X.row(v.idx()).transpose()));
}

// Centre at the area-weighted centroid and scale to the target total area.
void normalize(Mesh& mesh, double target_area) {
  Eigen::MatrixXd X = vertex_matrix(mesh);
  const Eigen::VectorXd a = vertex_areas(mesh);
  const Eigen::RowVector3d c = (a.asDiagonal() * X).colwise().sum() / a.sum();
  X.rowwise() -= c;
  X *= std::sqrt(target_area / a.sum());
  set_positions(mesh, X);
}

}  // namespace

double relative_willmore(const Mesh& mesh, const Eigen::VectorXd& target_h) {
  return (mean_curvature_half_density(mesh) - target_h).squaredNorm() / target_h.squaredNorm();
}

DiracResult dirac_reconstruct(const Mesh& domain, const Eigen::VectorXd& target_h,
                              const DiracOptions& o) {
  const int F = static_cast<int>(domain.n_faces());
  if (target_h.size() != F)
    throw InvalidInputError("dirac: target h has " + std::to_string(target_h.size()) +
                            " values for " + std::to_string(F) + " faces");
  if (!target_h.allFinite()) throw InvalidInputError("dirac: target h has non-finite values");
  for (auto h : domain.halfedges())
    if (domain.is_boundary(h))
      throw InvalidInputError("dirac: the face operator needs a closed mesh");
  if (o.steps < 0 || !(o.step_length > 0) || o.max_inverse_iterations < 1)
    throw InvalidInputError("dirac: steps >= 0, step length > 0 and iterations >= 1 are required");

  Mesh mesh = domain;
  const double area = o.target_area > 0 ? o.target_area : face_areas(domain).sum();
  normalize(mesh, area);
  DiracResult result;
  double rw = relative_willmore(mesh, target_h);
  result.initial_relative_willmore = rw;
  SparseCholesky chol("dirac: eigen solve");
  bool analyzed = false;

  for (int step = 0; step < o.steps; ++step) {
    const auto t0 = std::chrono::steady_clock::now();
    const Eigen::VectorXd He = edge_mean_curvature(mesh);
    const Eigen::VectorXd A = face_areas(mesh);
    const Eigen::VectorXd h = mean_curvature_half_density(mesh);
    Eigen::VectorXd rho = o.step_length * (target_h - h).cwiseProduct(A.cwiseSqrt());
    rho -= (rho.sum() / A.sum()) * A;

    const SpMat D = dirac_operator(mesh, He, rho);
    double max_edge = 0;
    for (auto e : mesh.edges()) max_edge = std::max(max_edge, mesh.calc_edge_length(e));
    const SpMat E =
        SpMat(D.transpose() * D) + (o.regularization * max_edge) * face_regularizer(mesh);
    Eigen::VectorXd m(4 * F);
    for (int i = 0; i < F; ++i) m.segment<4>(4 * i).setConstant(A[i]);
    // Shift by a tiny multiple of M: E is only semi-definite when ρ = 0.
    const double shift = 1e-10 * E.diagonal().mean() / m.mean();
    SpMat K = E;
    for (int k = 0; k < 4 * F; ++k) K.coeffRef(k, k) += shift * m[k];
    if (!analyzed) {
      chol.compute(K);
      analyzed = true;
    } else {
      chol.factorize(K);
    }
    // Inverse iteration from φ ≡ 1.
    Eigen::VectorXd phi = Eigen::VectorXd::Zero(4 * F);
    for (int i = 0; i < F; ++i) phi[4 * i] = 1;
    DiracStepReport rep;
    double lambda = 0, residual = INFINITY;
    for (int it = 1; it <= o.max_inverse_iterations; ++it) {
      phi = chol.solve(m.cwiseProduct(phi));
      phi /= std::sqrt(phi.dot(m.cwiseProduct(phi)));
      const Eigen::VectorXd Ephi = E * phi;
      lambda = phi.dot(Ephi);
      residual = (Ephi - lambda * m.cwiseProduct(phi)).norm() / m.cwiseProduct(phi).norm();
      rep.inverse_iterations = it;
      if (residual <= o.eigen_tolerance * std::max(1.0, E.diagonal().cwiseAbs().mean() / m.mean()))
        break;
    }
    if (!(residual <= 1e-6 * std::max(1.0, E.diagonal().cwiseAbs().mean() / m.mean())))
      throw SolverError("dirac: eigen solve did not converge in " +
                        std::to_string(o.max_inverse_iterations) + " iterations (residual " +
                        std::to_string(residual) + ")");

    // New edge vectors: the two faces' estimates of each edge, averaged.
    Eigen::MatrixXd target(mesh.n_edges(), 3);
    for (auto e : mesh.edges()) {
      const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
      const int i = mesh.face_handle(h0).idx(), j = mesh.face_handle(h1).idx();
      const Quaternion pi = Quaternion::from_vector(phi.segment<4>(4 * i));
      const Quaternion pj = Quaternion::from_vector(phi.segment<4>(4 * j));
      const Eigen::Vector3d from_i = (pi.conj() * edge_quaternion(mesh, h0, He) * pj).im();
      const Eigen::Vector3d from_j = (pj.conj() * edge_quaternion(mesh, h1, He) * pi).im();
      target.row(e.idx()) = (0.5 * (from_i - from_j)).transpose();
    }
    Mesh next = mesh;
    set_positions(next, integrate_edges(mesh, target));
    if (!vertex_matrix(next).allFinite()) throw SolverError("dirac: non-finite vertex positions");
    normalize(next, area);
    const double rw_next = relative_willmore(next, target_h);
    rep.relative_willmore = rw_next;
    rep.eigenvalue = lambda;
    rep.eigen_residual = residual;
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rep.accepted = rw_next < rw;
    result.steps.push_back(rep);
    if (!rep.accepted) break;  // r.W stopped decreasing: keep the previous surface
    mesh = next;
    rw = rw_next;
  }
  result.vertices = vertex_matrix(mesh);
  return result;
}

}  // namespace bonnet
