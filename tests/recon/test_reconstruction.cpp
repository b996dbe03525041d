#include <catch2/catch.hpp>

#include "../helpers.h"
#include "core/errors.h"
#include "eval/metrics.h"
#include "flow_options.h"
#include "geometry/curvature.h"
#include "geometry/quality.h"
#include "mesh/primitives.h"
#include "mesh/topology.h"
#include "param/parameterize.h"
#include "raster/representation.h"
#include "recon/area_calibration.h"
#include "recon/cvt.h"
#include "recon/dirac.h"
#include "remesh/remesh.h"

using namespace bonnet;

namespace {
Mesh ellipsoid(int level = 4) {
  Mesh m = icosphere(level);
  for (auto v : m.vertices()) {
    const auto p = m.point(v);
    m.set_point(v, {2.0 * p[0], p[1], 0.7 * p[2]});
  }
  return m;
}

// The pipeline rasterizes equal-area remeshes (the stretched icosphere's faces differ by
// 2.8x, and h, a half-density, would not carry over to cvt's equal-area faces).
Representation ellipsoid_representation() {
  RemeshOptions o;
  o.target_vertices = 2562;
  const Mesh m = remesh(ellipsoid(), o);
  return rasterize_sphere(m, test::aligned_parameterization(m, "ellipsoid"), {});
}
}  // namespace

TEST_CASE("cvt: spherical Delaunay of icosphere vertices is the icosphere", "[recon]") {
  const Mesh ico = icosphere(3);
  const Eigen::MatrixXi T = spherical_delaunay(vertex_matrix(ico));
  CHECK(T.rows() == static_cast<Eigen::Index>(ico.n_faces()));
  const Mesh m = mesh_from_matrices(vertex_matrix(ico), T);  // validated: manifold, oriented
  CHECK(topology(m).genus == 0);
  CHECK(face_areas(m).minCoeff() > 0);
}

TEST_CASE("cvt: a domain mesh from an ellipsoid's tensor", "[recon]") {
  const Representation rep = ellipsoid_representation();
  CvtOptions o;
  const CvtResult r = cvt_from_representation(rep, o);
  INFO("vertices " << r.mesh.n_vertices() << " expected " << r.expected_points);
  CHECK(std::abs(static_cast<double>(r.mesh.n_vertices()) - rep.vertex_count) <
        0.05 * rep.vertex_count);
  CHECK(topology(r.mesh).genus == 0);
  CHECK(r.iterations == 10);
  CHECK(r.fraction_min_angle_ge_25 > 0.97);
  CHECK(r.target_area.sum() == Approx(rep.surface_area));
  // The target h carries the shape's Willmore energy (≈ the ellipsoid's own).
  RemeshOptions ro;
  ro.target_vertices = 2562;
  const double W = mean_curvature_half_density(remesh(ellipsoid(), ro)).squaredNorm();
  CHECK(r.target_h.squaredNorm() == Approx(W).epsilon(0.1));
  // Deterministic given the seed; another seed gives other points.
  CHECK(vertex_matrix(cvt_from_representation(rep, o).mesh) == vertex_matrix(r.mesh));
  o.seed = 7;
  const Eigen::MatrixXd other = vertex_matrix(cvt_from_representation(rep, o).mesh);
  CHECK((other.rows() != static_cast<Eigen::Index>(r.mesh.n_vertices()) ||
         other != vertex_matrix(r.mesh)));
  // Density scale m: m times the points, h / √m (W kept).
  o.density_scale = 2;
  const CvtResult r2 = cvt_from_representation(rep, o);
  CHECK(r2.mesh.n_vertices() == Approx(2.0 * r.mesh.n_vertices()).epsilon(0.05));
  CHECK(r2.target_h.squaredNorm() == Approx(r.target_h.squaredNorm()).epsilon(0.1));
  // Out-of-range point counts.
  o.density_scale = 1e-3;
  CHECK_THROWS_AS(cvt_from_representation(rep, o), InvalidInputError);
  o.density_scale = 1e3;
  CHECK_THROWS_AS(cvt_from_representation(rep, o), InvalidInputError);
}

TEST_CASE("cvt: the target h is a half-density of each face's own area", "[recon]") {
  // On a round sphere H is 1 everywhere, so h_f² / A*_f should be the same on every cvt face
  // whatever its size (cvt's faces are not equal: std log A* ≈ 0.17 here). What is left is the
  // tensor's own variation (the remesh's faces and their discrete h).
  RemeshOptions o;  // equal-area, as the pipeline rasterizes
  o.target_vertices = 2562;
  const Mesh sphere = remesh(icosphere(5), o);
  const Representation rep =
      rasterize_sphere(sphere, test::aligned_parameterization(sphere, "sphere"), {});
  const CvtResult r = cvt_from_representation(rep, {});
  const Eigen::ArrayXd a = r.target_area.array();
  const auto stdev = [](const Eigen::ArrayXd& x) {
    return std::sqrt((x - x.mean()).square().mean());
  };
  const Eigen::ArrayXd ratio = (r.target_h.array().square() / a).log();
  // The same with one global factor √(2V/F) instead (until 2026-12-17).
  const Eigen::ArrayXd value2 = r.target_h.array().square() * rep.surface_area /
                                (2.0 * static_cast<double>(rep.vertex_count)) / a;
  const Eigen::ArrayXd global =
      (value2 * (2.0 * static_cast<double>(rep.vertex_count) / static_cast<double>(a.size())) / a)
          .log();
  INFO("std log A* " << stdev(a.log()) << ", std log h²/A* " << stdev(ratio)
                     << ", with the global factor " << stdev(global));
  CHECK(stdev(ratio) < 0.12);
  CHECK(stdev(global) > 0.15);
  CHECK(std::exp(ratio.mean()) == Approx(1).epsilon(0.03));  // H² = 1
}

TEST_CASE("cvt: the points follow the density where the map compresses", "[recon]") {
  // A sphere with six narrow bumps: the conformal map compresses their tops (as it does a
  // folded surface's pits and crests) to small spots of high 𝔡. The cvt mesh should have as
  // many points there as the remesh had vertices with --lloyd-exponent 2. Lloyd weighted by
  // 𝔡 itself (the default, the paper's formula) moves points out of such spots: a CVT's point
  // density goes as the square root of its weight.
  const Eigen::Vector3d tips[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                   {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  Mesh bumpy = icosphere(6);
  for (auto v : bumpy.vertices()) {
    const Eigen::Vector3d p = to_eigen(bumpy.point(v)).normalized();
    double r = 1;
    for (const auto& t : tips) r += 0.5 * std::exp(-(p - t).squaredNorm() / 0.04);
    bumpy.set_point(v, to_openmesh(r * p));
  }
  RemeshOptions ro;
  ro.target_vertices = 2562;
  const Mesh surface = remesh(bumpy, ro);
  const Eigen::MatrixXd S = test::aligned_parameterization(surface, "bumpy");
  const Representation rep = rasterize_sphere(surface, S, {});
  // The remesh's vertices on the bumps' tops, and the cvt points whose nearest remesh vertex
  // (in the domain) is one of them.
  const Eigen::VectorXd radius = vertex_matrix(surface).rowwise().norm();
  const auto on_tops = [&](const Eigen::MatrixXd& X) {
    int count = 0;
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      Eigen::Index nearest;
      (S.rowwise() - X.row(i)).rowwise().squaredNorm().minCoeff(&nearest);
      count += radius[nearest] > 1.3 ? 1 : 0;
    }
    return static_cast<double>(count);
  };
  const double remesh_count = (radius.array() > 1.3).count();
  CvtOptions o;
  const double plain = on_tops(vertex_matrix(cvt_from_representation(rep, o).mesh));
  o.lloyd_exponent = 2;
  const double squared = on_tops(vertex_matrix(cvt_from_representation(rep, o).mesh));
  INFO("remesh " << remesh_count << ", cvt " << squared << ", weighted by the density itself "
                 << plain);
  CHECK(remesh_count > 150);
  CHECK(squared == Approx(remesh_count).epsilon(0.08));  // 188
  CHECK(plain < 0.88 * remesh_count);                    // 157
  o.lloyd_exponent = -1;
  CHECK_THROWS_AS(cvt_from_representation(rep, o), InvalidInputError);
}

TEST_CASE("area calibration: identity and kernel", "[recon]") {
  const Mesh m = ellipsoid(3);
  // u = 0: constants are in the kernel of K.
  VertexBlocks blocks(m);
  const auto& K = calibration_energy(m, Eigen::VectorXd::Zero(m.n_vertices()), blocks);
  Eigen::VectorXcd one = Eigen::VectorXcd::Zero(2 * m.n_vertices());
  for (int i = 0; i < static_cast<int>(m.n_vertices()); ++i) one[2 * i] = 1;
  CHECK((K * one).norm() < 1e-12 * K.norm());
  // φ ≡ 1 through the edge formula and the Poisson solve returns the input.
  Eigen::MatrixXd X = integrate_edge_vectors(m, vertex_spin_edges(m, one));
  const Eigen::MatrixXd V = vertex_matrix(m);
  X.rowwise() += V.row(0);
  CHECK((X - V).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("area calibration lowers the area distortion of a sheared sphere", "[recon]") {
  // Equal-area target; the input is an icosphere pulled toward one pole (unequal areas).
  Mesh m = icosphere(3);
  for (auto v : m.vertices()) {
    const Eigen::Vector3d p = to_eigen(m.point(v));
    m.set_point(v, to_openmesh((p + Eigen::Vector3d(0, 0, 0.6)).normalized()));
  }
  for (const CalibrationMode mode : {CalibrationMode::kPrescribed, CalibrationMode::kPaper}) {
    AreaCalibrationOptions o;
    o.mode = mode;
    const AreaCalibrationResult r = calibrate_areas(m, o);
    INFO("mode " << static_cast<int>(mode) << " before " << r.area_log_std_before << " after "
                 << r.area_log_std_after);
    if (mode == CalibrationMode::kPrescribed)
      CHECK(r.area_log_std_after < 0.5 * r.area_log_std_before);
    CHECK(r.vertices.allFinite());
    CHECK(r.eigen_residual < 1e-6);
  }
}

TEST_CASE("vertex baseline: a vanishing step reproduces the domain", "[recon]") {
  const Mesh m = ellipsoid(3);
  DiracOptions o;
  o.op = SpinOperator::kVertex;
  o.steps = 1;
  o.step_length = 1e-12;
  o.undo_worse_steps = false;
  const DiracResult r =
      dirac_reconstruct(m, mean_curvature_half_density(m), test::resolved_for_own_target(o));
  const ShapeMetrics e = evaluate_shapes(m, mesh_from_matrices(r.vertices, face_matrix(m)));
  CHECK(e.hausdorff < 1e-6);
}

TEST_CASE("reconstruction from the parameterization with the original h (CGAL meshes, 5k)",
          "[recon][real]") {
  // After the face flow + prescribed calibration (figures in docs/results.md): calibration
  // lowers the area distortion on all six; the face operator beats the vertex baseline on
  // most shapes.
  int face_wins_rw = 0, face_wins_cd = 0;
  for (const char* name : {"cow", "bull", "homer", "camel", "triceratops", "hand"}) {
    INFO(name);
    const Mesh& surface = test::remeshed(name, 5000);
    const Mesh domain =
        mesh_from_matrices(test::aligned_parameterization(surface, name), face_matrix(surface));
    const Eigen::VectorXd h = mean_curvature_half_density(surface);
    double rw[2], cd[2], compressed_share[2];
    for (int k = 0; k < 2; ++k) {
      DiracOptions o;
      o.op = k == 0 ? SpinOperator::kFace : SpinOperator::kVertex;
      o.target_area = face_areas(surface).sum();
      o.steps = 5;  // both operators on the same budget of five steps, as measured
      o.step_length = 0.5;
      const DiracResult r = dirac_reconstruct(domain, h, test::resolved_for_own_target(o));
      REQUIRE(r.vertices.allFinite());
      CHECK(r.final_relative_willmore < r.initial_relative_willmore);
      rw[k] = r.final_relative_willmore;
      compressed_share[k] = r.compressed_relative_willmore / r.final_relative_willmore;
      const AreaCalibrationResult c =
          calibrate_areas(mesh_from_matrices(r.vertices, face_matrix(surface)), {});
      CHECK(c.area_log_std_after < c.area_log_std_before);
      cd[k] =
          evaluate_shapes(surface, mesh_from_matrices(c.vertices, face_matrix(surface))).chamfer_l1;
    }
    CHECK(cd[0] < 0.06);
    // The remaining r.W sits in the conformally compressed faces (domain area < 1 % of the
    // mean), on all but hand, whose r.W is small anyway.
    if (std::string(name) != "hand") CHECK(compressed_share[0] > 0.8);
    face_wins_rw += rw[0] < rw[1] ? 1 : 0;
    face_wins_cd += cd[0] < cd[1] ? 1 : 0;
  }
  CHECK(face_wins_rw >= 4);
  CHECK(face_wins_cd >= 5);
}

TEST_CASE("limb-free control (blobby, 5k): the issue's reconstruction targets hold",
          "[recon][real]") {
  // Without limbs the conformal map compresses no face below 1 % of the mean area, and the
  // flow meets the targets the six limbed shapes miss.
  const Mesh& surface = test::remeshed("blobby", 5000);
  REQUIRE(parameterize(surface, {}, "blobby").domain == Domain::kSphere);
  const Mesh domain =
      mesh_from_matrices(test::aligned_parameterization(surface, "blobby"), face_matrix(surface));
  const Eigen::VectorXd h = mean_curvature_half_density(surface);
  DiracOptions o;
  o.target_area = face_areas(surface).sum();
  const DiracResult r = dirac_reconstruct(domain, h, test::resolved_for_own_target(o));
  CHECK(r.final_relative_willmore < 0.01);
  CHECK(r.compressed_face_share == 0);
  CHECK(r.min_domain_area_ratio > 0.01);
  const AreaCalibrationResult c =
      calibrate_areas(mesh_from_matrices(r.vertices, face_matrix(surface)), {});
  CHECK(c.area_log_std_after < c.area_log_std_before);
  const Mesh final_mesh = mesh_from_matrices(c.vertices, face_matrix(surface));
  CHECK(relative_willmore(final_mesh, h) < 0.015);
  const ShapeMetrics m = evaluate_shapes(surface, final_mesh);
  CHECK(m.hausdorff < 0.01);
  CHECK(m.chamfer_l1 < 0.005);
}

TEST_CASE("round trip (blobby, 5k): comparing smoothed h brings the result closer",
          "[recon][real]") {
  // The cvt mesh's h comes from the tensor, not from a surface with that tessellation: placed
  // exactly on mushroom's surface, a cvt mesh's own h differs from the tensor's by r.W/W 0.14,
  // and one round of face averaging of both brings that to 0.05. Comparing averaged h lets
  // the flow stop chasing the face-to-face part (docs/design.md#smoothed-comparison).
  const Mesh& surface = test::remeshed("blobby", 5000);
  const Eigen::MatrixXd S = test::aligned_parameterization(surface, "blobby");
  const Representation rep = rasterize_sphere(surface, S, {});
  const CvtResult cvt = cvt_from_representation(rep, {});
  double cd[2];
  for (const int k : {0, 1}) {
    DiracOptions o;
    o.curvature_smoothing = k;
    o.target_face_areas = cvt.target_area;
    o.target_area = cvt.target_area.sum();
    const DiracResult r =
        dirac_reconstruct(cvt.mesh, cvt.target_h, test::resolved_for_own_target(o));
    REQUIRE(r.vertices.allFinite());
    AreaCalibrationOptions co;
    co.target_face_areas = cvt.target_area;
    const AreaCalibrationResult c =
        calibrate_areas(mesh_from_matrices(r.vertices, face_matrix(cvt.mesh)), co);
    cd[k] =
        evaluate_shapes(surface, mesh_from_matrices(c.vertices, face_matrix(cvt.mesh))).chamfer_l1;
  }
  WARN("blobby 5k round trip CD-L1: unsmoothed " << cd[0] << ", smoothed " << cd[1]);
  CHECK(cd[1] < 0.8 * cd[0]);
  CHECK(cd[1] < 0.0015);
}

TEST_CASE("face flow on a disk domain (mushroom): boundary faces close, steps keep converging",
          "[recon][real]") {
  // Regression: a flat disk has H = 0 at the first step, and a sparsity pattern that dropped
  // those zeros broke the reused symbolic factorization at the second step.
  const Mesh& surface = test::remeshed("mushroom", 2000);
  const Parameterization p = parameterize(surface, {}, "mushroom");
  REQUIRE(p.domain == Domain::kDisk);
  const Mesh domain = mesh_from_matrices(p.uv, face_matrix(surface));
  DiracOptions o;
  o.target_area = face_areas(surface).sum();
  const DiracResult r = dirac_reconstruct(domain, mean_curvature_half_density(surface),
                                          test::resolved_for_own_target(o));
  int accepted = 0;
  for (const auto& s : r.steps) accepted += s.accepted ? 1 : 0;
  CHECK(accepted >= 5);  // every step of the flow's first five accepted
  for (size_t k = 0; k < 5 && k < r.steps.size(); ++k) CHECK(r.steps[k].accepted);
  CHECK(r.final_relative_willmore < 0.05);
  const AreaCalibrationResult c =
      calibrate_areas(mesh_from_matrices(r.vertices, face_matrix(surface)), {});
  const ShapeMetrics e =
      evaluate_shapes(surface, mesh_from_matrices(c.vertices, face_matrix(surface)));
  WARN("mushroom 2000: r.W/W " << r.final_relative_willmore << ", CD-L1 " << e.chamfer_l1);
  CHECK(e.chamfer_l1 < 0.03);
}

TEST_CASE("direct flow on a disk with compressed parts (lion-head): the shorter step holds",
          "[recon][real]") {
  // Compared unsmoothed, a step of 0.5 moved the metric too far: the flow reached the same
  // r.W/W but a worse calibrated lion-head than the default 0.25 (docs/notes.md,
  // 2026-12-17 (night)).
  const Mesh& surface = test::remeshed("lion-head", 5000);
  const Eigen::MatrixXd uv = test::aligned_parameterization(surface, "lion-head");
  const Mesh domain = mesh_from_matrices(uv, face_matrix(surface));
  double cd[2];
  for (const int k : {0, 1}) {
    DiracOptions o;
    o.step_length = k == 0 ? -1 : 0.5;
    o.target_area = face_areas(surface).sum();
    o.target_face_areas = face_areas(surface);
    const DiracResult r = dirac_reconstruct(domain, mean_curvature_half_density(surface),
                                            test::resolved_for_own_target(o));
    REQUIRE(r.vertices.allFinite());
    const AreaCalibrationResult c =
        calibrate_areas(mesh_from_matrices(r.vertices, face_matrix(surface)), {});
    cd[k] =
        evaluate_shapes(surface, mesh_from_matrices(c.vertices, face_matrix(surface))).chamfer_l1;
  }
  WARN("lion-head 5k direct CD-L1: t = 0.25 " << cd[0] << ", t = 0.5 " << cd[1]);
  CHECK(cd[0] < 0.006);
  CHECK(cd[0] < 0.6 * cd[1]);
}

TEST_CASE("cvt: a disk domain mesh keeps its boundary free of slivers", "[recon]") {
  Mesh cap = disk(20);  // a paraboloid cap, one boundary loop
  for (auto v : cap.vertices()) {
    const auto p = cap.point(v);
    cap.set_point(v, {p[0], p[1], 0.4 * (1 - p[0] * p[0] - p[1] * p[1])});
  }
  const Parameterization p = parameterize(cap, {}, "cap");
  REQUIRE(p.domain == Domain::kDisk);
  const Representation rep = rasterize_disk(cap, p.uv, {});
  const CvtResult r = cvt_from_representation(rep, {});
  const TopologyInfo t = topology(r.mesh);
  CHECK(t.boundary_loops == 1);
  CHECK(t.genus == 0);
  CHECK(r.min_angle_deg > 10);  // the convex-hull slivers are dropped
  CHECK(r.fraction_min_angle_ge_25 > 0.95);
  CHECK(std::abs(static_cast<double>(r.mesh.n_vertices()) - rep.vertex_count) <
        0.05 * rep.vertex_count);
}
