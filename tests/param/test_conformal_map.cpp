#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "../helpers.h"
#include "core/enum_names.h"
#include "core/errors.h"
#include "geometry/curvature.h"
#include "mesh/primitives.h"
#include "mesh/topology.h"
#include "param/mobius.h"
#include "param/parameterize.h"
#include "remesh/remesh.h"

using namespace bonnet;

namespace {

// Least-squares rotation R with R·a_i ≈ b_i (Kabsch, no translation: both on the sphere).
Eigen::Matrix3d fit_rotation(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::Matrix3d H = A.transpose() * B;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixV() * D * svd.matrixU().transpose();
}

}  // namespace

TEST_CASE("sphere map: a round icosphere maps to itself conformally", "[param]") {
  const Mesh m = icosphere(4, 3.0);
  const Parameterization p = parameterize(m, {}, "icosphere");
  CHECK(p.domain == Domain::kSphere);
  CHECK(p.quality.flipped_triangles == 0);
  CHECK(p.quality.max_radius_error < 1e-12);
  CHECK(p.quality.mean_angle_error_deg < 0.2);
  CHECK(p.quality.area_log_std < 0.05);
}

TEST_CASE("sphere map: flash and cmcf agree on a smooth ellipsoid", "[param]") {
  Mesh m = icosphere(4);
  for (auto v : m.vertices()) {
    auto p = m.point(v);
    m.set_point(v, {2.0 * p[0], p[1], 0.7 * p[2]});
  }
  ParameterizeOptions flash, cmcf;
  cmcf.method = "cmcf";
  const Parameterization a = parameterize(m, flash, "ellipsoid");
  const Parameterization b = parameterize(m, cmcf, "ellipsoid");
  CHECK(a.quality.flipped_triangles == 0);
  CHECK(b.quality.flipped_triangles == 0);
  CHECK(a.quality.mean_angle_error_deg < 1.5);
  CHECK(b.quality.mean_angle_error_deg < 1.5);
}

TEST_CASE("conformal map: wrong topology is rejected naming genus and boundaries", "[param]") {
  for (const char* name : {"elephant", "knot", "femur", "pig"}) {
    INFO(name);
    const Mesh m = read_mesh(test::mesh_path(name));
    try {
      parameterize(m, {}, name);
      FAIL("accepted");
    } catch (const TopologyError& e) {
      const std::string msg = e.what();
      CHECK(msg.find("genus") != std::string::npos);
      CHECK(msg.find("boundary") != std::string::npos);
    }
  }
  ParameterizeOptions o;
  o.domain = "disk";
  CHECK_THROWS_AS(parameterize(icosphere(2), o, "sphere"), TopologyError);
}

TEST_CASE("disk map: boundary on the unit circle, conformal inside", "[param]") {
  // A spherical cap: a fine flat disk lifted by inverse stereographic projection, which is
  // conformal, so the exact answer is the disk itself up to a disk automorphism.
  Mesh cap = disk(30);
  for (auto v : cap.vertices()) {
    const auto p = cap.point(v) * 0.8;
    const double r2 = p[0] * p[0] + p[1] * p[1];
    cap.set_point(v, {2 * p[0] / (1 + r2), 2 * p[1] / (1 + r2), (1 - r2) / (1 + r2)});
  }
  const Parameterization p = parameterize(cap, {}, "cap");
  CHECK(p.domain == Domain::kDisk);
  CHECK(p.quality.flipped_triangles == 0);
  CHECK(p.quality.max_radius_error < 1e-12);
  CHECK(p.quality.mean_angle_error_deg < 0.5);
  for (Eigen::Index i = 0; i < p.uv.rows(); ++i) {
    CHECK(p.uv(i, 2) == 0.0);
    CHECK(p.uv.row(i).norm() <= 1 + 1e-12);
  }
}

TEST_CASE("sphere map: the mean value map is a bijection and near-conformal where it can be",
          "[param]") {
  Mesh m = icosphere(4);
  for (auto v : m.vertices()) {
    auto p = m.point(v);
    m.set_point(v, {2.0 * p[0], p[1], 0.7 * p[2]});
  }
  ConformalSolveReport rep;
  const Eigen::MatrixXd S = mean_value_spherical_map(m, {}, &rep);
  const ConformalQuality q = conformal_quality(m, S, Domain::kSphere);
  CHECK(q.flipped_triangles == 0);
  CHECK(q.max_radius_error < 1e-12);
  CHECK(rep.iterations == 4);  // every hemisphere correction kept on a smooth shape
  CHECK(q.mean_angle_error_deg < 1.5);
  CHECK_THROWS_AS(mean_value_spherical_map(test::remeshed("mushroom", 1000)), TopologyError);
}

TEST_CASE("sphere map never fails: limbed shapes at 1k fall back to the mean value map",
          "[param][real]") {
  // FLASH's untangling and cMCF both fail on these at 1000 vertices (docs/results.md); the
  // chain ends with the mean value map, a bijection: no flips, poor angles where the limbs
  // are thinner than double precision holds.
  for (const std::string name : {"camel", "cow", "dino", "man"}) {
    INFO(name);
    const Mesh& m = test::remeshed(name, 1000);
    const Parameterization p = parameterize(m, {}, name);
    CHECK(p.method == "mean-value");
    CHECK(!p.fallback_reason.empty());
    CHECK(p.quality.flipped_triangles == 0);
    CHECK(p.quality.max_radius_error < 1e-9);
    ParameterizeOptions strict;
    strict.fallback = "cmcf";
    CHECK_THROWS_AS(parameterize(m, strict, name), SolverError);
  }
  // The disk's fallback: a bijection with the boundary on the circle, on a disk the
  // flattening maps ("negative" at 5k, where it once folded) ...
  const Mesh& neg = test::remeshed("negative", 5000);
  const Eigen::MatrixXd uv = mean_value_disk_map(neg);
  const ConformalQuality q = conformal_quality(neg, uv, Domain::kDisk);
  CHECK(q.flipped_triangles == 0);
  CHECK(q.max_radius_error < 1e-12);
  // ... and where it folds: CGAL's poly2x^2+y^2 at 5k, whose sharp corner packs the conformal
  // boundary 1e-10 apart. The fallback keeps the flattening's boundary under a floor of 1 % of
  // the arc length share, then extends harmonically (a boundary by arc length did much worse;
  // the figures are in docs/results.md).
  const std::string poly = "poly2x^2+y^2-0.062500";
  const Mesh& pm = test::remeshed(poly, 5000);
  ParameterizeOptions bff_only;
  bff_only.fallback = "none";
  CHECK_THROWS_AS(parameterize(pm, bff_only, poly), SolverError);
  const Parameterization pp = parameterize(pm, {}, poly);
  CHECK(pp.method == "mean-value");
  CHECK(pp.quality.flipped_triangles == 0);
  CHECK(pp.quality.max_radius_error < 1e-12);
  CHECK(pp.quality.mean_angle_error_deg < 4.0);
  CHECK(pp.solve.boundary_floor > 0);
}

TEST_CASE("sphere map on CGAL meshes at 5000 vertices", "[param][real]") {
  // Measured quality (docs/results.md): the 1.5° mean is not reachable at this
  // resolution for shapes with long protrusions (both FLASH and cMCF give the same figures);
  // the bounds below hold the measured values with a margin.
  const std::map<std::string, double> mean_bound = {
      {"cow", 7.5},       {"bull", 7.0}, {"camel", 9.0},       {"homer", 5.5},
      {"armadillo", 7.5}, {"hand", 2.0}, {"triceratops", 6.0}, {"bunny00", 3.0}};
  for (const auto& [name, bound] : mean_bound) {
    INFO(name);
    const Mesh& m = test::remeshed(name);
    const Parameterization p = parameterize(m, {}, name);
    CHECK(p.quality.flipped_triangles == 0);
    CHECK(p.quality.max_radius_error < 1e-9);
    CHECK(p.quality.mean_angle_error_deg <= bound);
    // Canonical centering to |μ| <= 1e-8, still on the sphere and unflipped.
    AlignOptions ao;
    const AlignResult r =
        align_parameterization(mesh_from_matrices(p.uv, face_matrix(m)), m, p.domain, ao);
    CHECK(r.report["centering"]["final_mu"].get<double>() <= 1e-8);
    CHECK(r.report["flipped_after"].get<int>() == 0);
    CHECK(r.report["max_radius_error"].get<double>() < 1e-9);
  }
}

TEST_CASE("sphere centering converges where the map compresses limbs a millionfold",
          "[param][real]") {
  // homer remeshed with --pin-min-slot 1: its map puts most of the area weight on faces a
  // Möbius step moves far past the centre. Without the step's backtracking, |μ| was 0.96
  // after 50 iterations.
  RemeshOptions ro;
  ro.target_vertices = 5000;
  ro.pin_min_slot = 1;
  const Mesh m = remesh(read_mesh(test::mesh_path("homer")), ro);
  const Parameterization p = parameterize(m, {}, "homer");
  const AlignResult r =
      align_parameterization(mesh_from_matrices(p.uv, face_matrix(m)), m, p.domain, {});
  CHECK(r.report["centering"]["final_mu"].get<double>() <= 1e-8);
  CHECK(r.report["centering"]["iterations"].get<int>() <= 20);
  CHECK(r.report["flipped_after"].get<int>() == 0);
}

TEST_CASE("disk map on CGAL meshes at 5000 vertices", "[param][real]") {
  const std::map<std::string, double> mean_bound = {
      {"mushroom", 1.5}, {"nefertiti", 1.0}, {"lion-head", 3.0}, {"mannequin-devil", 3.0}};
  for (const auto& [name, bound] : mean_bound) {
    INFO(name);
    const Mesh& m = test::remeshed(name);
    const Parameterization p = parameterize(m, {}, name);
    CHECK(p.domain == Domain::kDisk);
    CHECK(p.quality.flipped_triangles == 0);
    CHECK(p.quality.max_radius_error < 1e-9);
    CHECK(p.quality.mean_angle_error_deg <= bound);
  }
}

TEST_CASE("canonical alignment removes rigid motion and scale", "[param][real]") {
  const Mesh& m = test::remeshed("hand");
  const Mesh moved =
      test::transformed(m, test::random_rotation(11), Eigen::Vector3d(3, -1, 2), 7.5);
  const Eigen::MatrixXd a = test::aligned_parameterization(m, "hand"),
                        b = test::aligned_parameterization(moved, "hand");
  const Eigen::Matrix3d R = fit_rotation(a, b);
  const double err = ((a * R.transpose()) - b).rowwise().norm().maxCoeff();
  CHECK(err <= 1e-3);
}

TEST_CASE("moment frame: the aligned map no longer depends on the pose or the map's rotation",
          "[param][real]") {
  AlignOptions moments;
  for (const auto& [name, rotation] : std::vector<std::pair<std::string, AlignRotation>>{
           {"hand", AlignRotation::kMoments},
           {"nefertiti", AlignRotation::kMoments},
           {"hand", AlignRotation::kWillmore},
           {"nefertiti", AlignRotation::kWillmore}}) {
    moments.rotation = rotation;
    auto align = [&](const Mesh& surface, const Eigen::MatrixXd& uv, Domain domain) {
      return align_parameterization(mesh_from_matrices(uv, face_matrix(surface)), surface, domain,
                                    moments);
    };
    const Mesh& m = test::remeshed(name, 2000);
    const Parameterization p = parameterize(m, {}, name);
    const bool sphere = p.domain == Domain::kSphere;
    const AlignResult a = align(m, p.uv, p.domain);
    // The map turned by an arbitrary rotation of its domain (about z for the disk).
    const Eigen::Matrix3d R0 =
        sphere ? test::random_rotation(5)
               : Eigen::AngleAxisd(2.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const AlignResult b = align(m, p.uv * R0.transpose(), p.domain);
    CHECK((a.uv - b.uv).rowwise().norm().maxCoeff() <= 1e-6);
    // The surface moved rigidly and scaled, mapped again from scratch.
    const Mesh moved =
        test::transformed(m, test::random_rotation(11), Eigen::Vector3d(3, -1, 2), 7.5);
    const Parameterization q = parameterize(moved, {}, name);
    const AlignResult c = align(moved, q.uv, q.domain);
    CHECK((a.uv - c.uv).rowwise().norm().maxCoeff() <= 1e-3);
    // The frame is well determined here: distinct eigenvalues, third moments away from 0.
    const auto& f = a.report["moment_frame"];
    const double l0 = f["eigenvalues"][0], l1 = f["eigenvalues"][1], t0 = f["third_moments"][0];
    INFO(name << ", " << enum_name(rotation) << ": eigenvalues " << f["eigenvalues"].dump()
              << ", third moments " << f["third_moments"].dump());
    CHECK(l0 - l1 > 0.01);
    CHECK(t0 > 1e-3);
  }
  AlignOptions both = moments;
  both.reference = "ref.ply";
  const Mesh s = icosphere(2);
  CHECK_THROWS_AS(align_parameterization(s, s, Domain::kSphere, both), InvalidInputError);
  // An unknown name is refused where names become values (flags and params JSON).
  CHECK_THROWS_AS(parse_enum<AlignRotation>("pca", "--rotation"), InvalidInputError);
  AlignOptions landmarks = moments;
  landmarks.mode = "landmarks";
  CHECK_THROWS_AS(align_parameterization(s, s, Domain::kSphere, landmarks), InvalidInputError);
}

TEST_CASE("rotation registration recovers a known rotation of the map", "[param][real]") {
  const Mesh& m = test::remeshed("blobby", 2000);
  const Eigen::MatrixXd S = test::aligned_parameterization(m, "blobby");
  const Eigen::VectorXd h = mean_curvature_half_density(m);
  for (unsigned seed : {3u, 8u}) {
    const Eigen::Matrix3d R0 = test::random_rotation(seed);
    double score = 0;
    // The moving map is R0·S; the registration must rotate it back onto S.
    const Eigen::Matrix3d R = register_rotation(m, S * R0.transpose(), h, m, S, h, &score);
    const double angle = Eigen::AngleAxisd(R * R0).angle() * 180 / M_PI;
    CHECK(angle < 2.0);
    CHECK(score > 0.9);  // nearest-neighbour sampling of h keeps it below 1
  }
}

TEST_CASE("rotation registration: a folded surface sampled twice", "[param]") {
  // A sphere with folds about a twentieth of its circumference wide (log r: twelve plane waves
  // of frequency 20, like the sulcal class's degrees 10–24), remeshed twice: the second run takes
  // one more remeshing iteration, which moves every vertex by a fraction of an edge. Registering
  // one map to the other must find the rotation the two maps differ by, read off through
  // corresponding surface points.
  Mesh fine = icosphere(5);
  std::mt19937 gen(4);
  std::normal_distribution<double> n01;
  std::vector<Eigen::Vector3d> waves;
  for (int k = 0; k < 12; ++k) waves.push_back(Eigen::Vector3d(n01(gen), n01(gen), n01(gen)));
  for (auto v : fine.vertices()) {
    const Eigen::Vector3d u = to_eigen(fine.point(v)).normalized();
    double s = 0;
    for (size_t k = 0; k < waves.size(); ++k) s += std::cos(20 * waves[k].normalized().dot(u) + k);
    fine.set_point(v, to_openmesh(std::exp(0.04 * s) * u));
  }
  RemeshOptions once;
  once.target_vertices = 2000;
  RemeshOptions again = once;
  again.iterations += 1;
  const Mesh a = remesh(fine, once), b = remesh(fine, again);
  const Eigen::MatrixXd Sa = test::aligned_parameterization(a, "folded a"),
                        Sb = test::aligned_parameterization(b, "folded b");
  const Eigen::MatrixXd Va = vertex_matrix(a), Vb = vertex_matrix(b);
  // Where each vertex of b lies in a's map: at a's nearest vertex (within half an edge).
  Eigen::MatrixXd target(Sb.rows(), 3);
  for (Eigen::Index i = 0; i < Vb.rows(); ++i) {
    Eigen::Index j = 0;
    (Va.rowwise() - Vb.row(i)).rowwise().squaredNorm().minCoeff(&j);
    target.row(i) = Sa.row(j);
  }
  const Eigen::Matrix3d R = register_rotation(b, Sb, mean_curvature_half_density(b), a, Sa,
                                              mean_curvature_half_density(a));
  std::vector<double> off;
  for (Eigen::Index i = 0; i < Sb.rows(); ++i)
    off.push_back(std::acos(std::clamp((R * Sb.row(i).transpose()).dot(target.row(i)), -1.0, 1.0)) *
                  180 / M_PI);
  std::nth_element(off.begin(), off.begin() + off.size() / 2, off.end());
  // Degrees. A search on the raw h (3000 rotations, then local refinement) lands in a wrong
  // basin here; the search on smoothed h must not.
  CHECK(off[off.size() / 2] < 3.0);
}

TEST_CASE("disk rotation registration recovers a known rotation", "[param][real]") {
  const Mesh& m = test::remeshed("mushroom", 2000);
  const Eigen::MatrixXd D = test::aligned_parameterization(m, "mushroom");
  const Eigen::VectorXd h = mean_curvature_half_density(m);
  for (double deg : {37.0, 200.0}) {
    const Eigen::Matrix3d R0 =
        Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    double score = 0;
    const double t = register_disk_rotation(m, D * R0.transpose(), h, m, D, h, &score);
    // t must undo the rotation: t + deg = 0 (mod 360), to the grid's 0.5°.
    const double off = std::remainder(t * 180 / M_PI + deg, 360.0);
    CHECK(std::abs(off) <= 1.0);
    CHECK(score > 0.9);
  }
}

TEST_CASE("landmark alignment puts the landmarks exactly in place", "[param]") {
  const Mesh m = icosphere(3);
  Parameterization p = parameterize(m, {}, "sphere");
  Eigen::MatrixXd S = p.uv;
  align_sphere_landmarks(S, {5, 100, 400});
  const auto t = sphere_landmark_targets();
  CHECK((S.row(5).transpose() - t[0]).norm() <= 1e-9);
  CHECK((S.row(100).transpose() - t[1]).norm() <= 1e-9);
  CHECK((S.row(400).transpose() - t[2]).norm() <= 1e-9);
  CHECK((S.rowwise().norm().array() - 1).abs().maxCoeff() < 1e-12);
  CHECK(count_flips(m, S, Domain::kSphere) == 0);

  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(3, 3);
  D.row(0) << 0.3, -0.2, 0;
  D.row(1) << -0.5, 0.4, 0;
  D.row(2) << 0.6, 0.8, 0;  // on the circle
  align_disk_landmarks(D, 0, 1);
  CHECK(D.row(0).norm() <= 1e-15);
  CHECK(std::abs(D(1, 1)) <= 1e-15);
  CHECK(D(1, 0) > 0);
  CHECK(std::abs(D.row(2).norm() - 1) < 1e-15);
}

TEST_CASE("sphere centering: a Möbius-distorted sphere comes back centred", "[param]") {
  const Mesh m = icosphere(3);
  Eigen::MatrixXd S = vertex_matrix(m);
  // Push mass toward +x with a landmark Möbius map, then centre with uniform weights.
  align_sphere_landmarks(S, {0, 1, 2},
                         {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.99, 0.141, 0).normalized(),
                          Eigen::Vector3d(0.99, 0, 0.141).normalized()});
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(m.n_faces());
  const CenteringReport r = center_sphere(m, S, w);
  CHECK(r.initial_mu > 0.5);
  CHECK(r.final_mu < 1e-10);
  CHECK((S.rowwise().norm().array() - 1).abs().maxCoeff() < 1e-12);
}
