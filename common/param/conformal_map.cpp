#include "param/conformal_map.h"

#include <Eigen/SparseLU>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include "core/errors.h"
#include "geometry/laplacian.h"
#include "linalg/cholesky.h"
#include "mesh/topology.h"

namespace bonnet {

namespace {

using SpMat = Eigen::SparseMatrix<double>;

// Iterative refinement with residuals in extended precision. Conformal maps of shapes with
// long protrusions shrink them by many orders of magnitude, and a plain double solve leaves
// an error of cond(A)·ε relative to the whole chart: enough to fold the tiny triangles there.
void refine_solution(const SpMat& A, const SparseCholesky& chol, const Eigen::MatrixXd& B,
                     Eigen::MatrixXd& X, int steps = 3) {
  for (int s = 0; s < steps; ++s) {
    Eigen::MatrixXd R(B.rows(), B.cols());
    for (Eigen::Index c = 0; c < B.cols(); ++c) {
      std::vector<long double> r(B.rows());
      for (Eigen::Index i = 0; i < B.rows(); ++i) r[i] = B(i, c);
      for (int k = 0; k < A.outerSize(); ++k)
        for (SpMat::InnerIterator it(A, k); it; ++it)
          r[it.row()] -= static_cast<long double>(it.value()) * X(it.col(), c);
      for (Eigen::Index i = 0; i < B.rows(); ++i) R(i, c) = static_cast<double>(r[i]);
    }
    X += chol.solve(R);
  }
}

// Solves the Dirichlet problem L_FF X_F = −L_FK X_K for the free vertices F, with the known
// rows X_K kept. `free` marks free vertices. Returns the relative residual.
double harmonic_extension(const SpMat& L, const std::vector<char>& free, Eigen::MatrixXd& X,
                          const std::string& what) {
  const int n = static_cast<int>(L.rows());
  std::vector<int> index(n, -1);
  int nf = 0;
  for (int i = 0; i < n; ++i)
    if (free[i]) index[i] = nf++;
  if (nf == 0) return 0;
  std::vector<Eigen::Triplet<double>> t;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nf, X.cols());
  for (int k = 0; k < L.outerSize(); ++k)
    for (SpMat::InnerIterator it(L, k); it; ++it) {
      const int i = static_cast<int>(it.row()), j = static_cast<int>(it.col());
      if (index[i] < 0) continue;
      if (index[j] >= 0)
        t.emplace_back(index[i], index[j], it.value());
      else
        rhs.row(index[i]) -= it.value() * X.row(j);
    }
  SpMat A(nf, nf);
  A.setFromTriplets(t.begin(), t.end());
  SparseCholesky chol(what);
  chol.compute(A);
  Eigen::MatrixXd Y = chol.solve(rhs);
  refine_solution(A, chol, rhs, Y);
  for (int i = 0; i < n; ++i)
    if (index[i] >= 0) X.row(i) = Y.row(index[i]);
  const double scale = std::max(rhs.norm(), 1e-300);
  return (A * Y - rhs).norm() / scale;
}

// Inverse stereographic projection from the north pole: plane (x, y) -> unit sphere.
Eigen::Vector3d from_plane_north(double x, double y) {
  const double r2 = x * x + y * y;
  return {2 * x / (1 + r2), 2 * y / (1 + r2), (r2 - 1) / (r2 + 1)};
}

double face_signed_area_2d(const Eigen::MatrixXd& P, int a, int b, int c) {
  return 0.5 *
         ((P(b, 0) - P(a, 0)) * (P(c, 1) - P(a, 1)) - (P(b, 1) - P(a, 1)) * (P(c, 0) - P(a, 0)));
}

// Mirrors a planar map whose faces (`skip` excluded) have negative total signed area.
void orient_plane(const Mesh& mesh, Eigen::MatrixXd& P, FaceHandle skip = FaceHandle()) {
  double signed_area = 0;
  for (auto f : mesh.faces()) {
    if (f == skip) continue;
    int k = 0, idx[3];
    for (auto v : mesh.fv_range(f)) idx[k++] = v.idx();
    signed_area += face_signed_area_2d(P, idx[0], idx[1], idx[2]);
  }
  if (signed_area < 0) P.col(1) *= -1;
}

// Rescales and centers planar coordinates so that the vertices split evenly between the
// inside and the outside of the unit circle (balanced hemispheres after projection).
void balance_plane(Eigen::MatrixXd& P) {
  const Eigen::RowVector2d c = P.leftCols(2).colwise().mean();
  P.leftCols(2).rowwise() -= c;
  std::vector<double> r(P.rows());
  for (Eigen::Index i = 0; i < P.rows(); ++i) r[i] = P.row(i).leftCols(2).norm();
  std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
  const double med = r[r.size() / 2];
  if (med > 0) P.leftCols(2) /= med;
}

// Re-solves the hemisphere {s·z > 0} harmonically in the stereographic chart centred on its
// pole (s = +1: north, projected from the south pole; s = −1: south, from the north pole),
// keeping the other hemisphere as Dirichlet data.
double correct_hemisphere(const SpMat& L, Eigen::MatrixXd& S, double s, double overlap) {
  const int n = static_cast<int>(S.rows());
  Eigen::MatrixXd W(n, 2);
  std::vector<char> free(n, 0);
  int nfree = 0;
  for (int i = 0; i < n; ++i) {
    const double x = S(i, 0), y = S(i, 1), z = s * S(i, 2);
    W(i, 0) = x / (1 + z);
    W(i, 1) = s * y / (1 + z);  // mirror the chart of the south pole to keep orientation
    free[i] = z > -overlap;
    nfree += free[i];
  }
  if (nfree == 0 || nfree == n) return 0;
  const double res = harmonic_extension(L, free, W, "sphere map (hemisphere correction)");
  for (int i = 0; i < n; ++i) {
    if (!free[i]) continue;
    const double u = W(i, 0), v = s * W(i, 1), r2 = u * u + v * v;
    S(i, 0) = 2 * u / (1 + r2);
    S(i, 1) = 2 * v / (1 + r2);
    S(i, 2) = s * (1 - r2) / (1 + r2);
  }
  return res;
}

// The puncture of the sphere maps: the most regular triangle (largest smallest angle), placed
// in the plane with its own shape, mirrored: the rest of the sphere sees its boundary the
// other way round and must map inside it with positive orientation.
struct Puncture {
  FaceHandle face;
  int vertex[3] = {};
  Eigen::Vector2d position[3];
};

Puncture choose_puncture(const Mesh& mesh) {
  Puncture pu;
  double best = -1;
  for (auto f : mesh.faces()) {
    Eigen::Vector3d p[3];
    int k = 0;
    for (auto v : mesh.fv_range(f)) p[k++] = to_eigen(mesh.point(v));
    double m = M_PI;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d a = p[(i + 1) % 3] - p[i], b = p[(i + 2) % 3] - p[i];
      m = std::min(m, std::atan2(a.cross(b).norm(), a.dot(b)));
    }
    // Quantized so that rigid motions (which perturb angles at 1e-16) pick the same face:
    // ties go to the lowest index.
    m = std::round(m * 1e8);
    if (m > best) {
      best = m;
      pu.face = f;
    }
  }
  int k = 0;
  for (auto v : mesh.fv_range(pu.face)) pu.vertex[k++] = v.idx();
  const Eigen::Vector3d a = to_eigen(mesh.point(VertexHandle(pu.vertex[0])));
  const Eigen::Vector3d b = to_eigen(mesh.point(VertexHandle(pu.vertex[1])));
  const Eigen::Vector3d c = to_eigen(mesh.point(VertexHandle(pu.vertex[2])));
  const double lab = (b - a).norm();
  pu.position[0] = {0, 0};
  pu.position[1] = {lab, 0};
  pu.position[2] = {(c - a).dot(b - a) / lab, -(c - a).cross(b - a).norm() / lab};
  return pu;
}

// The plane map (puncture excluded) oriented positively, balanced, and taken to the sphere by
// inverse stereographic projection; the puncture ends at the south pole.
Eigen::MatrixXd plane_to_sphere(const Mesh& mesh, FaceHandle puncture, Eigen::MatrixXd P) {
  orient_plane(mesh, P, puncture);
  balance_plane(P);
  Eigen::MatrixXd S(P.rows(), 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    S.row(i) = from_plane_north(P(i, 0), P(i, 1)).transpose();
  // Stereographic projection from the north pole reverses orientation seen from outside.
  S.col(2) *= -1;
  return S;
}

// Floater's mean value embedding: the free vertices (not `fixed`) solve
// Σ_j w_ij (P_i − P_j) = 0 with w_ij = (tan(α/2) + tan(β/2)) / |x_j − x_i|, α and β the mesh's
// angles at i beside edge ij. The weights are positive, so with the fixed vertices on a convex
// polygon the map is a bijection (Floater 2003), where cotan weights can be negative and fold.
// Returns the relative residual.
double mean_value_embedding(const Mesh& mesh, const std::vector<char>& fixed, Eigen::MatrixXd& P,
                            const std::string& what) {
  const int n = static_cast<int>(mesh.n_vertices());
  std::vector<int> index(n, -1);
  int nf = 0;
  for (int i = 0; i < n; ++i)
    if (!fixed[i]) index[i] = nf++;
  std::vector<Eigen::Triplet<double>> t;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nf, 2);
  for (auto v : mesh.vertices()) {
    const int i = index[v.idx()];
    if (i < 0) continue;
    const Eigen::Vector3d xi = to_eigen(mesh.point(v));
    double total = 0;
    std::vector<std::pair<int, double>> row;
    for (auto h : mesh.voh_range(v)) {
      const VertexHandle j = mesh.to_vertex_handle(h);
      const Eigen::Vector3d e = to_eigen(mesh.point(j)) - xi;
      double w = 0;
      // The third vertices of the two faces beside edge ij: the angles at i there.
      for (auto g : {h, mesh.opposite_halfedge_handle(h)}) {
        if (!mesh.face_handle(g).is_valid()) continue;
        const VertexHandle k = mesh.to_vertex_handle(mesh.next_halfedge_handle(g));
        const Eigen::Vector3d f = to_eigen(mesh.point(k)) - xi;
        w += std::tan(0.5 * std::atan2(e.cross(f).norm(), e.dot(f)));
      }
      const double len = e.norm();
      w = len > 0 && std::isfinite(w / len) && w > 0 ? w / len : 1.0;  // degenerate: uniform
      row.emplace_back(j.idx(), w);
      total += w;
    }
    for (const auto& [j, w] : row) {
      const double a = w / total;
      if (index[j] >= 0)
        t.emplace_back(i, index[j], -a);
      else
        rhs.row(i) += a * P.row(j);
    }
    t.emplace_back(i, i, 1.0);
  }
  if (nf == 0) return 0;
  SpMat A(nf, nf);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SparseLU<SpMat> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) throw SolverError(what + ": LU factorization failed");
  const Eigen::MatrixXd Y = lu.solve(rhs);
  if (lu.info() != Eigen::Success || !Y.allFinite()) throw SolverError(what + ": solve failed");
  for (int i = 0; i < n; ++i)
    if (index[i] >= 0) P.row(i) = Y.row(index[i]);
  return (A * Y - rhs).norm() / std::max(rhs.norm(), 1e-300);
}

// `marked` vertices and every vertex within `rings` edges of one.
std::vector<char> grow_by_rings(const Mesh& mesh, std::vector<char> marked, int rings) {
  for (int r = 0; r < rings; ++r) {
    std::vector<char> grown = marked;
    for (auto v : mesh.vertices())
      if (marked[v.idx()])
        for (auto w : mesh.vv_range(v)) grown[w.idx()] = 1;
    marked.swap(grown);
  }
  return marked;
}

// Faces that are flipped or too small to hold a reliable orientation in double precision.
std::vector<char> bad_faces(const Mesh& mesh, const Eigen::MatrixXd& uv, Domain domain,
                            bool flipped_only = false) {
  std::vector<char> bad(mesh.n_faces(), 0);
  double total = 0;
  std::vector<double> area(mesh.n_faces());
  for (auto f : mesh.faces()) {
    int k = 0, idx[3];
    for (auto v : mesh.fv_range(f)) idx[k++] = v.idx();
    const Eigen::Vector3d a = uv.row(idx[0]), b = uv.row(idx[1]), c = uv.row(idx[2]);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double s = domain == Domain::kSphere ? n.dot(a + b + c) : n.z();
    area[f.idx()] = s > 0 ? 0.5 * n.norm() : -1.0;
    total += std::max(area[f.idx()], 0.0);
  }
  const double tiny = flipped_only ? 0.0 : 1e-13 * total / mesh.n_faces();
  for (auto f : mesh.faces()) bad[f.idx()] = area[f.idx()] <= tiny;
  return bad;
}

// Flip-free relaxation of a sphere map (the mean value fallback): each vertex within two rings
// of a flipped or tiny face moves toward the
// area centroid of its star, in a gnomonic chart about it, by the longest of t = 1, ½, ¼, ⅛
// that leaves fewer non-positive faces in its star, or none and a larger smallest one. It
// inflates the faces that near-conformal maps shrink on limbs (down to 1e-23 of the mean at
// 1k vertices) and re-opens faces that rounding flipped there. Returns the sweeps run.
int relax_sphere_map(const Mesh& mesh, Eigen::MatrixXd& S, int max_sweeps) {
  const int n = static_cast<int>(S.rows());
  std::vector<std::vector<std::array<int, 2>>> star(n);  // (j, k): face (i, j, k) counter-clockwise
  for (auto f : mesh.faces()) {
    int k = 0, idx[3];
    for (auto v : mesh.fv_range(f)) idx[k++] = v.idx();
    for (int a = 0; a < 3; ++a) star[idx[a]].push_back({idx[(a + 1) % 3], idx[(a + 2) % 3]});
  }
  auto cross2 = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  };
  int sweep = 0;
  for (; sweep < max_sweeps; ++sweep) {
    const std::vector<char> bad = bad_faces(mesh, S, Domain::kSphere);
    if (std::find(bad.begin(), bad.end(), 1) == bad.end()) break;
    // Only near the bad faces (two rings), so the rest of the map stays as conformal as it is.
    std::vector<char> near(n, 0);
    for (auto f : mesh.faces())
      if (bad[f.idx()])
        for (auto v : mesh.fv_range(f)) near[v.idx()] = 1;
    near = grow_by_rings(mesh, near, 2);
    for (int i = 0; i < n; ++i) {
      if (!near[i]) continue;
      const Eigen::Vector3d c = S.row(i).transpose();
      const Eigen::Vector3d t1 = c.unitOrthogonal(), t2 = c.cross(t1);
      bool chartable = true;
      auto chart = [&](int j) {
        const Eigen::Vector3d p = S.row(j).transpose();
        const double d = p.dot(c);
        if (!(d > 0.1)) chartable = false;
        const Eigen::Vector3d q = p / std::max(d, 0.1) - c;
        return Eigen::Vector2d(q.dot(t1), q.dot(t2));
      };
      std::vector<std::array<Eigen::Vector2d, 2>> tri;
      for (const auto& jk : star[i]) tri.push_back({chart(jk[0]), chart(jk[1])});
      if (!chartable) continue;
      // The star's quality with the vertex at x: non-positive faces, smallest area.
      auto quality = [&](const Eigen::Vector2d& x, int& nonpositive, double& smallest) {
        nonpositive = 0;
        smallest = INFINITY;
        for (const auto& t : tri) {
          const double a = 0.5 * cross2(t[0] - x, t[1] - x);
          nonpositive += a > 0 ? 0 : 1;
          smallest = std::min(smallest, a);
        }
      };
      Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
      double total = 0;
      for (const auto& t : tri) {
        const double a = std::abs(0.5 * cross2(t[0], t[1]));
        centroid += a * (t[0] + t[1]) / 3;
        total += a;
      }
      if (!(total > 0)) continue;
      centroid /= total;
      int bad0;
      double small0;
      quality(Eigen::Vector2d::Zero(), bad0, small0);
      for (double step = 1; step >= 0.125; step *= 0.5) {
        int bad1;
        double small1;
        const Eigen::Vector2d x = step * centroid;
        quality(x, bad1, small1);
        if (bad1 < bad0 || (bad1 == 0 && bad0 == 0 && small1 > small0)) {
          S.row(i) = (c + x.x() * t1 + x.y() * t2).normalized().transpose();
          break;
        }
      }
    }
  }
  return sweep;
}

}  // namespace

int untangle(const Mesh& mesh, Eigen::MatrixXd& uv, Domain domain, int max_rings,
             bool flipped_only) {
  const int n = static_cast<int>(mesh.n_vertices());
  std::vector<char> seen(n, 0);  // vertices of bad faces so far
  std::vector<char> moved(n, 0);
  auto count_moved = [&] { return static_cast<int>(std::count(moved.begin(), moved.end(), 1)); };
  for (int round = 0; round < 6; ++round) {
    const std::vector<char> bad = bad_faces(mesh, uv, domain, flipped_only);
    bool any = false;
    for (auto f : mesh.faces())
      if (bad[f.idx()]) {
        any = true;
        for (auto v : mesh.fv_range(f)) seen[v.idx()] = 1;
      }
    if (!any) return count_moved();
    // Grow by rings so that the rim sits where the map is well resolved; wider each round.
    const std::vector<char> region = grow_by_rings(mesh, seen, std::min(2 + 2 * round, max_rings));
    // Free: region vertices whose neighbours are all in the region (the rim stays fixed);
    // mesh-boundary vertices stay on the circle.
    std::vector<char> free(n, 0);
    for (auto v : mesh.vertices()) {
      if (!region[v.idx()] || mesh.is_boundary(v)) continue;
      bool inner = true;
      for (auto w : mesh.vv_range(v)) inner = inner && region[w.idx()];
      free[v.idx()] = inner;
    }
    // Each connected spot gets its own chart and Tutte solve.
    std::vector<int> comp(n, -1);
    int ncomp = 0;
    for (int s0 = 0; s0 < n; ++s0) {
      if (!free[s0] || comp[s0] >= 0) continue;
      std::vector<int> stack = {s0}, members;
      comp[s0] = ncomp;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        members.push_back(v);
        for (auto w : mesh.vv_range(VertexHandle(v)))
          if (free[w.idx()] && comp[w.idx()] < 0) {
            comp[w.idx()] = ncomp;
            stack.push_back(w.idx());
          }
      }
      if (2 * members.size() > static_cast<size_t>(n))
        throw SolverError("untangling: the folded region covers half the mesh");
      // Chart: gnomonic projection about the spot's centre (sphere), the plane (disk).
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int v : members) c += uv.row(v).transpose();
      Eigen::Vector3d t1 = Eigen::Vector3d::UnitX(), t2 = Eigen::Vector3d::UnitY();
      if (domain == Domain::kSphere) {
        c.normalize();
        t1 = c.unitOrthogonal();
        t2 = c.cross(t1);
      }
      std::vector<int> local(n, -1);
      for (size_t k = 0; k < members.size(); ++k) local[members[k]] = static_cast<int>(k);
      auto chart = [&](int v) {
        Eigen::Vector3d p = uv.row(v).transpose();
        if (domain == Domain::kSphere) p /= std::max(p.dot(c), 1e-3);
        return Eigen::Vector2d(p.dot(t1), p.dot(t2));
      };
      std::vector<Eigen::Triplet<double>> t;
      Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(members.size(), 2);
      for (size_t k = 0; k < members.size(); ++k) {
        int deg = 0;
        for (auto w : mesh.vv_range(VertexHandle(members[k]))) {
          ++deg;
          if (local[w.idx()] >= 0)
            t.emplace_back(static_cast<int>(k), local[w.idx()], -1.0);
          else
            rhs.row(k) += chart(w.idx()).transpose();
        }
        t.emplace_back(static_cast<int>(k), static_cast<int>(k), deg);
      }
      SpMat U(members.size(), members.size());
      U.setFromTriplets(t.begin(), t.end());
      SparseCholesky chol("untangling");
      chol.compute(U);
      const Eigen::MatrixXd X = chol.solve(rhs);
      for (size_t k = 0; k < members.size(); ++k) {
        const int v = members[k];
        if (domain == Domain::kSphere)
          uv.row(v) = (c + X(k, 0) * t1 + X(k, 1) * t2).normalized().transpose();
        else
          uv.row(v) << X(k, 0), X(k, 1), 0.0;
      }
      for (int v : members) moved[v] = 1;
      ++ncomp;
    }
  }
  return count_moved();
}

std::string domain_name(Domain d) {
  return d == Domain::kSphere ? "sphere" : "disk";
}

Domain detect_domain(const Mesh& mesh, const std::string& path) {
  const TopologyInfo t = topology(mesh);
  if (t.components == 1 && t.genus == 0 && t.boundary_loops == 0) return Domain::kSphere;
  if (t.components == 1 && t.genus == 0 && t.boundary_loops == 1) return Domain::kDisk;
  throw TopologyError(file_message(
      path, "no canonical domain for " + describe_topology(t) +
                " (need genus 0 with 0 boundary loops for the sphere or 1 for the disk)"));
}

namespace {
SpMat sphere_laplacian(const Mesh& mesh, const SphereMapOptions& options,
                       ConformalSolveReport* report) {
  if (options.laplacian == SphereLaplacian::kCotan) return cotan_laplacian(mesh);
  int flips = 0;
  SpMat L = intrinsic_delaunay_laplacian(mesh, &flips);
  if (report) report->intrinsic_flips = flips;
  return L;
}
}  // namespace

Eigen::MatrixXd spherical_conformal_map(const Mesh& mesh, const SphereMapOptions& options,
                                        ConformalSolveReport* report) {
  if (detect_domain(mesh, "") != Domain::kSphere)
    throw TopologyError("spherical_conformal_map: mesh is not a closed genus-0 surface");
  const int n = static_cast<int>(mesh.n_vertices());
  const SpMat L = sphere_laplacian(mesh, options, report);

  const Puncture pu = choose_puncture(mesh);
  const FaceHandle puncture = pu.face;
  const int(&tri)[3] = pu.vertex;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, 2);
  for (int k = 0; k < 3; ++k) P.row(tri[k]) = pu.position[k].transpose();
  std::vector<char> free(n, 1);
  for (int i : tri) free[i] = 0;
  double max_res = harmonic_extension(L, free, P, "sphere map (punctured Laplace solve)");

  Eigen::MatrixXd S = plane_to_sphere(mesh, puncture, P);
  // The puncture now sits at the south pole; correct that hemisphere first.
  double side = -1;
  for (int pass = 0; pass < options.correction_passes; ++pass, side = -side)
    max_res = std::max(max_res, correct_hemisphere(L, S, side, options.overlap));
  S.rowwise().normalize();
  const int untangled = finish_embedding(mesh, S, Domain::kSphere, "sphere map");
  if (report) {
    report->untangled_vertices = untangled;
    report->puncture_face = puncture.idx();
    report->max_residual = max_res;
  }
  return S;
}

namespace {

// The mean value maps are bijections, so only faces that rounding actually flipped need the
// untangler (not the tiny ones it would also re-place). Returns the vertices it moved; throws
// naming `what` when flips remain.
int untangle_flips(const Mesh& mesh, Eigen::MatrixXd& uv, Domain domain, const std::string& what) {
  if (count_flips(mesh, uv, domain) == 0) return 0;
  const int untangled = untangle(mesh, uv, domain, 12, true);
  if (count_flips(mesh, uv, domain) > 0)
    throw SolverError(what + ": flipped triangles remain after untangling");
  return untangled;
}

}  // namespace

Eigen::MatrixXd mean_value_spherical_map(const Mesh& mesh, const SphereMapOptions& options,
                                         ConformalSolveReport* report) {
  if (detect_domain(mesh, "") != Domain::kSphere)
    throw TopologyError("mean_value_spherical_map: mesh is not a closed genus-0 surface");
  const int n = static_cast<int>(mesh.n_vertices());
  const Puncture pu = choose_puncture(mesh);
  std::vector<char> fixed(n, 0);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, 2);
  for (int k = 0; k < 3; ++k) {
    P.row(pu.vertex[k]) = pu.position[k].transpose();
    fixed[pu.vertex[k]] = 1;
  }
  double max_res = mean_value_embedding(mesh, fixed, P, "sphere map (mean value)");
  Eigen::MatrixXd S = plane_to_sphere(mesh, pu.face, P);
  // FLASH's hemisphere corrections make it conformal; each is kept only if it folds nothing.
  const SpMat L = sphere_laplacian(mesh, options, report);
  double side = -1;
  int kept = 0;
  for (int pass = 0; pass < options.correction_passes; ++pass, side = -side) {
    Eigen::MatrixXd T = S;
    const double res = correct_hemisphere(L, T, side, options.overlap);
    T.rowwise().normalize();
    if (T.allFinite() && count_flips(mesh, T, Domain::kSphere) == 0) {
      S = std::move(T);
      max_res = std::max(max_res, res);
      ++kept;
    }
  }
  S.rowwise().normalize();
  // The plane map is a bijection, but limbs shrink in it as in any near-conformal map (camel
  // at 1k: faces down to 1e-23 of the mean area), and rounding flips some of them (dino, man).
  // Relaxation inflates them; untangling, which also re-places tiny faces, then runs only
  // where a face is still flipped.
  const int sweeps = relax_sphere_map(mesh, S, 200);
  const int untangled = untangle_flips(mesh, S, Domain::kSphere, "sphere map (mean value)");
  if (report) {
    report->untangled_vertices = untangled;
    report->puncture_face = pu.face.idx();
    report->max_residual = max_res;
    report->iterations = kept;
    report->relaxation_sweeps = sweeps;
  }
  return S;
}

namespace {

// Boundary-first flattening's boundary (Sawhney & Crane 2017): the loop's vertices on the unit
// circle, counter-clockwise, spaced by the conformally scaled boundary lengths that make the
// flattened boundary a circle; the other rows of X stay zero. L is the cotan Laplacian. No
// boundary edge gets less than `min_share` of its share by arc length.
// Boundary edge lengths ℓ_i between loop[i] and loop[i + 1].
Eigen::VectorXd edge_lengths(const Mesh& mesh, const std::vector<int>& loop) {
  const int nb = static_cast<int>(loop.size());
  Eigen::VectorXd len(nb);
  for (int i = 0; i < nb; ++i)
    len[i] =
        (mesh.point(VertexHandle(loop[i])) - mesh.point(VertexHandle(loop[(i + 1) % nb]))).norm();
  return len;
}

// #V x 2, the loop's vertices on the unit circle counter-clockwise, spaced in proportion to
// `len` (len[i] between loop[i] and loop[i + 1]); the other rows zero.
Eigen::MatrixXd circle_by_length(const Mesh& mesh, const std::vector<int>& loop,
                                 const Eigen::VectorXd& len) {
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(mesh.n_vertices(), 2);
  const double total = len.sum();
  double s = 0;
  for (size_t i = 0; i < loop.size(); ++i) {
    const double phi = 2 * M_PI * s / total;
    X.row(loop[i]) << std::cos(phi), std::sin(phi);
    s += len[static_cast<Eigen::Index>(i)];
  }
  return X;
}

struct CircleBoundary {
  Eigen::MatrixXd X;  ///< #V x 2
  int iterations = 0;
  double change = 0, max_residual = 0;
};

CircleBoundary bff_circle_boundary(const Mesh& mesh, const SpMat& L, const std::vector<int>& loop,
                                   const DiskMapOptions& options, double min_share = 0) {
  const int n = static_cast<int>(mesh.n_vertices());
  const int nb = static_cast<int>(loop.size());
  // Angle defects: Ω = 2π − Σθ inside, k = π − Σθ on the boundary (geodesic curvature).
  const Eigen::VectorXd angle = opposite_angles(mesh);
  Eigen::VectorXd defect = Eigen::VectorXd::Constant(n, 2 * M_PI);
  std::vector<char> on_boundary(n, 0);
  for (int v : loop) on_boundary[v] = 1;
  for (int v : loop) defect[v] = M_PI;
  for (auto h : mesh.halfedges()) {
    if (mesh.is_boundary(h)) continue;
    // The angle opposite h sits at the vertex at the tip of next(h).
    defect[mesh.to_vertex_handle(mesh.next_halfedge_handle(h)).idx()] -= angle[h.idx()];
  }
  const Eigen::VectorXd len = edge_lengths(mesh, loop);

  // Neumann problem L u = b with u(loop[0]) = 0 to remove the constant kernel:
  // b = −Ω inside (flatten), b = k̃ − k on the boundary.
  std::vector<int> index(n, -1);
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (i != loop[0]) index[i] = m++;
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < L.outerSize(); ++k)
    for (SpMat::InnerIterator it(L, k); it; ++it)
      if (index[it.row()] >= 0 && index[it.col()] >= 0)
        t.emplace_back(index[it.row()], index[it.col()], it.value());
  SpMat A(m, m);
  A.setFromTriplets(t.begin(), t.end());
  SparseCholesky chol("disk map (boundary-first flattening)");
  chol.compute(A);

  Eigen::VectorXd new_len = len, u = Eigen::VectorXd::Zero(n);
  double change = 0, max_res = 0;
  int it = 0;
  for (; it < options.max_iterations; ++it) {
    // Circle: turning angle proportional to the dual boundary length, summing to 2π.
    const double total = new_len.sum();
    Eigen::VectorXd b(m);
    for (int i = 0; i < n; ++i)
      if (index[i] >= 0) b[index[i]] = on_boundary[i] ? 0.0 : -defect[i];
    for (int i = 0; i < nb; ++i) {
      const double dual = 0.5 * (new_len[(i + nb - 1) % nb] + new_len[i]);
      const double k_target = 2 * M_PI * dual / total;
      if (index[loop[i]] >= 0) b[index[loop[i]]] = k_target - defect[loop[i]];
    }
    const Eigen::VectorXd x = chol.solve(b);
    max_res = std::max(max_res, (A * x - b).norm() / std::max(b.norm(), 1e-300));
    for (int i = 0; i < n; ++i) u[i] = index[i] >= 0 ? x[index[i]] : 0.0;
    Eigen::VectorXd next(nb);
    for (int i = 0; i < nb; ++i)
      next[i] = std::exp(0.5 * (u[loop[i]] + u[loop[(i + 1) % nb]])) * len[i];
    next *= len.sum() / next.sum();  // the overall scale is irrelevant
    change = (next - new_len).norm() / new_len.norm();
    new_len = next;
    if (change < options.tolerance) {
      ++it;
      break;
    }
  }

  // Boundary on the unit circle by conformal arc length, counter-clockwise.
  CircleBoundary out;
  out.iterations = it;
  out.change = change;
  out.max_residual = max_res;
  out.X = circle_by_length(mesh, loop, new_len.cwiseMax(min_share * len));
  return out;
}

}  // namespace

Eigen::MatrixXd mean_value_disk_map(const Mesh& mesh, const DiskMapOptions& options,
                                    ConformalSolveReport* report) {
  if (detect_domain(mesh, "") != Domain::kDisk)
    throw TopologyError(
        "mean_value_disk_map: mesh is not a genus-0 surface with one boundary loop");
  const int n = static_cast<int>(mesh.n_vertices());
  const std::vector<int> loop = boundary_loop(mesh);
  const SpMat L = cotan_laplacian(mesh);
  std::vector<char> fixed(n, 0), free(n, 1);
  for (int v : loop) fixed[v] = 1, free[v] = 0;
  // The boundary where boundary-first flattening puts it, the conformal boundary
  // correspondence, but with no edge below `floor` of its share by arc length: at a sharp
  // corner that correspondence packs boundary vertices 1e-10 apart, and rounding then folds
  // even a mean value map (CGAL's poly2x^2+y^2 at 5k). Floor 1 is the arc length itself. On
  // the circle (convex) the mean value embedding is a bijection; it is then moved toward the
  // harmonic extension of the same boundary as far as no face flips (a flip-free map with the
  // boundary fixed on a convex curve is a bijection too).
  for (double floor : {0.0, 0.01, 0.1, 1.0}) {
    CircleBoundary b;
    if (floor < 1.0) {
      try {
        b = bff_circle_boundary(mesh, L, loop, options, floor);
      } catch (const SolverError&) {
        continue;
      }
      if (!b.X.allFinite()) continue;
    } else {  // by arc length, which needs no solve
      b.X = circle_by_length(mesh, loop, edge_lengths(mesh, loop));
    }
    Eigen::MatrixXd P = b.X, H = b.X;
    double res = mean_value_embedding(mesh, fixed, P, "disk map (mean value)");
    res = std::max(res, harmonic_extension(L, free, H, "disk map (harmonic extension)"));
    // Both enclose the same boundary polygon, so both are mirrored or neither.
    orient_plane(mesh, P);
    orient_plane(mesh, H);
    Eigen::MatrixXd uv = Eigen::MatrixXd::Zero(n, 3);
    uv.leftCols(2) = P;
    double share = -1;  // the first step toward H, down to none, that flips nothing
    for (double s : {1.0, 0.5, 0.25, 0.125, 0.0}) {
      Eigen::MatrixXd T = uv;
      T.leftCols(2) += s * (H - P);
      if (T.allFinite() && count_flips(mesh, T, Domain::kDisk) == 0) {
        uv = std::move(T);
        share = s;
        break;
      }
    }
    if (share < 0 && floor < 1.0) continue;
    // The arc-length boundary's mean value map has no flips but from rounding.
    const int untangled = untangle_flips(mesh, uv, Domain::kDisk, "disk map (mean value)");
    if (report) {
      report->max_residual = std::max(res, b.max_residual);
      report->iterations = b.iterations;
      report->fixed_point_change = b.change;
      report->untangled_vertices = untangled;
      report->harmonic_share = std::max(share, 0.0);
      report->boundary_floor = floor;
    }
    return uv;
  }
  return {};  // not reached: the arc-length floor returns or throws
}

Eigen::MatrixXd disk_conformal_map(const Mesh& mesh, const DiskMapOptions& options,
                                   ConformalSolveReport* report) {
  if (detect_domain(mesh, "") != Domain::kDisk)
    throw TopologyError("disk_conformal_map: mesh is not a genus-0 surface with one boundary loop");
  const int n = static_cast<int>(mesh.n_vertices());
  const SpMat L = cotan_laplacian(mesh);
  const std::vector<int> loop = boundary_loop(mesh);
  CircleBoundary b = bff_circle_boundary(mesh, L, loop, options);
  Eigen::MatrixXd& X = b.X;
  std::vector<char> free(n, 1);
  for (int v : loop) free[v] = 0;
  double max_res =
      std::max(b.max_residual, harmonic_extension(L, free, X, "disk map (harmonic extension)"));
  Eigen::MatrixXd uv = Eigen::MatrixXd::Zero(n, 3);
  uv.leftCols(2) = X;
  const int untangled = finish_embedding(mesh, uv, Domain::kDisk, "disk map");
  if (report) {
    report->untangled_vertices = untangled;
    report->iterations = b.iterations;
    report->fixed_point_change = b.change;
    report->max_residual = max_res;
  }
  return uv;
}

int finish_embedding(const Mesh& mesh, Eigen::MatrixXd& uv, Domain domain,
                     const std::string& what) {
  if (!uv.allFinite()) throw SolverError(what + ": non-finite vertex positions");
  const int untangled = untangle(mesh, uv, domain);
  if (count_flips(mesh, uv, domain) > 0)
    throw SolverError(what + ": flipped triangles remain after untangling");
  return untangled;
}

int count_flips(const Mesh& mesh, const Eigen::MatrixXd& uv, Domain domain) {
  int flips = 0;
  for (auto f : mesh.faces()) {
    int k = 0, idx[3];
    for (auto v : mesh.fv_range(f)) idx[k++] = v.idx();
    const Eigen::Vector3d a = uv.row(idx[0]), b = uv.row(idx[1]), c = uv.row(idx[2]);
    const double s =
        domain == Domain::kSphere ? (b - a).cross(c - a).dot(a + b + c) : (b - a).cross(c - a).z();
    if (!(s > 0)) ++flips;
  }
  return flips;
}

ConformalQuality conformal_quality(const Mesh& mesh, const Eigen::MatrixXd& uv, Domain domain) {
  ConformalQuality q;
  std::vector<double> errors;
  errors.reserve(3 * mesh.n_faces());
  double area_mesh = 0, area_uv = 0, dil = 0;
  std::vector<double> am, au;
  for (auto f : mesh.faces()) {
    int k = 0, idx[3];
    for (auto v : mesh.fv_range(f)) idx[k++] = v.idx();
    Eigen::Vector3d p[3], w[3];
    for (int i = 0; i < 3; ++i) {
      p[i] = to_eigen(mesh.point(VertexHandle(idx[i])));
      w[i] = uv.row(idx[i]).transpose();
    }
    auto corner = [](const Eigen::Vector3d* x, int i) {
      const Eigen::Vector3d a = x[(i + 1) % 3] - x[i], b = x[(i + 2) % 3] - x[i];
      return std::atan2(a.cross(b).norm(), a.dot(b));
    };
    for (int i = 0; i < 3; ++i)
      errors.push_back(std::abs(corner(p, i) - corner(w, i)) * 180 / M_PI);
    const double A0 = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    const double A1 = 0.5 * (w[1] - w[0]).cross(w[2] - w[0]).norm();
    am.push_back(A0);
    au.push_back(A1);
    area_mesh += A0;
    area_uv += A1;
    // Affine map between the triangles in their own orthonormal frames; K = σ₁/σ₂.
    auto frame2d = [](const Eigen::Vector3d* x, Eigen::Matrix2d& E) {
      const Eigen::Vector3d e1 = x[1] - x[0], e2 = x[2] - x[0];
      const Eigen::Vector3d t1 = e1.normalized();
      const Eigen::Vector3d t2 = (e2 - e2.dot(t1) * t1).normalized();
      E << e1.dot(t1), e2.dot(t1), e1.dot(t2), e2.dot(t2);
    };
    Eigen::Matrix2d E0, E1;
    frame2d(p, E0);
    frame2d(w, E1);
    const Eigen::Matrix2d J = E1 * E0.inverse();
    const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(J).singularValues();
    dil += A0 * (sv[1] > 0 ? sv[0] / sv[1] : 1e9);
  }
  std::sort(errors.begin(), errors.end());
  double sum = 0;
  for (double e : errors) sum += e;
  q.mean_angle_error_deg = sum / errors.size();
  q.p99_angle_error_deg = errors[static_cast<size_t>(0.99 * (errors.size() - 1))];
  q.max_angle_error_deg = errors.back();
  q.flipped_triangles = count_flips(mesh, uv, domain);
  q.mean_dilatation = dil / area_mesh;
  Eigen::ArrayXd l(am.size());
  for (size_t i = 0; i < am.size(); ++i) l[i] = std::log((au[i] / area_uv) / (am[i] / area_mesh));
  q.area_log_std = std::sqrt((l - l.mean()).square().mean());
  if (domain == Domain::kSphere) {
    for (Eigen::Index i = 0; i < uv.rows(); ++i)
      q.max_radius_error = std::max(q.max_radius_error, std::abs(uv.row(i).norm() - 1));
  } else {
    for (int v : boundary_loop(mesh))
      q.max_radius_error = std::max(q.max_radius_error, std::abs(uv.row(v).norm() - 1));
  }
  return q;
}

}  // namespace bonnet
