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

using SpMat = Eigen::SparseMatrix<double>;
using Vec3 = Eigen::Vector3d;

// std of log(A_i / A*_i) with both normalized to unit sum.
double log_ratio_std(const Eigen::VectorXd& A, const Eigen::VectorXd& target) {
  const Eigen::ArrayXd r = (A / A.sum()).array() / (target / target.sum()).array();
  const Eigen::ArrayXd l = r.log();
  return std::sqrt((l - l.mean()).square().mean());
}

}  // namespace

SpMat calibration_energy(const Mesh& mesh, const Eigen::VectorXd& u) {
  std::vector<Eigen::Triplet<double>> trips;
  trips.reserve(mesh.n_faces() * 9 * 16);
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
    if (!(A > 0)) {
      // Degenerate: no energy, but the same pattern (the symbolic factorization is reused).
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) trips.emplace_back(4 * idx[a] + r, 4 * idx[b] + c, 0.0);
      continue;
    }
    const Vec3 n = n2.normalized();
    // ∇λ_a = n × e_a / (2A), e_a the edge opposite corner a (counter-clockwise).
    Vec3 grad[3];
    for (int a = 0; a < 3; ++a) grad[a] = n.cross(p[(a + 2) % 3] - p[(a + 1) % 3]) / (2 * A);
    const Vec3 G = u[idx[0]] * grad[0] + u[idx[1]] * grad[1] + u[idx[2]] * grad[2];
    const Vec3 t1 = (p[1] - p[0]).normalized(), t2 = n.cross(t1);
    for (const Vec3& t : {t1, t2}) {
      const Eigen::Matrix4d Q =
          0.5 * left_matrix(Quaternion::imaginary(G) * Quaternion::imaginary(t));
      // Edge midpoints: λ = ½ on two corners, 0 on the third; weight A/3.
      for (int q = 0; q < 3; ++q) {
        Eigen::Matrix4d M[3];
        for (int a = 0; a < 3; ++a) {
          const double lambda = a == q ? 0.0 : 0.5;
          M[a] = grad[a].dot(t) * Eigen::Matrix4d::Identity() + lambda * Q;
        }
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) {
            const Eigen::Matrix4d B = (A / 3.0) * M[a].transpose() * M[b];
            for (int r = 0; r < 4; ++r)
              for (int c = 0; c < 4; ++c)
                trips.emplace_back(4 * idx[a] + r, 4 * idx[b] + c, B(r, c));
          }
      }
    }
  }
  SpMat K(4 * mesh.n_vertices(), 4 * mesh.n_vertices());
  K.setFromTriplets(trips.begin(), trips.end());
  return K;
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
  SparseCholesky chol("area calibration");
  bool analyzed = false;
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
    const SpMat K = calibration_energy(mesh, u);
    InverseIteration it;
    it.max_iterations = o.max_inverse_iterations;
    Eigen::VectorXd start = Eigen::VectorXd::Zero(4 * V), m(4 * V);
    Eigen::VectorXd phi;
    EigenPair s;
    if (o.mode == CalibrationMode::kPaper) {
      for (int i = 0; i < V; ++i) {
        start[4 * i] = 1;
        m.segment<4>(4 * i).setConstant(a[i]);
      }
      s = smallest_eigenpair(K, m, start, chol, analyzed, it, "area calibration");
      phi = s.vector;
    } else {
      Eigen::VectorXd s4(4 * V);
      for (int i = 0; i < V; ++i) {
        start[4 * i] = 1;
        s4.segment<4>(4 * i).setConstant(std::exp(0.5 * u[i]));
        m.segment<4>(4 * i).setConstant(a[i] * std::exp(u[i]));
      }
      const SpMat Ks = s4.asDiagonal() * K * s4.asDiagonal();
      s = smallest_eigenpair(Ks, m, start, chol, analyzed, it, "area calibration");
      phi = s.vector;
      for (int i = 0; i < V; ++i) {
        const double len = phi.segment<4>(4 * i).norm();
        phi.segment<4>(4 * i) *= (len > 0 ? 1.0 / len : 0.0) * std::exp(0.5 * u[i]);
        if (!(len > 0)) phi[4 * i] = std::exp(0.5 * u[i]);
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

nlohmann::json to_json(const AreaCalibrationResult& r, const AreaCalibrationOptions& options) {
  return {{"mode", enum_name(options.mode)},
          {"area_log_std_before", r.area_log_std_before},
          {"area_log_std_after", r.area_log_std_after},
          {"area_note", "std of log(A_i / A*_i), areas normalized to unit sum"},
          {"eigenvalue", r.eigenvalue},
          {"eigen_residual", r.eigen_residual},
          {"inverse_iterations", r.inverse_iterations},
          {"seconds", r.seconds}};
}

}  // namespace bonnet
