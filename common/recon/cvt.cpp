#include "recon/cvt.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "core/errors.h"
#include "geometry/quality.h"
#include "raster/density.h"

namespace bonnet {

namespace {

using Vec3 = Eigen::Vector3d;

// Convex hull facets (triangulated) of 3D points, as point indices.
std::vector<std::array<int, 3>> convex_hull(const Eigen::MatrixXd& P, std::vector<Vec3>* normals) {
  const int n = static_cast<int>(P.rows());
  std::vector<coordT> coords(3 * static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) coords[3 * i + k] = P(i, k);
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, stderr);
  char flags[] = "qhull Qt";
  const int code = qh_new_qhull(qh, 3, n, coords.data(), False, flags, nullptr, stderr);
  std::vector<std::array<int, 3>> tris;
  if (code == 0) {
    facetT* facet;
    vertexT *vertex, **vertexp;
    FORALLfacets {
      std::array<int, 3> t{};
      int k = 0;
      FOREACHvertex_(facet->vertices) {
        if (k < 3) t[k] = qh_pointid(qh, vertex->point);
        ++k;
      }
      if (k != 3) continue;
      tris.push_back(t);
      if (normals) normals->push_back(Vec3(facet->normal[0], facet->normal[1], facet->normal[2]));
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong, totlong;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (code != 0) throw SolverError("cvt: Qhull failed (code " + std::to_string(code) + ")");
  return tris;
}

// Uniform double in [0, 1) from 53 random bits (the same on every platform, unlike
// std::uniform_real_distribution).
double uniform(std::mt19937_64& gen) {
  return static_cast<double>(gen() >> 11) * 0x1.0p-53;
}

struct Accumulator {
  Eigen::MatrixXd sum;
  Eigen::VectorXd weight;
  // Adds the density-weighted triangle (v1, v2, v3) with densities d to site p; `n` the
  // direction that makes its area positive.
  void add(int p, const Vec3& v1, const Vec3& v2, const Vec3& v3, double d1, double d2, double d3,
           const Vec3& n) {
    const double A = 0.5 * (v2 - v1).cross(v3 - v1).dot(n);
    const double ds = d1 + d2 + d3;
    const double w = ds / 3.0 * A;
    const Vec3 c =
        ((2 * d1 + d2 + d3) * v1 + (d1 + 2 * d2 + d3) * v2 + (d1 + d2 + 2 * d3) * v3) / (4 * ds);
    sum.row(p) += w * c.transpose();
    weight[p] += w;
  }
};

Vec3 circumcentre_2d(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double d =
      2 * (a.x() * (b.y() - c.y()) + b.x() * (c.y() - a.y()) + c.x() * (a.y() - b.y()));
  const double a2 = a.head<2>().squaredNorm(), b2 = b.head<2>().squaredNorm(),
               c2 = c.head<2>().squaredNorm();
  return {(a2 * (b.y() - c.y()) + b2 * (c.y() - a.y()) + c2 * (a.y() - b.y())) / d,
          (a2 * (c.x() - b.x()) + b2 * (a.x() - c.x()) + c2 * (b.x() - a.x())) / d, 0.0};
}

// One Lloyd iteration with the weight 𝔡^exponent: new sites (first n rows of P are the sites;
// on the disk the rest are their reflections). Returns the moved sites. A CVT's point density
// goes as the square root of its weight in 2D, so exponent 2 keeps the density 𝔡 the seeding
// drew, and 𝔡 itself (the paper's formula, the default) drains small compressed spots; the
// measurements are in docs/design.md#cvt.
Eigen::MatrixXd lloyd_step(const Representation& rep, const Eigen::MatrixXd& sites,
                           double exponent) {
  const int n = static_cast<int>(sites.rows());
  const bool sphere = is_sphere(rep);
  Eigen::MatrixXd P = sites;
  Eigen::MatrixXi T;
  std::vector<int> origin(n);
  for (int i = 0; i < n; ++i) origin[i] = i;
  if (sphere) {
    T = spherical_delaunay(P);
  } else {
    // Reflect points near the circle so that boundary cells are bounded.
    const double spacing = std::sqrt(M_PI / n);
    std::vector<int> near;  // reflected point n + k mirrors site near[k]
    for (int i = 0; i < n; ++i)
      if (P.row(i).head<2>().norm() > 1 - 3 * spacing) near.push_back(i);
    P.conservativeResize(n + static_cast<Eigen::Index>(near.size()), 3);
    for (size_t k = 0; k < near.size(); ++k) {
      const Eigen::RowVector3d p = sites.row(near[k]);
      P.row(n + static_cast<Eigen::Index>(k)) = p / std::max(p.squaredNorm(), 1e-12);
    }
    T = planar_delaunay(P.leftCols<2>());
    origin.insert(origin.end(), near.begin(), near.end());
  }
  // Circumcentres and densities.
  Eigen::MatrixXd C(T.rows(), 3);
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    const Vec3 a = P.row(T(t, 0)), b = P.row(T(t, 1)), c = P.row(T(t, 2));
    C.row(t) = sphere ? Vec3((b - a).cross(c - a).normalized()) : circumcentre_2d(a, b, c);
  }
  // The weights' scale cancels in the centroids, so --density-scale does not enter.
  const Eigen::VectorXd dP = (exponent * log_density_on_domain(rep, P.topRows(n)).array()).exp();
  const Eigen::VectorXd dC = (exponent * log_density_on_domain(rep, C).array()).exp();
  auto density = [&](int i) { return dP[origin[i]]; };  // a reflection has its site's density
  Accumulator acc{Eigen::MatrixXd::Zero(n, 3), Eigen::VectorXd::Zero(n)};
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    const Vec3 c = C.row(t);
    for (int k = 0; k < 3; ++k) {
      const int p = T(t, k), q = T(t, (k + 1) % 3), r = T(t, (k + 2) % 3);
      if (p >= n) continue;
      const Vec3 vp = P.row(p), vq = P.row(q), vr = P.row(r);
      const Vec3 mq = 0.5 * (vp + vq), mr = 0.5 * (vp + vr);
      const double dp = dP[p], dq = 0.5 * (dp + density(q)), dr = 0.5 * (dp + density(r));
      const Vec3 nrm = sphere ? Vec3(vp) : Vec3::UnitZ();
      // The part of p's cell inside triangle t: (p, m_pq, c) and (p, c, m_pr).
      acc.add(p, vp, mq, c, dp, dq, dC[t], nrm);
      acc.add(p, vp, c, mr, dp, dC[t], dr, nrm);
    }
  }
  Eigen::MatrixXd next = sites;
  for (int i = 0; i < n; ++i) {
    if (!(acc.weight[i] > 0)) continue;
    Vec3 c = acc.sum.row(i).transpose() / acc.weight[i];
    if (sphere) {
      c.normalize();
    } else {
      c.z() = 0;
      const double r = c.head<2>().norm();
      if (r > 1 - 1e-6) c.head<2>() *= (1 - 1e-6) / r;
    }
    if (c.allFinite()) next.row(i) = c.transpose();
  }
  return next;
}

// The Delaunay triangulation of the disk points ends at their convex hull, whose edge
// carries slivers (near-collinear boundary points); their h is meaningless and stalls the flow.
// Removes boundary triangles with a corner under 15° whose third vertex is interior (so the
// mesh stays a disk), a few rounds.
Eigen::MatrixXi drop_boundary_slivers(const Eigen::MatrixXd& P, Eigen::MatrixXi T) {
  for (int round = 0; round < 4; ++round) {
    std::map<std::pair<int, int>, int> edge_count;
    for (Eigen::Index f = 0; f < T.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = T(f, k), b = T(f, (k + 1) % 3);
        ++edge_count[{std::min(a, b), std::max(a, b)}];
      }
    std::vector<char> on_boundary(P.rows(), 0);
    for (const auto& [e, c] : edge_count)
      if (c == 1) on_boundary[e.first] = on_boundary[e.second] = 1;
    std::vector<char> drop(T.rows(), 0);
    std::vector<char> touched(P.rows(), 0);
    int dropped = 0;
    for (Eigen::Index f = 0; f < T.rows(); ++f) {
      int boundary_edges = 0, apex = -1;
      for (int k = 0; k < 3; ++k) {
        const int a = T(f, k), b = T(f, (k + 1) % 3);
        if (edge_count[{std::min(a, b), std::max(a, b)}] == 1) {
          ++boundary_edges;
          apex = T(f, (k + 2) % 3);
        }
      }
      if (boundary_edges != 1 || on_boundary[apex] || touched[apex]) continue;
      if (min_corner_angle(P.row(T(f, 0)), P.row(T(f, 1)), P.row(T(f, 2))) >= 15 * M_PI / 180)
        continue;
      drop[f] = 1;
      touched[apex] = 1;  // one removal per new boundary vertex and round
      ++dropped;
    }
    if (dropped == 0) break;
    Eigen::MatrixXi kept(T.rows() - dropped, 3);
    for (Eigen::Index f = 0, k = 0; f < T.rows(); ++f)
      if (!drop[f]) kept.row(k++) = T.row(f);
    T = kept;
  }
  return T;
}

}  // namespace

Eigen::MatrixXi spherical_delaunay(const Eigen::MatrixXd& points) {
  const auto tris = convex_hull(points, nullptr);
  Eigen::MatrixXi T(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t) {
    std::array<int, 3> f = tris[t];
    const Vec3 a = points.row(f[0]), b = points.row(f[1]), c = points.row(f[2]);
    if ((b - a).cross(c - a).dot(a + b + c) < 0) std::swap(f[1], f[2]);
    T.row(static_cast<Eigen::Index>(t)) << f[0], f[1], f[2];
  }
  return T;
}

Eigen::MatrixXi planar_delaunay(const Eigen::MatrixXd& points) {
  // Lower convex hull of the points lifted to the paraboloid z = x² + y².
  Eigen::MatrixXd L(points.rows(), 3);
  L.leftCols<2>() = points.leftCols<2>();
  L.col(2) = points.leftCols<2>().rowwise().squaredNorm();
  std::vector<Vec3> normals;
  const auto tris = convex_hull(L, &normals);
  std::vector<std::array<int, 3>> lower;
  for (size_t t = 0; t < tris.size(); ++t) {
    if (!(normals[t].z() < 0)) continue;
    std::array<int, 3> f = tris[t];
    const Eigen::Vector2d a = points.row(f[0]).head<2>(), b = points.row(f[1]).head<2>(),
                          c = points.row(f[2]).head<2>();
    const double cross = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (cross == 0) continue;
    if (cross < 0) std::swap(f[1], f[2]);
    lower.push_back(f);
  }
  Eigen::MatrixXi T(static_cast<Eigen::Index>(lower.size()), 3);
  for (size_t t = 0; t < lower.size(); ++t)
    T.row(static_cast<Eigen::Index>(t)) << lower[t][0], lower[t][1], lower[t][2];
  return T;
}

namespace {
// The tensor's h averaged over each face T (#F × 3 into P): its mean at the n² centres of
// the face's regular n-fold subdivision (on the sphere, projected onto it), so that a face
// asks for the mean curvature over its area rather than at one point.
Eigen::VectorXd face_mean_h(const Representation& rep, const Eigen::MatrixXd& P,
                            const Eigen::MatrixXi& T, bool sphere, int n) {
  std::vector<Eigen::Vector2d> bary;  // (u, v) of b − a, c − a
  for (int i = 0; i < n; ++i)
    for (int j = 0; i + j < n; ++j) {
      bary.emplace_back((i + 1.0 / 3) / n, (j + 1.0 / 3) / n);  // upright sub-triangle
      if (i + j < n - 1) bary.emplace_back((i + 2.0 / 3) / n, (j + 2.0 / 3) / n);
    }
  const Eigen::Index F = T.rows(), k = static_cast<Eigen::Index>(bary.size());
  Eigen::MatrixXd Q(F * k, 3);
  for (Eigen::Index f = 0; f < F; ++f) {
    const Vec3 a = P.row(T(f, 0)), b = P.row(T(f, 1)), c = P.row(T(f, 2));
    for (Eigen::Index s = 0; s < k; ++s) {
      const Vec3 q =
          a + bary[static_cast<size_t>(s)][0] * (b - a) + bary[static_cast<size_t>(s)][1] * (c - a);
      Q.row(f * k + s) = (sphere ? Vec3(q.normalized()) : q).transpose();
    }
  }
  const Eigen::VectorXd v = values_on_domain(rep, Q).col(0);
  return Eigen::Map<const Eigen::MatrixXd>(v.data(), k, F).colwise().mean().transpose();
}
}  // namespace

CvtResult cvt_from_representation(const Representation& rep, const CvtOptions& o) {
  if (o.iterations < 0 || !(o.density_scale > 0) || !(o.tolerance >= 0) ||
      !(o.lloyd_exponent >= 0 && o.lloyd_exponent <= 4) || o.h_subdivision < 0)
    throw InvalidInputError(
        "cvt: iterations >= 0, density scale > 0, tolerance >= 0, Lloyd exponent in [0, 4] "
        "and h subdivision >= 0 required");
  const bool sphere = is_sphere(rep);
  const double m = o.density_scale;

  const DensityGrid grid = density_grid(rep, m);
  const Eigen::MatrixXd& GV = grid.vertices;
  const Eigen::MatrixXi& GF = grid.faces;
  const Eigen::VectorXd& expected = grid.expected;
  CvtResult res;
  res.expected_points = expected.sum();
  if (!std::isfinite(res.expected_points) || res.expected_points < o.min_points ||
      res.expected_points > o.max_points)
    throw InvalidInputError("cvt: the density gives " + std::to_string(res.expected_points) +
                            " points, outside [" + std::to_string(o.min_points) + ", " +
                            std::to_string(o.max_points) + "]");

  // Random samples, deterministic given the seed.
  std::mt19937_64 gen(o.seed);
  std::vector<Vec3> samples;
  samples.reserve(static_cast<size_t>(res.expected_points * 1.1) + 16);
  for (Eigen::Index f = 0; f < GF.rows(); ++f) {
    const double x = expected[f];
    const int count = static_cast<int>(std::floor(x)) + (uniform(gen) < x - std::floor(x) ? 1 : 0);
    const Vec3 a = GV.row(GF(f, 0)), b = GV.row(GF(f, 1)), c = GV.row(GF(f, 2));
    for (int k = 0; k < count; ++k) {
      double u = uniform(gen), v = uniform(gen);
      if (u + v > 1) {
        u = 1 - u;
        v = 1 - v;
      }
      Vec3 p = a + u * (b - a) + v * (c - a);
      samples.push_back(sphere ? Vec3(p.normalized()) : p);
    }
  }
  Eigen::MatrixXd P(static_cast<Eigen::Index>(samples.size()), 3);
  for (size_t i = 0; i < samples.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = samples[i];
  const int n = static_cast<int>(P.rows());
  const double spacing = std::sqrt((sphere ? 4 * M_PI : M_PI) / n);

  for (int it = 0; it < o.iterations; ++it) {
    const Eigen::MatrixXd next = lloyd_step(rep, P, o.lloyd_exponent);
    res.last_move = (next - P).rowwise().norm().mean() / spacing;
    P = next;
    res.iterations = it + 1;
    if (res.last_move <= o.tolerance) break;
  }
  res.converged = res.last_move <= o.tolerance;

  Eigen::MatrixXi T = sphere ? spherical_delaunay(P) : planar_delaunay(P.leftCols<2>());
  if (!sphere) {
    P.col(2).setZero();
    T = drop_boundary_slivers(P, T);
  }
  res.mesh = mesh_from_matrices(P, T);
  // Target h at face centroids, rescaled for the density realized; area shares ∝ 𝔡·Ã.
  const Eigen::Index F = T.rows();
  Eigen::MatrixXd fc(F, 3);
  Eigen::VectorXd fa(F);
  double min_angle = M_PI;
  int good = 0;
  for (Eigen::Index f = 0; f < F; ++f) {
    const Vec3 a = P.row(T(f, 0)), b = P.row(T(f, 1)), c = P.row(T(f, 2));
    const Vec3 g = (a + b + c) / 3.0;
    fc.row(f) = (sphere ? Vec3(g.normalized()) : g).transpose();
    fa[f] = triangle_area(a, b, c);
    const double worst = min_corner_angle(a, b, c);
    min_angle = std::min(min_angle, worst);
    good += worst >= 25 * M_PI / 180 ? 1 : 0;
  }
  res.min_angle_deg = min_angle * 180 / M_PI;
  res.fraction_min_angle_ge_25 = static_cast<double>(good) / static_cast<double>(F);
  if (is_coords(rep)) {  // the surface itself: the coordinate channels at the sites
    res.positions = values_on_domain(rep, P);
    res.target_h = Eigen::VectorXd::Zero(F);
    res.target_area = fa * (rep.surface_area / fa.sum());
    return res;
  }
  const Eigen::MatrixXd vals = values_on_domain(rep, fc);
  const Eigen::VectorXd w = vals.col(1).array().exp().matrix().cwiseProduct(fa);
  const int sub = o.h_subdivision > 0 ? o.h_subdivision : (sphere ? 3 : 1);
  const Eigen::VectorXd h =
      sub > 1 ? face_mean_h(rep, P, T, sphere, sub) : Eigen::VectorXd(vals.col(0));
  res.target_area = w * (rep.surface_area / w.sum());
  // h is a half-density: the tensor's, from an equal-area remesh, is at its mean face area
  // Ā = surface area / 2V, and each face takes it to its own target area, h_f = value·√(A*_f/Ā)
  // (docs/design.md#cvt). Cvt's faces are not equal (std log of the target areas ≈ 0.2).
  const double mean_area = rep.surface_area / (2.0 * static_cast<double>(rep.vertex_count));
  res.target_h = h.cwiseProduct((res.target_area / mean_area).cwiseSqrt());
  return res;
}

}  // namespace bonnet
