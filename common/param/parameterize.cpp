#include "param/parameterize.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/enum_names.h"
#include "core/errors.h"
#include "geometry/curvature.h"
#include "geometry/laplacian.h"
#include "linalg/cholesky.h"
#include "mesh/io.h"
#include "mesh/topology.h"

namespace bonnet {

Eigen::MatrixXd cmcf_spherical_map(const Mesh& mesh, int steps, double step,
                                   ConformalSolveReport* report) {
  if (steps < 1 || !(step > 0))
    throw InvalidInputError("cmcf: steps must be >= 1 and the step positive");
  const Eigen::SparseMatrix<double> L = cotan_laplacian(mesh);
  Eigen::MatrixXd X = vertex_matrix(mesh);
  Mesh cur = mesh;
  auto normalize = [&]() {
    set_vertex_matrix(cur, X);
    normalize_area(cur, 4 * M_PI);
    X = vertex_matrix(cur);
  };
  normalize();
  SparseCholesky chol("cmcf");
  double res = 0;
  for (int s = 0; s < steps; ++s) {
    const Eigen::VectorXd a = vertex_areas(cur);
    Eigen::SparseMatrix<double> A = step * L;
    for (Eigen::Index i = 0; i < a.size(); ++i) A.coeffRef(i, i) += a[i];
    if (s == 0)
      chol.compute(A);
    else
      chol.factorize(A);
    const Eigen::MatrixXd B = a.asDiagonal() * X;
    X = chol.solve(B);
    res = std::max(res, (A * X - B).norm() / B.norm());
    normalize();
  }
  X.rowwise().normalize();
  const int untangled = finish_embedding(mesh, X, Domain::kSphere, "cmcf");
  if (report) {
    report->iterations = steps;
    report->max_residual = res;
    report->untangled_vertices = untangled;
  }
  return X;
}

Parameterization parameterize(const Mesh& mesh, const ParameterizeOptions& o,
                              const std::string& path) {
  Parameterization p;
  p.domain = detect_domain(mesh, path);  // throws for genus != 0 / several boundaries
  if (o.domain != "auto" && o.domain != domain_name(p.domain)) {
    if (o.domain != "sphere" && o.domain != "disk")
      throw InvalidInputError("unknown domain '" + o.domain + "' (auto, sphere or disk)");
    throw TopologyError(file_message(path, "--domain " + o.domain + " requested but the mesh is " +
                                               describe_topology(topology(mesh))));
  }
  // The method, then each fallback in turn (docs/design.md#conformal-maps). Sphere: FLASH's
  // untangling can fail where the map folds whole limbs; cMCF, slower, often succeeds there
  // (armadillo at 5k); the mean value map is a bijection by construction. Disk:
  // boundary-first flattening can fold on disks with sharp corners (CGAL's "negative" at 5k),
  // and then the mean value map, whatever the list, unless fallbacks are off.
  std::vector<std::string> chain;
  if (p.domain == Domain::kSphere) {
    chain = {o.method};
    if (o.fallback != "none") {
      std::stringstream list(o.fallback);
      for (std::string m; std::getline(list, m, ',');)
        if (m != o.method) chain.push_back(m);
    }
    for (const std::string& m : chain)
      if (m != "flash" && m != "cmcf" && m != "mean-value")
        throw InvalidInputError("unknown sphere method '" + m + "' (flash, cmcf or mean-value)");
  } else {
    if (o.method != "flash" && o.method != "bff")
      throw InvalidInputError("unknown disk method '" + o.method + "' (bff)");
    chain = {"bff"};
    if (o.fallback != "none") chain.push_back("mean-value");
  }
  for (size_t k = 0; k < chain.size(); ++k) {
    p.method = chain[k];
    p.solve = {};
    try {
      if (chain[k] == "flash")
        p.uv = spherical_conformal_map(mesh, o.sphere, &p.solve);
      else if (chain[k] == "cmcf")
        p.uv = cmcf_spherical_map(mesh, o.cmcf_steps, o.cmcf_step, &p.solve);
      else if (chain[k] == "bff")
        p.uv = disk_conformal_map(mesh, o.disk, &p.solve);
      else if (p.domain == Domain::kSphere)
        p.uv = mean_value_spherical_map(mesh, o.sphere, &p.solve);
      else
        p.uv = mean_value_disk_map(mesh, o.disk, &p.solve);
      break;
    } catch (const SolverError& e) {
      if (k + 1 == chain.size()) throw;
      p.fallback_reason += (p.fallback_reason.empty() ? "" : "; ") + std::string(e.what());
    }
  }
  p.quality = conformal_quality(mesh, p.uv, p.domain);
  return p;
}

nlohmann::json to_json(const ConformalQuality& q) {
  return {{"mean_angle_error_deg", q.mean_angle_error_deg},
          {"p99_angle_error_deg", q.p99_angle_error_deg},
          {"max_angle_error_deg", q.max_angle_error_deg},
          {"flipped_triangles", q.flipped_triangles},
          {"mean_dilatation", q.mean_dilatation},
          {"area_log_std", q.area_log_std},
          {"max_radius_error", q.max_radius_error}};
}

// ---- align ----------------------------------------------------------------------------

std::vector<int> read_landmarks(const std::string& path, const Mesh& surface) {
  std::ifstream in(path);
  if (!in) throw InvalidInputError(file_message(path, "cannot open landmarks file"));
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception&) {
    throw InvalidInputError(file_message(path, "landmarks file is not valid JSON"));
  }
  std::vector<int> out;
  const int nv = static_cast<int>(surface.n_vertices());
  if (j.contains("vertices")) {
    for (const auto& v : j["vertices"]) {
      if (!v.is_number_integer())
        throw InvalidInputError(file_message(path, "\"vertices\" must hold integers"));
      const int i = v.get<int>();
      if (i < 0 || i >= nv)
        throw InvalidInputError(file_message(path, "landmark vertex " + std::to_string(i) +
                                                       " out of range (mesh has " +
                                                       std::to_string(nv) + " vertices)"));
      out.push_back(i);
    }
  } else if (j.contains("points")) {
    for (const auto& p : j["points"]) {
      if (!p.is_array() || p.size() != 3)
        throw InvalidInputError(file_message(path, "each point needs 3 coordinates"));
      const Eigen::Vector3d x(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      int best = -1;
      double bd = INFINITY;
      for (auto v : surface.vertices()) {
        const double d = (to_eigen(surface.point(v)) - x).squaredNorm();
        if (d < bd) {
          bd = d;
          best = v.idx();
        }
      }
      out.push_back(best);
    }
  } else {
    throw InvalidInputError(file_message(path, "expected a \"vertices\" or \"points\" list"));
  }
  return out;
}

Domain check_parameterization(const Mesh& param, const Mesh& surface, const std::string& param_path,
                              const std::string& surface_path) {
  if (param.n_vertices() != surface.n_vertices() || param.n_faces() != surface.n_faces())
    throw InvalidInputError(
        file_message(param_path, "has " + std::to_string(param.n_vertices()) + " vertices / " +
                                     std::to_string(param.n_faces()) + " faces but " +
                                     surface_path + " has " + std::to_string(surface.n_vertices()) +
                                     " / " + std::to_string(surface.n_faces())));
  if (face_matrix(param) != face_matrix(surface))
    throw InvalidInputError(file_message(param_path, "connectivity differs from " + surface_path));
  const Domain d = detect_domain(surface, surface_path);
  for (auto v : param.vertices()) {
    const Eigen::Vector3d p = to_eigen(param.point(v));
    const bool ok = d == Domain::kSphere ? std::abs(p.norm() - 1) < 1e-6
                                         : std::abs(p.z()) < 1e-9 && p.head<2>().norm() < 1 + 1e-9;
    if (!ok)
      throw InvalidInputError(file_message(
          param_path,
          "vertex " + std::to_string(v.idx()) + " is not " +
              (d == Domain::kSphere ? "on the unit sphere" : "in the unit disk (z = 0)")));
  }
  return d;
}

namespace {

// Applying a Möbius map to the vertices of flat triangles can fold a tiny, nearly degenerate
// one: repair it locally, then apply the normalization again (`normalize`: the repair moves
// the map a little), at most 3 rounds. Returns the vertices untangled.
template <class Normalize>
int repair_folds(const Mesh& surface, Eigen::MatrixXd& uv, Domain domain, int flips_before,
                 Normalize&& normalize) {
  int untangled = 0;
  for (int round = 0; round < 3 && count_flips(surface, uv, domain) > flips_before; ++round) {
    untangled += untangle(surface, uv, domain);
    normalize();
  }
  return untangled;
}

}  // namespace

AlignResult align_parameterization(const Mesh& param, const Mesh& surface, Domain domain,
                                   const AlignOptions& o) {
  AlignResult r;
  r.uv = vertex_matrix(param);
  r.h = mean_curvature_half_density(surface);
  const int flips_before = count_flips(surface, r.uv, domain);
  nlohmann::json rep = {{"mode", o.mode}, {"domain", domain_name(domain)}};
  const std::string rotation = enum_name(o.rotation);
  if (o.rotation != AlignRotation::kFree && o.mode != "canonical")
    throw InvalidInputError("--rotation " + rotation + " needs --mode canonical");
  if (o.mode == "canonical") {
    const Eigen::VectorXd w = face_areas(surface);
    auto center = [&] {
      return domain == Domain::kSphere ? center_sphere(surface, r.uv, w, o.centering)
                                       : center_disk(surface, r.uv, w, o.centering);
    };
    CenteringReport c = center();
    const double initial_mu = c.initial_mu;
    const int untangled = repair_folds(surface, r.uv, domain, flips_before, [&] { c = center(); });
    rep["centering"] = {{"iterations", c.iterations},
                        {"initial_mu", initial_mu},
                        {"final_mu", c.final_mu},
                        {"untangled_vertices", untangled}};
    rep["rotation"] = o.reference.empty() ? rotation : "registered";
    if (o.rotation != AlignRotation::kFree) {
      if (!o.reference.empty())
        throw InvalidInputError("--rotation " + rotation +
                                " and --reference both fix the rotation; give one");
      // h² = H²·A per face: the surface's Willmore energy carried to the domain.
      const Eigen::VectorXd weights =
          o.rotation == AlignRotation::kWillmore ? Eigen::VectorXd(r.h.array().square()) : w;
      if (!(weights.sum() > 0))
        throw InvalidInputError(
            "--rotation willmore: the surface has no curvature to take a "
            "frame from (h is 0 everywhere)");
      const MomentFrame m = moment_frame(surface, r.uv, weights, domain == Domain::kSphere);
      r.uv = (r.uv * m.R.transpose()).eval();
      if (domain == Domain::kSphere) r.uv.rowwise().normalize();
      auto list = [](const Eigen::Vector3d& v) { return std::vector<double>{v[0], v[1], v[2]}; };
      rep["moment_frame"] = {{"eigenvalues", list(m.eigenvalues)},
                             {"third_moments", list(m.third_moments)}};
    }
    if (!o.reference.empty()) {
      MeshFields fields;
      const Mesh ref = read_mesh(o.reference, &fields);
      const ScalarField* h = fields.find_face("h");
      if (!h)
        throw InvalidInputError(
            file_message(o.reference, "no per-face field 'h' (write it with bonnet-align)"));
      for (auto v : ref.vertices()) {
        const auto& p = ref.point(v);
        if (domain == Domain::kSphere ? std::abs(p.norm() - 1) > 1e-6
                                      : std::abs(p[2]) > 1e-9 || p.norm() > 1 + 1e-9)
          throw InvalidInputError(
              file_message(o.reference, "is not a " + domain_name(domain) + " parameterization"));
      }
      double score = 0;
      if (domain == Domain::kSphere) {
        const Eigen::Matrix3d R =
            register_rotation(surface, r.uv, r.h, ref, vertex_matrix(ref), h->vector(), &score);
        r.uv = (r.uv * R.transpose()).eval();
        r.uv.rowwise().normalize();
      } else {
        const double t = register_disk_rotation(surface, r.uv, r.h, ref, vertex_matrix(ref),
                                                h->vector(), &score);
        const Eigen::Matrix3d R = Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        r.uv = (r.uv * R.transpose()).eval();
      }
      rep["registration"] = {{"reference", o.reference}, {"correlation", score}};
    }
  } else if (o.mode == "landmarks") {
    if (o.landmarks.empty())
      throw InvalidInputError("--mode landmarks needs --landmarks FILE.json");
    const std::vector<int> l = read_landmarks(o.landmarks, surface);
    const size_t need = domain == Domain::kSphere ? 3 : 2;
    if (l.size() != need)
      throw InvalidInputError(file_message(
          o.landmarks, "the " + domain_name(domain) + " needs " + std::to_string(need) +
                           " landmarks, got " + std::to_string(l.size())));
    const auto targets = sphere_landmark_targets();
    auto place = [&] {
      if (domain == Domain::kSphere)
        align_sphere_landmarks(r.uv, {l[0], l[1], l[2]}, targets);
      else
        align_disk_landmarks(r.uv, l[0], l[1]);
    };
    place();
    const int untangled = repair_folds(surface, r.uv, domain, flips_before, place);
    double err = 0;
    if (domain == Domain::kSphere) {
      for (int k = 0; k < 3; ++k)
        err = std::max(err, (r.uv.row(l[k]).transpose() - targets[k]).norm());
    } else {
      err = std::max(r.uv.row(l[0]).norm(), std::abs(r.uv(l[1], 1)));
    }
    rep["landmarks"] = l;
    rep["landmark_error"] = err;
    rep["untangled_vertices"] = untangled;
  } else if (o.mode != "none") {
    throw InvalidInputError("unknown --mode '" + o.mode + "' (canonical, landmarks or none)");
  }
  rep["flipped_before"] = flips_before;
  rep["flipped_after"] = count_flips(surface, r.uv, domain);
  const ConformalQuality q = conformal_quality(surface, r.uv, domain);
  rep["max_radius_error"] = q.max_radius_error;
  rep["area_log_std"] = q.area_log_std;
  if (rep["flipped_after"].get<int>() > flips_before)
    throw SolverError("alignment introduced " +
                      std::to_string(rep["flipped_after"].get<int>() - flips_before) +
                      " flipped triangles");
  r.report = rep;
  return r;
}

}  // namespace bonnet
