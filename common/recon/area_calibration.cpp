#include "recon/area_calibration.h"

#include <chrono>
#include <cmath>

#include "core/enum_names.h"
#include "core/errors.h"
#include "geometry/curvature.h"
#include "geometry/quaternion.h"
#include "linalg/cholesky.h"
#include "linalg/eigen.h"
#include "recon/dirac.h"

namespace bonnet {

namespace {

using Vec3 = Eigen::Vector3d;

// std of log(A_i / A*_i) with both normalized to unit sum.
double log_ratio_std(const Eigen::VectorXd& A, const Eigen::VectorXd& target) {
  const Eigen::ArrayXd r = (A / A.sum()).array() / (target / target.sum()).array();
  const Eigen::ArrayXd l = r.log();
  return std::sqrt((l - l.mean()).square().mean());
}

}  // namespace

const ComplexSparse& calibration_energy(const Mesh& mesh, const Eigen::VectorXd& u,
                                        VertexBlocks& K) {
  K.matrix.set_zero();
  for (auto f : mesh.faces()) {
    int idx[3];
    Vec3 p[3];
    int k = 0;
    for (auto v : mesh.fv_range(f)) {
      idx[k] = v.idx();
      p[k++] = to_eigen(mesh.point(v));
    }
    const Vec3 n2 = (p[1] - p[0]).cross(p[2] - p[0]);
    const double A = 0.5 * n2.norm();
    if (!(A > 0)) continue;  // degenerate: no energy (the pattern stays)
    const Vec3 n = n2.normalized();
    // ∇λ_a = n × e_a / (2A), e_a the edge opposite corner a (counter-clockwise).
    Vec3 grad[3];
    for (int a = 0; a < 3; ++a) grad[a] = n.cross(p[(a + 2) % 3] - p[(a + 1) % 3]) / (2 * A);
    const Vec3 G = u[idx[0]] * grad[0] + u[idx[1]] * grad[1] + u[idx[2]] * grad[2];
    const Vec3 t1 = (p[1] - p[0]).normalized(), t2 = n.cross(t1);
    const auto& slot = K.slots[f.idx()];
    for (const Vec3& t : {t1, t2}) {
      const Quaternion Q = 0.5 * (Quaternion::imaginary(G) * Quaternion::imaginary(t));
      // Edge midpoints: λ = ½ on two corners, 0 on the third; weight A/3. Each corner's term
      // is a left multiplication by M_a = ∇λ_a·t + λ_a Q, so its block is (A/3) conj(M_a) M_b.
      for (int q = 0; q < 3; ++q) {
        Quaternion M[3];
        for (int a = 0; a < 3; ++a)
          M[a] = Quaternion::real(grad[a].dot(t)) + (a == q ? 0.0 : 0.5) * Q;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            K.matrix.add(slot[3 * a + b], (A / 3.0) * (M[a].conj() * M[b]));
      }
    }
  }
  return K.matrix.complex();
}

AreaCalibrationResult calibrate_areas(const Mesh& surface, const AreaCalibrationOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const int V = static_cast<int>(surface.n_vertices());
  const int F = static_cast<int>(surface.n_faces());
  Eigen::VectorXd target = o.target_face_areas;
  if (target.size() == 0) target = Eigen::VectorXd::Ones(F);
  if (target.size() != F)
    throw InvalidInputError("area calibration: " + std::to_string(target.size()) +
                            " target areas for " + std::to_string(F) + " faces");
  if (!(target.minCoeff() > 0) || !target.allFinite())
    throw InvalidInputError("area calibration: target areas must be positive and finite");
  if (o.rounds < 1) throw InvalidInputError("area calibration: rounds must be >= 1");

  AreaCalibrationResult res;
  Mesh mesh = surface;
  const double total = face_areas(surface).sum();
  res.area_log_std_before = log_ratio_std(face_areas(surface), target);
  const Eigen::VectorXd tf = target * (total / target.sum());
  ComplexCholesky chol("area calibration", Ordering::kMetis);
  VertexBlocks blocks(mesh);
  for (int round = 0; round < o.rounds; ++round) {
    const Eigen::VectorXd A = face_areas(mesh);
    Eigen::VectorXd a = Eigen::VectorXd::Zero(V), at = Eigen::VectorXd::Zero(V);
    for (auto f : mesh.faces())
      for (auto v : mesh.fv_range(f)) {
        a[v.idx()] += A[f.idx()] / 3;
        at[v.idx()] += tf[f.idx()] / 3;
      }
    Eigen::VectorXd u = 0.5 * (at.array() / a.array()).log().matrix();
    u.array() -= u.mean();
    const ComplexSparse& K = calibration_energy(mesh, u, blocks);
    EigenSolveOptions it;
    it.max_iterations = o.max_inverse_iterations;
    Eigen::VectorXcd start = Eigen::VectorXcd::Zero(2 * V), phi;
    Eigen::VectorXd m(2 * V);
    EigenPair s;
    if (o.mode == CalibrationMode::kPaper) {
      for (int i = 0; i < V; ++i) {
        start[2 * i] = 1;
        m.segment<2>(2 * i).setConstant(a[i]);
      }
      s = smallest_eigenpair(K, m, start, chol, it, "area calibration");
      phi = s.vector;
    } else {
      Eigen::VectorXd s2(2 * V);
      for (int i = 0; i < V; ++i) {
        start[2 * i] = 1;
        s2.segment<2>(2 * i).setConstant(std::exp(0.5 * u[i]));
        m.segment<2>(2 * i).setConstant(a[i] * std::exp(u[i]));
      }
      const ComplexSparse Ks = s2.asDiagonal() * K * s2.asDiagonal();
      s = smallest_eigenpair(Ks, m, start, chol, it, "area calibration");
      phi = s.vector;
      for (int i = 0; i < V; ++i) {
        const double len = phi.segment<2>(2 * i).norm();
        phi.segment<2>(2 * i) *= (len > 0 ? 1.0 / len : 0.0) * std::exp(0.5 * u[i]);
        if (!(len > 0)) phi[2 * i] = std::exp(0.5 * u[i]);
      }
    }
    res.eigenvalue = s.value;
    res.eigen_residual = s.residual;
    res.inverse_iterations = s.iterations;
    const Eigen::MatrixXd X = integrate_edge_vectors(mesh, vertex_spin_edges(mesh, phi));
    if (!X.allFinite()) throw SolverError("area calibration: non-finite vertex positions");
    set_vertex_matrix(mesh, X);
    normalize_area(mesh, total);
  }
  res.vertices = vertex_matrix(mesh);
  res.area_log_std_after = log_ratio_std(face_areas(mesh), target);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace bonnet
