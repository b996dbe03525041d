#include "raster/representation.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <nanoflann.hpp>

#include "core/errors.h"
#include "core/version.h"
#include "geometry/curvature.h"
#include "geometry/quality.h"
#include "raster/disk_grid.h"
#include "raster/icosphere_grid.h"

namespace bonnet {

namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using KDTree = nanoflann::KDTreeEigenMatrixAdaptor<Points>;

// Inverse-distance-weighted values of `values` (at `samples`) at every query point; with
// `range`, also the least and the largest of the k values each one weighs (#queries x 2).
Eigen::VectorXd idw(const KDTree& tree, const Eigen::VectorXd& values,
                    const Eigen::MatrixXd& queries, int k, double power,
                    Eigen::MatrixXd* range = nullptr) {
  k = std::min<int>(k, static_cast<int>(values.size()));
  Eigen::VectorXd out(queries.rows());
  std::vector<KDTree::IndexType> idx(k);
  std::vector<double> d2(k);
  if (range) range->resize(queries.rows(), 2);
  for (Eigen::Index q = 0; q < queries.rows(); ++q) {
    const Eigen::Vector3d p = queries.row(q).transpose();
    tree.query(p.data(), k, idx.data(), d2.data());
    if (range) {
      double lo = values[idx[0]], hi = lo;
      for (int i = 1; i < k; ++i) {
        lo = std::min(lo, values[idx[i]]);
        hi = std::max(hi, values[idx[i]]);
      }
      (*range)(q, 0) = lo;
      (*range)(q, 1) = hi;
    }
    double wsum = 0, vsum = 0;
    for (int i = 0; i < k; ++i) {
      if (d2[i] < 1e-30) {  // on a sample: take it
        wsum = 1;
        vsum = values[idx[i]];
        break;
      }
      const double w = std::pow(d2[i], -0.5 * power);
      wsum += w;
      vsum += w * values[idx[i]];
    }
    out[q] = vsum / wsum;
  }
  return out;
}

// Normalized (sphere) or plain (disk) face barycentres of a parameterization.
Points face_points(const Mesh& mesh, const Eigen::MatrixXd& uv, bool normalize) {
  Points P(mesh.n_faces(), 3);
  for (auto f : mesh.faces()) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (auto v : mesh.fv_range(f)) c += uv.row(v.idx()).transpose();
    P.row(f.idx()) = (normalize ? c.normalized() : Eigen::Vector3d(c / 3.0)).transpose();
  }
  return P;
}

// Tensor [F, C, P·P] (channel-major per face) from C grid-value vectors of F·P·P entries.
Tensor assemble(const std::vector<Eigen::VectorXd>& grid_values, int64_t F, int64_t PP) {
  const int64_t C = static_cast<int64_t>(grid_values.size());
  Tensor t;
  t.data.resize(static_cast<size_t>(F * C * PP));
  for (int64_t f = 0; f < F; ++f)
    for (int64_t c = 0; c < C; ++c)
      for (int64_t ij = 0; ij < PP; ++ij)
        t.data[static_cast<size_t>((f * C + c) * PP + ij)] =
            static_cast<float>(grid_values[static_cast<size_t>(c)][f * PP + ij]);
  return t;
}

// The four grid entries (row-major indices into a P x P image) and weights of the bilinear
// lookup at fractional grid position (x, y) (column, row), clamped to the image.
struct Stencil {
  int index[4];
  double weight[4];
};

Stencil bilinear_stencil(int P, double x, double y) {
  x = std::clamp(x, 0.0, P - 1.0);
  y = std::clamp(y, 0.0, P - 1.0);
  const int j0 = std::min(static_cast<int>(x), P - 2), i0 = std::min(static_cast<int>(y), P - 2);
  const double a = x - j0, b = y - i0;
  const int k = i0 * P + j0;
  return {{k, k + 1, k + P, k + P + 1}, {(1 - b) * (1 - a), (1 - b) * a, b * (1 - a), b * a}};
}

// Fractional grid position (column, row) in a P x P image of a point uv of the square
// [−l, l]² that the image spans: the one convention of the lookups and the fit.
Eigen::Vector2d grid_position(const Eigen::Vector2d& uv, double l, int P) {
  return {(uv[0] + l) / (2 * l) * (P - 1), (uv[1] + l) / (2 * l) * (P - 1)};
}

// Bilinear value of a P x P image at fractional grid position (x, y).
double bilinear(const float* img, int P, double x, double y) {
  const Stencil s = bilinear_stencil(P, x, y);
  double v = 0;
  for (int k = 0; k < 4; ++k) v += s.weight[k] * static_cast<double>(img[s.index[k]]);
  return v;
}

// The P x P image g whose bilinear lookup best matches samples (x_k, y_k, v_k) in Σ_k (B_k g −
// v_k)², plus mu Σ_i (g_i − g0_i)²: where samples are dense (a compressed region, several faces
// per grid cell) the fit keeps what a lookup reads back, which point sampling of the nearest
// face does not; where they are sparse g stays at g0.
Eigen::VectorXd fit_bilinear(int P, const std::vector<Eigen::Vector3d>& samples,
                             const Eigen::VectorXd& g0, double mu) {
  const int n = P * P;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(samples.size() * 16 + static_cast<size_t>(n));
  Eigen::VectorXd rhs = mu * g0;
  for (const Eigen::Vector3d& s : samples) {
    const Stencil st = bilinear_stencil(P, s[0], s[1]);
    for (int a = 0; a < 4; ++a) {
      rhs[st.index[a]] += st.weight[a] * s[2];
      for (int b = 0; b < 4; ++b)
        t.emplace_back(st.index[a], st.index[b], st.weight[a] * st.weight[b]);
    }
  }
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, mu);
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if (ldlt.info() != Eigen::Success) throw SolverError("rasterize: the h fit did not factor");
  return ldlt.solve(rhs);
}

// fit_bilinear of h (per face, at the face barycentres) on every patch of the icosphere grid,
// starting from the IDW grid values g0 (F·P·P). A patch takes every barycentre that projects
// into its square, its neighbours' included, so that patches agree across the seams.
Eigen::VectorXd fit_sphere(const IcosphereGrid& grid, const Points& centres, const KDTree& tree,
                           const Eigen::VectorXd& h, const Eigen::VectorXd& g0, double mu) {
  const int P = grid.patch();
  const double l = grid.half_width();
  // Within the square the gnomonic radius is at most √2·l, and the chord is shorter still.
  const double r2 = 2 * l * l * 1.01;
  Eigen::VectorXd g(g0.size());
  std::vector<std::pair<KDTree::IndexType, double>> found;
  for (int f = 0; f < grid.n_faces(); ++f) {
    const Eigen::Vector3d& c = grid.center(f);
    found.clear();
    tree.index->radiusSearch(c.data(), r2, found, nanoflann::SearchParams());
    std::vector<Eigen::Vector3d> samples;
    for (const auto& item : found) {
      const Eigen::Vector3d p = centres.row(item.first).transpose();
      if (p.dot(c) <= 0) continue;
      const Eigen::Vector2d uv = grid.patch_coordinates(f, p);
      if (std::abs(uv[0]) > l || std::abs(uv[1]) > l) continue;
      const Eigen::Vector2d x = grid_position(uv, l, P);
      samples.emplace_back(x[0], x[1], h[item.first]);
    }
    const Eigen::Index off = static_cast<Eigen::Index>(f) * P * P;
    g.segment(off, P * P) = fit_bilinear(P, samples, g0.segment(off, P * P), mu);
  }
  return g;
}

// fit_bilinear of h on the disk grid.
Eigen::VectorXd fit_disk(const DiskGrid& grid, const Points& centres, const Eigen::VectorXd& h,
                         const Eigen::VectorXd& g0, double mu) {
  const int n = grid.size();
  std::vector<Eigen::Vector3d> samples;
  samples.reserve(static_cast<size_t>(centres.rows()));
  for (Eigen::Index k = 0; k < centres.rows(); ++k) {
    const Eigen::Vector2d x =
        grid_position(grid.square_coordinates(centres.row(k).head<2>().transpose()), 1, n);
    samples.emplace_back(x[0], x[1], h[k]);
  }
  return fit_bilinear(n, samples, g0, mu);
}

// Whether `mode` fits, given what auto does here.
bool fits(RasterFit mode, bool auto_fits) {
  return mode == RasterFit::kFit || (mode == RasterFit::kAuto && auto_fits);
}

// The grid values of a quantity sampled at `points` (face barycentres for h, vertices for
// log 𝔡): IDW, or with `fit` fitted through the bilinear lookup. `clamp` keeps each fitted
// value within the range of the samples its IDW weighs: log 𝔡 needs it, where exp turns an
// overshoot into points (cow's fit without it asked cvt for 5e13).
Eigen::VectorXd fitted_grid(const Points& points, const Eigen::VectorXd& values, bool sphere,
                            const Eigen::MatrixXd& grid_points, bool fit, const RasterOptions& o,
                            bool clamp = false) {
  if (fit && !(o.fit_regularization > 0))
    throw InvalidInputError("rasterize: fit-regularization must be positive");
  KDTree tree(3, std::cref(points), 10);  // one index for the IDW and the fit
  tree.index->buildIndex();
  Eigen::MatrixXd range;
  const Eigen::VectorXd g0 =
      idw(tree, values, grid_points, o.knn, o.idw_power, fit && clamp ? &range : nullptr);
  if (!fit) return g0;
  Eigen::VectorXd g =
      sphere ? fit_sphere(IcosphereGrid::get(o.level, o.patch), points, tree, values, g0,
                          o.fit_regularization)
             : fit_disk(DiskGrid::get(o.disk_size), points, values, g0, o.fit_regularization);
  if (clamp) g = g.cwiseMax(range.col(0)).cwiseMin(range.col(1));
  return g;
}

// log 𝔡 per vertex (domain_log_density) from the surface and the same mesh placed at its
// parameterization.
Eigen::VectorXd log_density_on(const Mesh& surface, const Mesh& domain) {
  Eigen::VectorXd log_density;
  try {
    log_density = log_vertex_density(domain);
  } catch (const InvalidInputError& e) {
    throw InvalidInputError(std::string("rasterize: the domain has a ") + e.what());
  }
  const Eigen::VectorXd a = vertex_areas(surface);
  const double mean = a.mean();
  for (Eigen::Index v = 0; v < a.size(); ++v) {
    if (!(a[v] > 0))
      throw InvalidInputError("rasterize: zero surface area at vertex " + std::to_string(v));
    log_density[v] += std::log(a[v] / mean);
  }
  return log_density;
}

Mesh placed_at(const Mesh& surface, const Eigen::MatrixXd& uv) {
  Mesh domain = surface;
  set_vertex_matrix(domain, uv);
  return domain;
}

// Every channel's grid values, and what the map's compression decided.
struct Channels {
  std::vector<Eigen::VectorXd> values;  ///< one vector per channel, at the grid points
  double compressed_face_share = 0;
  bool density_fitted = false;
};

// The grid values of every channel at `grid_points`: curvature = h (from face barycentres)
// and log 𝔡 (from vertices); coords = x, y, z of the surface (from vertices).
Channels channel_values(const Mesh& surface, const Eigen::MatrixXd& uv, bool sphere,
                        const Eigen::MatrixXd& grid_points, const RasterOptions& o) {
  // The map's compression decides what density_fit auto does (and is worth a look).
  const Mesh domain = placed_at(surface, uv);
  Channels out;
  out.compressed_face_share = compressed_face_share(face_areas(domain), face_areas(surface));
  out.density_fitted = o.channels == RasterChannels::kCurvature &&
                       fits(o.density_fit, sphere && out.compressed_face_share < kLimbFreeBelow);
  const Points vert_pts = uv;
  if (o.channels == RasterChannels::kCoords) {
    const Eigen::MatrixXd X = vertex_matrix(surface);
    KDTree tree(3, std::cref(vert_pts), 10);
    tree.index->buildIndex();
    for (int c = 0; c < 3; ++c)
      out.values.push_back(idw(tree, X.col(c), grid_points, o.knn, o.idw_power));
    return out;
  }
  const Eigen::VectorXd h = mean_curvature_half_density(surface);
  out.values = {fitted_grid(face_points(surface, uv, sphere), h, sphere, grid_points,
                            fits(o.h_fit, sphere), o),
                fitted_grid(vert_pts, log_density_on(surface, domain), sphere, grid_points,
                            out.density_fitted, o, true)};
  return out;
}

// Fills a Representation's tensor data and what channel_values decided.
void store(Channels&& c, int64_t F, int64_t PP, Representation& rep) {
  rep.tensor = assemble(c.values, F, PP);
  rep.compressed_face_share = c.compressed_face_share;
  rep.density_fitted = c.density_fitted;
}

}  // namespace

Eigen::VectorXd domain_log_density(const Mesh& surface, const Eigen::MatrixXd& uv) {
  return log_density_on(surface, placed_at(surface, uv));
}

std::vector<std::string> channel_names(RasterChannels channels) {
  if (channels == RasterChannels::kCoords) return {"x", "y", "z"};
  return {"h", "log_density"};
}

bool is_sphere(const Representation& rep) {
  return rep.domain == "sphere";
}

int channel_axis(const Representation& rep) {
  return is_sphere(rep) ? 1 : 0;
}

bool is_coords(const Representation& rep) {
  return rep.channels == channel_names(RasterChannels::kCoords);
}

std::vector<std::pair<double, double>> channel_ranges(const Representation& rep) {
  const auto& s = rep.tensor.shape;
  const bool sphere = is_sphere(rep);
  const int64_t C = static_cast<int64_t>(rep.channels.size());
  const int64_t outer = sphere ? s[0] : 1;
  const int64_t inner = rep.tensor.size() / (outer * C);
  std::vector<std::pair<double, double>> r;
  for (int64_t c = 0; c < C; ++c) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (int64_t o = 0; o < outer; ++o) {
      const float* p = rep.tensor.data.data() + (o * C + c) * inner;
      for (int64_t i = 0; i < inner; ++i) {
        lo = std::min(lo, p[i]);
        hi = std::max(hi, p[i]);
      }
    }
    r.emplace_back(lo, hi);
  }
  return r;
}

Representation rasterize_disk(const Mesh& surface, const Eigen::MatrixXd& D,
                              const RasterOptions& o) {
  if (D.rows() != static_cast<Eigen::Index>(surface.n_vertices()))
    throw InvalidInputError("rasterize: parameterization and surface vertex counts differ");
  for (Eigen::Index i = 0; i < D.rows(); ++i)
    if (!(std::abs(D(i, 2)) < 1e-9 && D.row(i).head<2>().norm() < 1 + 1e-9))
      throw InvalidInputError("rasterize: parameterization vertex " + std::to_string(i) +
                              " is not in the unit disk");
  const DiskGrid& grid = DiskGrid::get(o.disk_size);
  const int n = o.disk_size;
  Representation rep;
  rep.domain = "disk";
  rep.patch = n;
  rep.vertex_count = static_cast<int64_t>(surface.n_vertices());
  rep.surface_area = face_areas(surface).sum();
  rep.channels = channel_names(o.channels);
  store(channel_values(surface, D, false, grid.disk_points(), o), 1, static_cast<int64_t>(n) * n,
        rep);
  rep.tensor.shape = {static_cast<int64_t>(rep.channels.size()), n, n};
  return rep;
}

Eigen::MatrixXd lookup_disk(const Representation& rep, const Eigen::MatrixXd& points) {
  const DiskGrid& grid = DiskGrid::get(rep.patch);
  const int n = rep.patch;
  const int C = static_cast<int>(rep.tensor.shape[0]);
  Eigen::MatrixXd out(points.rows(), C);
  for (Eigen::Index q = 0; q < points.rows(); ++q) {
    const Eigen::Vector2d x =
        grid_position(grid.square_coordinates(points.row(q).head<2>().transpose()), 1, n);
    for (int c = 0; c < C; ++c)
      out(q, c) = bilinear(rep.tensor.data.data() + static_cast<size_t>(c) * n * n, n, x[0], x[1]);
  }
  return out;
}

Eigen::MatrixXd lookup(const Representation& rep, const Eigen::MatrixXd& points) {
  return is_sphere(rep) ? lookup_sphere(rep, points) : lookup_disk(rep, points);
}

namespace {
void check_sphere_parameterization(const Mesh& surface, const Eigen::MatrixXd& S,
                                   const RasterOptions& o) {
  if (S.rows() != static_cast<Eigen::Index>(surface.n_vertices()))
    throw InvalidInputError("rasterize: parameterization has " + std::to_string(S.rows()) +
                            " vertices, surface " + std::to_string(surface.n_vertices()));
  if (o.knn < 1) throw InvalidInputError("rasterize: knn must be at least 1");
  for (Eigen::Index i = 0; i < S.rows(); ++i)
    if (!(std::abs(S.row(i).norm() - 1) < 1e-6))
      throw InvalidInputError("rasterize: parameterization vertex " + std::to_string(i) +
                              " is not on the unit sphere");
}
}  // namespace

Representation rasterize_sphere(const Mesh& surface, const Eigen::MatrixXd& S,
                                const RasterOptions& o) {
  check_sphere_parameterization(surface, S, o);
  const IcosphereGrid& grid = IcosphereGrid::get(o.level, o.patch);
  Representation rep;
  rep.level = o.level;
  rep.patch = o.patch;
  rep.half_width = grid.half_width();
  rep.vertex_count = static_cast<int64_t>(surface.n_vertices());
  rep.surface_area = face_areas(surface).sum();
  rep.channels = channel_names(o.channels);
  const int64_t F = grid.n_faces(), P = o.patch;
  store(channel_values(surface, S, true, grid.grid_points(), o), F, P * P, rep);
  rep.tensor.shape = {F, static_cast<int64_t>(rep.channels.size()), P, P};
  return rep;
}

Tensor rasterize_values(const Mesh& mesh, const Eigen::MatrixXd& S, const Eigen::VectorXd& face_h,
                        const Eigen::VectorXd& vertex_log_density, const RasterOptions& o) {
  if (face_h.size() != static_cast<Eigen::Index>(mesh.n_faces()) ||
      vertex_log_density.size() != S.rows())
    throw InvalidInputError("rasterize: sample counts do not match the mesh");
  const IcosphereGrid& grid = IcosphereGrid::get(o.level, o.patch);
  const Points vert_pts = S;
  const int64_t F = grid.n_faces(), P = o.patch;
  Tensor t = assemble({fitted_grid(face_points(mesh, S, true), face_h, true, grid.grid_points(),
                                   fits(o.h_fit, true), o),
                       fitted_grid(vert_pts, vertex_log_density, true, grid.grid_points(),
                                   fits(o.density_fit, false), o, true)},
                      F, P * P);
  t.shape = {F, 2, P, P};
  return t;
}

Eigen::MatrixXd lookup_sphere(const Representation& rep, const Eigen::MatrixXd& points) {
  const IcosphereGrid& grid = IcosphereGrid::get(rep.level, rep.patch);
  const int P = rep.patch;
  const int C = static_cast<int>(rep.tensor.shape[1]);
  const double l = grid.half_width();
  Eigen::MatrixXd out(points.rows(), C);
  for (Eigen::Index q = 0; q < points.rows(); ++q) {
    const Eigen::Vector3d p = points.row(q).transpose().normalized();
    const int f = grid.locate(p);
    const Eigen::Vector2d x = grid_position(grid.patch_coordinates(f, p), l, P);
    for (int c = 0; c < C; ++c)
      out(q, c) = bilinear(rep.tensor.data.data() + (static_cast<size_t>(f) * C + c) * P * P, P,
                           x[0], x[1]);
  }
  return out;
}

namespace {
void add_stencil(GridResampling& r, const Stencil& st, int32_t offset) {
  for (int k = 0; k < 4; ++k) {
    r.index.push_back(offset + st.index[k]);
    r.weight.push_back(static_cast<float>(st.weight[k]));
  }
}
}  // namespace

GridResampling sphere_rotation_resampling(int level, int patch, const Eigen::Matrix3d& R) {
  const IcosphereGrid& grid = IcosphereGrid::get(level, patch);
  const Eigen::MatrixXd& pts = grid.grid_points();
  const int P = patch;
  GridResampling r;
  r.points = pts.rows();
  r.index.reserve(static_cast<size_t>(4 * r.points));
  r.weight.reserve(static_cast<size_t>(4 * r.points));
  for (Eigen::Index q = 0; q < pts.rows(); ++q) {
    const Eigen::Vector3d p = (R.transpose() * pts.row(q).transpose()).normalized();
    const int f = grid.locate(p);
    const Eigen::Vector2d x = grid_position(grid.patch_coordinates(f, p), grid.half_width(), P);
    add_stencil(r, bilinear_stencil(P, x[0], x[1]), f * P * P);
  }
  return r;
}

GridResampling disk_rotation_resampling(int n, double angle) {
  const DiskGrid& grid = DiskGrid::get(n);
  const Eigen::MatrixXd& pts = grid.disk_points();
  const Eigen::Matrix2d back = Eigen::Rotation2Dd(-angle).toRotationMatrix();
  GridResampling r;
  r.points = pts.rows();
  r.index.reserve(static_cast<size_t>(4 * r.points));
  r.weight.reserve(static_cast<size_t>(4 * r.points));
  for (Eigen::Index q = 0; q < pts.rows(); ++q) {
    Eigen::Vector2d z = back * pts.row(q).head<2>().transpose();
    if (z.norm() > 1) z.normalize();  // rounding on the rim
    const Eigen::Vector2d x = grid_position(grid.square_coordinates(z), 1, n);
    add_stencil(r, bilinear_stencil(n, x[0], x[1]), 0);
  }
  return r;
}

namespace {
// The grid attributes of /representation (shared by single files and stacks).
void write_grid_attributes(H5File& f, const Representation& rep) {
  const std::string ds = "representation";
  f.set_attribute(ds, "domain", rep.domain);
  if (is_sphere(rep)) {
    f.set_attribute(ds, "level", static_cast<int64_t>(rep.level));
    f.set_attribute(ds, "patch", static_cast<int64_t>(rep.patch));
    f.set_attribute(ds, "patch_half_width", rep.half_width);
    f.set_attribute(
        ds, "frame_rule",
        std::string(
            "t1 = tangent direction from the face centre to its first corner, t2 = c x t1"));
  } else {
    f.set_attribute(ds, "size", static_cast<int64_t>(rep.patch));
    f.set_attribute(
        ds, "square_map",
        std::string(
            "Schwarz-Christoffel disk -> [-1,1]^2 (discrete conformal), row i = y, column j = x"));
  }
  std::string channels;
  for (const auto& c : rep.channels) channels += (channels.empty() ? "" : ",") + c;
  f.set_attribute(ds, "channels", channels);
  f.set_attribute(ds, "tool_version", std::string(kVersion));
}
}  // namespace

void write_representation(const std::string& path, const Representation& rep) {
  H5File f = H5File::create(path);
  f.write_tensor("representation", rep.tensor);
  write_grid_attributes(f, rep);
  f.set_attribute("representation", "vertex_count", rep.vertex_count);
  f.set_attribute("representation", "surface_area", rep.surface_area);
  f.set_attribute("representation", "provenance", rep.provenance.dump());
  f.close();
}

namespace {
// The grid attributes of /representation and the expected shape of one item ([F, C, P, P] or
// [C, n, n]).
Representation read_grid_attributes(const H5File& f, const std::string& path,
                                    std::vector<int64_t>* item_shape) {
  Representation rep;
  const std::string ds = "representation";
  if (!f.has(ds)) throw InvalidInputError(file_message(path, "no dataset '/representation'"));
  rep.domain = f.string_attribute(ds, "domain");
  if (f.has_attribute(ds, "channels")) {
    rep.channels.clear();
    std::stringstream ss(f.string_attribute(ds, "channels"));
    for (std::string c; std::getline(ss, c, ',');) rep.channels.push_back(c);
    if (rep.channels != channel_names(RasterChannels::kCurvature) && !is_coords(rep))
      throw InvalidInputError(
          file_message(path, "unknown channels '" + f.string_attribute(ds, "channels") + "'"));
  }
  const int64_t C = static_cast<int64_t>(rep.channels.size());
  if (rep.domain == "sphere") {
    rep.level = static_cast<int>(f.integer_attribute(ds, "level", 0, 7));
    rep.patch = static_cast<int>(f.integer_attribute(ds, "patch", 2, 512));
    const int64_t F = 20 * (int64_t{1} << (2 * rep.level));
    *item_shape = {F, C, rep.patch, rep.patch};
  } else if (rep.domain == "disk") {
    rep.patch = static_cast<int>(f.integer_attribute(ds, "size", 3, 2048));
    *item_shape = {C, rep.patch, rep.patch};
  } else {
    throw InvalidInputError(file_message(path, "unknown domain '" + rep.domain + "'"));
  }
  return rep;
}

// The sphere's patch half-width, checked against the grid (after the shape check, so that a
// tensor of the wrong shape is reported as such).
void read_half_width(const H5File& f, const std::string& path, Representation& rep) {
  if (!is_sphere(rep)) return;
  rep.half_width = f.number_attribute("representation", "patch_half_width");
  const double expected = IcosphereGrid::get(rep.level, rep.patch).half_width();
  if (!(std::abs(rep.half_width - expected) <= 1e-9))
    throw InvalidInputError(
        file_message(path, "patch_half_width does not match the icosphere grid"));
}

// One representation from an open file.
Representation read_representation(const H5File& f, const std::string& path) {
  std::vector<int64_t> shape;
  Representation rep = read_grid_attributes(f, path, &shape);
  rep.tensor = f.read_tensor("representation", shape);
  read_half_width(f, path, rep);
  rep.vertex_count = f.integer_attribute("representation", "vertex_count", 0, int64_t{1} << 40);
  rep.surface_area = f.number_attribute("representation", "surface_area");
  if (!(rep.surface_area > 0) || !std::isfinite(rep.surface_area))
    throw InvalidInputError(file_message(path, "surface_area is not finite and positive"));
  return rep;
}
}  // namespace

Representation read_representation(const std::string& path) {
  return read_representation(H5File::open(path), path);
}

namespace {
// Everything of a stack file; its data only when `with_data`.
RepresentationStack read_stack(const H5File& f, const std::string& path, bool with_data) {
  std::vector<int64_t> shape;
  RepresentationStack s;
  if (!f.has("names")) {  // a single representation: a stack of one
    s.grid = read_representation(f, path);
    s.data = s.grid.tensor;
    s.data.shape.insert(s.data.shape.begin(), 1);
    s.names = {std::filesystem::path(path).stem().string()};
    s.surface_area = {s.grid.surface_area};
    s.vertex_count = {static_cast<double>(s.grid.vertex_count)};
    return s;
  }
  s.grid = read_grid_attributes(f, path, &shape);
  std::vector<int64_t> stacked = f.shape("representation");
  if (stacked.size() != shape.size() + 1 ||
      !std::equal(shape.begin(), shape.end(), stacked.begin() + 1)) {
    Tensor got, want;
    got.shape = stacked;
    want.shape = shape;
    throw InvalidInputError(file_message(path, "dataset 'representation' has shape " +
                                                   got.shape_string() + ", expected [N] + " +
                                                   want.shape_string()));
  }
  if (with_data) s.data = f.read_tensor("representation", stacked);
  read_half_width(f, path, s.grid);
  s.names = f.read_strings("names");
  const int64_t n = stacked[0];
  if (n == 0) throw InvalidInputError(file_message(path, "the stack has no items"));
  if (static_cast<int64_t>(s.names.size()) != n)
    throw InvalidInputError(file_message(path, "names and items differ in count"));
  const Tensor a = f.read_tensor("surface_area", {n}), c = f.read_tensor("vertex_count", {n});
  s.surface_area.assign(a.data.begin(), a.data.end());
  s.vertex_count.assign(c.data.begin(), c.data.end());
  s.grid.tensor.shape = shape;
  return s;
}
}  // namespace

RepresentationStack read_representation_stack(const std::string& path) {
  return read_stack(H5File::open(path), path, true);
}

StackRows::StackRows(const std::string& path)
    : path_(path), file_(H5File::open(path)), info_(read_stack(file_, path, false)) {
  if (!file_.has("names")) std::swap(single_, info_.data);
}

Tensor StackRows::rows(int64_t first, int64_t count) const {
  if (single_.data.empty()) return file_.read_rows("representation", first, count);
  if (first != 0 || count != 1)
    throw InvalidInputError(file_message(path_, "a single representation has only row 0"));
  return single_;
}

void stack_representations(const std::vector<std::string>& inputs,
                           const std::vector<std::string>& names, const std::string& output,
                           const std::string& domain, std::vector<std::string>* skipped) {
  if (inputs.empty()) throw InvalidInputError("stack: no inputs");
  if (names.size() != inputs.size()) throw InvalidInputError("stack: one name per input is needed");
  // Item by item: the domains first (attributes only), then one tensor in memory at a time.
  std::vector<size_t> keep;
  for (size_t i = 0; i < inputs.size(); ++i) {
    std::vector<int64_t> shape;
    if (domain.empty() ||
        read_grid_attributes(H5File::open(inputs[i]), inputs[i], &shape).domain == domain)
      keep.push_back(i);
    else if (skipped)
      skipped->push_back(inputs[i]);
  }
  if (keep.empty()) throw InvalidInputError("stack: no input has the domain '" + domain + "'");
  H5File f = H5File::create(output);
  Representation first;
  std::vector<double> areas, counts;
  std::vector<std::string> kept;
  std::string first_path;
  for (size_t i : keep) {
    const Representation r = read_representation(inputs[i]);
    kept.push_back(names[i]);
    if (kept.size() == 1) {
      first = r;
      first.tensor.data.clear();
      first_path = inputs[i];
      f.create_rows("representation", static_cast<int64_t>(keep.size()), r.tensor.shape);
    } else if (!same_grid(r, first)) {
      throw InvalidInputError(file_message(
          inputs[i],
          grid_description(r) + " differs from " + first_path + " " + grid_description(first)));
    }
    f.write_row("representation", static_cast<int64_t>(kept.size()) - 1, r.tensor);
    areas.push_back(r.surface_area);
    counts.push_back(static_cast<double>(r.vertex_count));
  }
  f.write_strings("names", kept);
  Tensor a{{static_cast<int64_t>(areas.size())}, std::vector<float>(areas.begin(), areas.end())};
  Tensor c{{static_cast<int64_t>(counts.size())}, std::vector<float>(counts.begin(), counts.end())};
  f.write_tensor("surface_area", a);
  f.write_tensor("vertex_count", c);
  write_grid_attributes(f, first);
  f.close();
}

bool same_grid(const Representation& a, const Representation& b) {
  return a.domain == b.domain && a.tensor.shape == b.tensor.shape && a.channels == b.channels;
}

std::string grid_description(const Representation& r) {
  std::string s = r.domain + " " + r.tensor.shape_string() + " (";
  for (size_t i = 0; i < r.channels.size(); ++i) s += (i ? "," : "") + r.channels[i];
  return s + ")";
}

Representation blend_representations(const Representation& a, const Representation& b, double t) {
  if (!same_grid(a, b) || a.level != b.level || a.patch != b.patch ||
      std::abs(a.half_width - b.half_width) > 1e-12)
    throw InvalidInputError("blend: tensors differ: " + grid_description(a) + " and " +
                            grid_description(b));
  Representation r = a;
  for (size_t i = 0; i < r.tensor.data.size(); ++i)
    r.tensor.data[i] = static_cast<float>((1 - t) * a.tensor.data[i] + t * b.tensor.data[i]);
  r.surface_area = (1 - t) * a.surface_area + t * b.surface_area;
  r.vertex_count = std::llround((1 - t) * static_cast<double>(a.vertex_count) +
                                t * static_cast<double>(b.vertex_count));
  r.provenance = nlohmann::json::object();
  return r;
}

}  // namespace bonnet
