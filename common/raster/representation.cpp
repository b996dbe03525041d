#include "raster/representation.h"

#include <algorithm>
#include <cmath>

#include <nanoflann.hpp>

#include "core/errors.h"
#include "core/version.h"
#include "geometry/curvature.h"
#include "raster/disk_grid.h"
#include "raster/icosphere_grid.h"

namespace bonnet {

namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using KDTree = nanoflann::KDTreeEigenMatrixAdaptor<Points>;

// Inverse-distance-weighted values of `values` (at `samples`) at every query point.
Eigen::VectorXd idw(const Points& samples, const Eigen::VectorXd& values,
                    const Eigen::MatrixXd& queries, int k, double power) {
  KDTree tree(3, std::cref(samples), 10);
  tree.index->buildIndex();
  k = std::min<int>(k, static_cast<int>(samples.rows()));
  Eigen::VectorXd out(queries.rows());
  std::vector<KDTree::IndexType> idx(k);
  std::vector<double> d2(k);
  for (Eigen::Index q = 0; q < queries.rows(); ++q) {
    const Eigen::Vector3d p = queries.row(q).transpose();
    tree.query(p.data(), k, idx.data(), d2.data());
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

// log 𝔡 per vertex, 𝔡_v = 1 / (barycentric vertex area of the parameterization).
Eigen::VectorXd log_vertex_density(const Mesh& surface, const Eigen::MatrixXd& uv) {
  Mesh domain = surface;
  set_vertex_matrix(domain, uv);
  const Eigen::VectorXd a = vertex_areas(domain);
  Eigen::VectorXd log_density(uv.rows());
  for (Eigen::Index i = 0; i < uv.rows(); ++i) {
    if (!(a[i] > 0))
      throw InvalidInputError("rasterize: zero vertex area in the domain at vertex " +
                              std::to_string(i));
    log_density[i] = -std::log(a[i]);
  }
  return log_density;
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

}  // namespace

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
  const Points vert_pts = D;
  const Eigen::VectorXd gh =
      idw(face_points(surface, D, false), mean_curvature_half_density(surface), grid.disk_points(),
          o.knn, o.idw_power);
  const Eigen::VectorXd gd =
      idw(vert_pts, log_vertex_density(surface, D), grid.disk_points(), o.knn, o.idw_power);
  Representation rep;
  rep.domain = "disk";
  rep.patch = n;
  rep.vertex_count = static_cast<int64_t>(surface.n_vertices());
  rep.surface_area = face_areas(surface).sum();
  rep.tensor.shape = {2, n, n};
  rep.tensor.data.resize(2 * static_cast<size_t>(n) * n);
  for (size_t k = 0; k < static_cast<size_t>(n) * n; ++k) {
    rep.tensor.data[k] = static_cast<float>(gh[k]);
    rep.tensor.data[static_cast<size_t>(n) * n + k] = static_cast<float>(gd[k]);
  }
  return rep;
}

Eigen::MatrixXd lookup_disk(const Representation& rep, const Eigen::MatrixXd& points) {
  const DiskGrid& grid = DiskGrid::get(rep.patch);
  const int n = rep.patch;
  Eigen::MatrixXd out(points.rows(), 2);
  for (Eigen::Index q = 0; q < points.rows(); ++q) {
    const Eigen::Vector2d s = grid.square_coordinates(points.row(q).head<2>().transpose());
    const double x = std::clamp((s[0] + 1) / 2 * (n - 1), 0.0, n - 1.0);
    const double y = std::clamp((s[1] + 1) / 2 * (n - 1), 0.0, n - 1.0);
    const int j0 = std::min(static_cast<int>(x), n - 2), i0 = std::min(static_cast<int>(y), n - 2);
    const double a = x - j0, b = y - i0;
    for (int c = 0; c < 2; ++c) {
      const float* img = rep.tensor.data.data() + static_cast<size_t>(c) * n * n;
      auto at = [&](int i, int j) { return static_cast<double>(img[i * n + j]); };
      out(q, c) = (1 - b) * ((1 - a) * at(i0, j0) + a * at(i0, j0 + 1)) +
                  b * ((1 - a) * at(i0 + 1, j0) + a * at(i0 + 1, j0 + 1));
    }
  }
  return out;
}

Eigen::MatrixXd lookup(const Representation& rep, const Eigen::MatrixXd& points) {
  return rep.domain == "disk" ? lookup_disk(rep, points) : lookup_sphere(rep, points);
}

Representation rasterize_sphere(const Mesh& surface, const Eigen::MatrixXd& S,
                                const RasterOptions& o) {
  if (S.rows() != static_cast<Eigen::Index>(surface.n_vertices()))
    throw InvalidInputError("rasterize: parameterization has " + std::to_string(S.rows()) +
                            " vertices, surface " + std::to_string(surface.n_vertices()));
  if (o.knn < 1) throw InvalidInputError("rasterize: knn must be at least 1");
  for (Eigen::Index i = 0; i < S.rows(); ++i)
    if (!(std::abs(S.row(i).norm() - 1) < 1e-6))
      throw InvalidInputError("rasterize: parameterization vertex " + std::to_string(i) +
                              " is not on the unit sphere");

  Representation rep;
  rep.level = o.level;
  rep.patch = o.patch;
  rep.half_width = IcosphereGrid::get(o.level, o.patch).half_width();
  rep.vertex_count = static_cast<int64_t>(surface.n_vertices());
  rep.surface_area = face_areas(surface).sum();
  rep.tensor = rasterize_values(surface, S, mean_curvature_half_density(surface),
                                log_vertex_density(surface, S), o);
  return rep;
}

Tensor rasterize_values(const Mesh& mesh, const Eigen::MatrixXd& S, const Eigen::VectorXd& face_h,
                        const Eigen::VectorXd& vertex_log_density, const RasterOptions& o) {
  if (face_h.size() != static_cast<Eigen::Index>(mesh.n_faces()) ||
      vertex_log_density.size() != S.rows())
    throw InvalidInputError("rasterize: sample counts do not match the mesh");
  const IcosphereGrid& grid = IcosphereGrid::get(o.level, o.patch);
  const Points face_pts = face_points(mesh, S, true);
  const Points vert_pts = S;
  const Eigen::VectorXd gh = idw(face_pts, face_h, grid.grid_points(), o.knn, o.idw_power);
  const Eigen::VectorXd gd =
      idw(vert_pts, vertex_log_density, grid.grid_points(), o.knn, o.idw_power);
  const int F = grid.n_faces(), P = o.patch;
  Tensor t;
  t.shape = {F, 2, P, P};
  t.data.resize(static_cast<size_t>(F) * 2 * P * P);
  for (int f = 0; f < F; ++f)
    for (int ij = 0; ij < P * P; ++ij) {
      const Eigen::Index g = static_cast<Eigen::Index>(f) * P * P + ij;
      t.data[(static_cast<size_t>(f) * 2 + 0) * P * P + ij] = static_cast<float>(gh[g]);
      t.data[(static_cast<size_t>(f) * 2 + 1) * P * P + ij] = static_cast<float>(gd[g]);
    }
  return t;
}

Eigen::MatrixXd lookup_sphere(const Representation& rep, const Eigen::MatrixXd& points) {
  const IcosphereGrid& grid = IcosphereGrid::get(rep.level, rep.patch);
  const int P = rep.patch;
  const double l = grid.half_width();
  Eigen::MatrixXd out(points.rows(), 2);
  for (Eigen::Index q = 0; q < points.rows(); ++q) {
    const Eigen::Vector3d p = points.row(q).transpose().normalized();
    const int f = grid.locate(p);
    const Eigen::Vector2d uv = grid.patch_coordinates(f, p);
    const double x = std::clamp((uv[0] + l) / (2 * l) * (P - 1), 0.0, P - 1.0);
    const double y = std::clamp((uv[1] + l) / (2 * l) * (P - 1), 0.0, P - 1.0);
    const int j0 = std::min(static_cast<int>(x), P - 2), i0 = std::min(static_cast<int>(y), P - 2);
    const double s = x - j0, t = y - i0;
    for (int c = 0; c < 2; ++c) {
      const float* patch = rep.tensor.data.data() + (static_cast<size_t>(f) * 2 + c) * P * P;
      auto at = [&](int i, int j) { return static_cast<double>(patch[i * P + j]); };
      out(q, c) = (1 - t) * ((1 - s) * at(i0, j0) + s * at(i0, j0 + 1)) +
                  t * ((1 - s) * at(i0 + 1, j0) + s * at(i0 + 1, j0 + 1));
    }
  }
  return out;
}

namespace {
// The grid attributes of /representation (shared by single files and stacks).
void write_grid_attributes(H5File& f, const Representation& rep) {
  const std::string ds = "representation";
  f.set_attribute(ds, "domain", rep.domain);
  if (rep.domain == "sphere") {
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
  f.set_attribute(ds, "channels", std::string("h,log_density"));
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
}

Representation read_representation(const std::string& path) {
  const H5File f = H5File::open(path);
  Representation rep;
  const std::string ds = "representation";
  if (!f.has(ds)) throw InvalidInputError(file_message(path, "no dataset '/representation'"));
  rep.domain = f.string_attribute(ds, "domain");
  if (rep.domain == "sphere") {
    rep.level = static_cast<int>(f.number_attribute(ds, "level"));
    rep.patch = static_cast<int>(f.number_attribute(ds, "patch"));
    if (rep.level < 0 || rep.level > 7 || rep.patch < 2 || rep.patch > 512)
      throw InvalidInputError(file_message(path, "level/patch attributes out of range"));
    const int64_t F = 20 * (int64_t{1} << (2 * rep.level));
    rep.tensor = f.read_tensor(ds, {F, 2, rep.patch, rep.patch});
    rep.half_width = f.number_attribute(ds, "patch_half_width");
    const double expected = IcosphereGrid::get(rep.level, rep.patch).half_width();
    if (std::abs(rep.half_width - expected) > 1e-9)
      throw InvalidInputError(
          file_message(path, "patch_half_width does not match the icosphere grid"));
  } else if (rep.domain == "disk") {
    rep.patch = static_cast<int>(f.number_attribute(ds, "size"));
    if (rep.patch < 3 || rep.patch > 2048)
      throw InvalidInputError(file_message(path, "size attribute out of range"));
    rep.tensor = f.read_tensor(ds, {2, rep.patch, rep.patch});
  } else {
    throw InvalidInputError(file_message(path, "unknown domain '" + rep.domain + "'"));
  }
  rep.vertex_count = static_cast<int64_t>(f.number_attribute(ds, "vertex_count"));
  rep.surface_area = f.number_attribute(ds, "surface_area");
  return rep;
}

void stack_representations(const std::vector<std::string>& inputs,
                           const std::vector<std::string>& names, const std::string& output) {
  if (inputs.empty()) throw InvalidInputError("stack: no inputs");
  if (names.size() != inputs.size()) throw InvalidInputError("stack: one name per input is needed");
  Tensor all;
  Representation first;
  std::vector<double> areas, counts;
  for (size_t i = 0; i < inputs.size(); ++i) {
    const Representation r = read_representation(inputs[i]);
    if (i == 0) {
      first = r;
      all.shape = {static_cast<int64_t>(inputs.size())};
      all.shape.insert(all.shape.end(), r.tensor.shape.begin(), r.tensor.shape.end());
      all.data.reserve(inputs.size() * r.tensor.data.size());
    } else if (r.tensor.shape != first.tensor.shape || r.domain != first.domain) {
      throw InvalidInputError(file_message(inputs[i], "shape " + r.tensor.shape_string() +
                                                          " differs from " + inputs[0] + " " +
                                                          first.tensor.shape_string()));
    }
    all.data.insert(all.data.end(), r.tensor.data.begin(), r.tensor.data.end());
    areas.push_back(r.surface_area);
    counts.push_back(static_cast<double>(r.vertex_count));
  }
  H5File f = H5File::create(output);
  f.write_tensor("representation", all);
  f.write_strings("names", names);
  Tensor a{{static_cast<int64_t>(areas.size())}, std::vector<float>(areas.begin(), areas.end())};
  Tensor c{{static_cast<int64_t>(counts.size())}, std::vector<float>(counts.begin(), counts.end())};
  f.write_tensor("surface_area", a);
  f.write_tensor("vertex_count", c);
  write_grid_attributes(f, first);
}

}  // namespace bonnet
