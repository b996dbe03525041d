// bonnet-generate-family -o OUT_DIR [--per-class N] [--classes a,b,...] [--level L] [--seed S]
//   [--random-pose]
// A generated dataset of genus-0 shapes for training on a CPU in minutes: star-shaped bodies
// r(u) = exp(Σ c_lm Y_lm(u)) on an icosphere (real orthonormal spherical harmonics), with
// class-specific mean coefficients and per-shape noise on the low degrees:
//   elongated   c_20 = +0.5 (prolate)          flattened  c_20 = -0.45 (oblate)
//   four-lobed  c_44 = +0.6 (four equatorial lobes)
//   folded      fixed random coefficients of degrees 8..12 (a bumpy, folded surface)
//   sulcal      per-shape random coefficients of degrees 10..24 with std(Σ c Y) =
//               --sulcal-amplitude: deep, cortex-like folds without limbs (the fidelity set)
//   cortex      an elongated body (c_20 = 0.3) whose fold field n (degrees 8..16, std 1) goes
//   through
//               −D·exp(−(n/w)²) + a·n: narrow valleys of depth D = --cortex-depth along the
//               zero lines of n (width w = --cortex-width in units of n's std), walls nearly
//               touching, between rounded gyral crowns (a = 0.03)
// Noise: c_lm ~ N(0, (0.12/l)²) for 2 <= l <= 4, independent per shape.
// A second generator, never used to tune the learning (docs/results.md keeps its figures
// apart): superellipsoids |x/a|ⁿ + |y/b|ⁿ + |z/c|ⁿ = 1 under Barr's deformations, with a, b, c
// scaled by exp(N(0, 0.1²)) each, n + N(0, 0.3²) and each deformation by exp(N(0, 0.2²)):
//   capsule  a = b = 0.55, c = 1.4, n = 2.5    box      a = b = c = 1, n = 6 (a rounded cube)
//   pear     a = b = 0.8, c = 1.2, n = 2, tapered x, y ×(1 + 0.45 z)
//   banana   a = b = 0.45, c = 1.4, n = 2, bent x += 0.45 z²
//   twisted  a = 1, b = 0.45, c = 1.2, n = 4, twisted about z by 1.3 z radians
// Deterministic given the seed. Writes OUT_DIR/<class>_<k>.off. The radial parameterization is not
// conformal and is never used: the meshes go through the whole pipeline like any other input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <CLI/CLI.hpp>

#include "geometry/quaternion.h"
#include "mesh/primitives.h"

namespace {

// Real orthonormal spherical harmonic Y_lm at the unit vector u.
double real_sh(int l, int m, const Eigen::Vector3d& u) {
  const double ct = std::clamp(u.z(), -1.0, 1.0), st = std::sqrt(std::max(0.0, 1 - ct * ct));
  const double phi = std::atan2(u.y(), u.x());
  const int am = std::abs(m);
  // Associated Legendre P_l^|m|(cos θ) by the standard recurrences (no Condon–Shortley sign).
  double pmm = 1;
  for (int i = 1; i <= am; ++i) pmm *= (2 * i - 1) * st;
  double p = pmm;
  if (l > am) {
    double p1 = ct * (2 * am + 1) * pmm, p0 = pmm;
    p = p1;
    for (int k = am + 2; k <= l; ++k) {
      p = ((2 * k - 1) * ct * p1 - (k + am - 1) * p0) / (k - am);
      p0 = p1;
      p1 = p;
    }
  }
  double ratio = 1;  // (l − |m|)! / (l + |m|)!
  for (int k = l - am + 1; k <= l + am; ++k) ratio /= k;
  const double n = std::sqrt((2 * l + 1) / (4 * M_PI) * ratio);
  if (m == 0) return n * p;
  return std::sqrt(2.0) * n * p * (m > 0 ? std::cos(am * phi) : std::sin(am * phi));
}

struct Coefficient {
  int l, m;
  double c;
};

std::vector<Coefficient> class_mean(const std::string& name) {
  if (name == "elongated") return {{2, 0, 0.5}};
  if (name == "flattened") return {{2, 0, -0.45}};
  if (name == "four-lobed") return {{4, 4, 0.6}};
  if (name == "sulcal") return {};             // all per shape
  if (name == "cortex") return {{2, 0, 0.3}};  // elongated, like a hemisphere
  if (name == "folded") {
    std::mt19937_64 gen(20261215);  // the class's own fixed coefficients
    std::normal_distribution<double> n(0, 0.06);
    std::vector<Coefficient> c;
    for (int l = 8; l <= 12; ++l)
      for (int m = -l; m <= l; ++m) c.push_back({l, m, n(gen)});
    return c;
  }
  throw std::invalid_argument("unknown class '" + name +
                              "' (elongated, flattened, four-lobed, folded, sulcal, cortex; "
                              "capsule, box, pear, banana, twisted)");
}

// The second generator's classes: a superellipsoid and Barr's deformations (each a bijection
// of space, so the surface stays embedded).
struct Superquadric {
  double a, b, c, n, taper = 0, bend = 0, twist = 0;
};

bool is_superquadric(const std::string& name) {
  return name == "capsule" || name == "box" || name == "pear" || name == "banana" ||
         name == "twisted";
}

Superquadric superquadric(const std::string& name, std::mt19937_64& gen) {
  Superquadric q{1, 1, 1, 2};
  if (name == "capsule") q = {0.55, 0.55, 1.4, 2.5};
  if (name == "box") q = {1, 1, 1, 6};
  if (name == "pear") q = {0.8, 0.8, 1.2, 2, 0.45};
  if (name == "banana") q = {0.45, 0.45, 1.4, 2, 0, 0.45};
  if (name == "twisted") q = {1, 0.45, 1.2, 4, 0, 0, 1.3};
  std::normal_distribution<double> n01;
  q.a *= std::exp(0.1 * n01(gen));
  q.b *= std::exp(0.1 * n01(gen));
  q.c *= std::exp(0.1 * n01(gen));
  q.n = std::max(2.0, q.n + 0.3 * n01(gen));
  q.taper *= std::exp(0.2 * n01(gen));
  q.bend *= std::exp(0.2 * n01(gen));
  q.twist *= std::exp(0.2 * n01(gen));
  return q;
}

// The point of the deformed superellipsoid in the direction u of the undeformed one.
Eigen::Vector3d superquadric_point(const Superquadric& q, const Eigen::Vector3d& u) {
  const double s = std::pow(std::abs(u.x() / q.a), q.n) + std::pow(std::abs(u.y() / q.b), q.n) +
                   std::pow(std::abs(u.z() / q.c), q.n);
  Eigen::Vector3d p = std::pow(s, -1 / q.n) * u;
  const double z = p.z(), t = 1 + q.taper * z / q.c, angle = q.twist * z;
  p.x() *= t;
  p.y() *= t;
  p.head<2>() = Eigen::Rotation2Dd(angle) * p.head<2>().eval();
  p.x() += q.bend * z * z;
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Generate a dataset of star-shaped genus-0 meshes", "bonnet-generate-family");
  std::string out, classes = "elongated,flattened,four-lobed,folded";
  int per_class = 10, level = 4;
  uint64_t seed = 0;
  app.add_option("-o,--output", out, "output directory")->required();
  app.add_option("--per-class", per_class, "shapes per class")->capture_default_str();
  app.add_option("--classes", classes, "comma-separated classes")->capture_default_str();
  app.add_option("--level", level, "icosphere level of the meshes (10·4^L + 2 vertices)")
      ->capture_default_str();
  app.add_option("--seed", seed, "random seed")->capture_default_str();
  double sulcal_amplitude = 0.15;
  app.add_option("--sulcal-amplitude", sulcal_amplitude,
                 "sulcal: std of the exponent of r over the sphere")
      ->capture_default_str();
  double cortex_depth = 0.05, cortex_width = 0.25;
  std::vector<int> cortex_degrees = {8, 16};
  app.add_option("--cortex-degrees", cortex_degrees,
                 "cortex: lowest and highest degree of the folds")
      ->expected(2)
      ->capture_default_str();
  app.add_option("--cortex-depth", cortex_depth, "cortex: depth of the sulci (in log r)")
      ->capture_default_str();
  app.add_option("--cortex-width", cortex_width,
                 "cortex: width of the sulci, in units of the fold field's std")
      ->capture_default_str();
  bool random_pose = false;
  app.add_flag("--random-pose", random_pose,
               "each shape under a uniform random rotation, a translation ~ N(0, 1) per axis "
               "and a scale log-uniform in [1/2, 2], as scans arrive");
  CLI11_PARSE(app, argc, argv);
  if (per_class < 1 || level < 1 || level > 7) {
    std::fprintf(stderr, "bonnet-generate-family: error: --per-class >= 1 and 1 <= --level <= 7\n");
    return 2;
  }
  try {
    std::filesystem::create_directories(out);
    const bonnet::Mesh base = bonnet::icosphere(level);
    const Eigen::MatrixXd U = bonnet::vertex_matrix(base);
    const Eigen::MatrixXi F = bonnet::face_matrix(base);
    std::stringstream ss(classes);
    int class_index = 0;
    for (std::string name; std::getline(ss, name, ','); ++class_index) {
      const bool barr = is_superquadric(name);
      const std::vector<Coefficient> mean = barr ? std::vector<Coefficient>{} : class_mean(name);
      for (int k = 0; k < per_class; ++k) {
        std::mt19937_64 gen(seed * 1000003 + static_cast<uint64_t>(class_index) * 1009 + k);
        std::vector<Coefficient> c = mean;
        const Superquadric quadric = barr ? superquadric(name, gen) : Superquadric{1, 1, 1, 2};
        for (int l = 2; l <= 4 && !barr; ++l) {
          std::normal_distribution<double> n(0, 0.12 / l);
          for (int m = -l; m <= l; ++m) c.push_back({l, m, n(gen)});
        }
        std::vector<Coefficient> folds;  // the cortex class's field n, std 1
        if (name == "sulcal" || name == "cortex") {
          // Σ over l = lo..hi of (2l + 1) = (hi + 1)² − lo² coefficients; the mean of Y² is 1/(4π).
          const bool sulcal = name == "sulcal";
          const int lo = sulcal ? 10 : cortex_degrees[0], hi = sulcal ? 24 : cortex_degrees[1];
          const double count = (hi + 1) * (hi + 1) - lo * lo;
          std::normal_distribution<double> n(
              0, (sulcal ? sulcal_amplitude : 1.0) * std::sqrt(4 * M_PI / count));
          for (int l = lo; l <= hi; ++l)
            for (int m = -l; m <= l; ++m) (sulcal ? c : folds).push_back({l, m, n(gen)});
        }
        // The pose from its own stream, so a shape is the same with and without it.
        std::mt19937_64 pose_gen(gen() ^ 0x9e3779b97f4a7c15ull);
        Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
        Eigen::Vector3d t = Eigen::Vector3d::Zero();
        double scale = 1;
        if (random_pose) {
          R = bonnet::random_rotation(pose_gen);
          for (int a = 0; a < 3; ++a)  // Box–Muller from the platform-independent uniforms
            t[a] = std::sqrt(-2 * std::log(1 - bonnet::uniform01(pose_gen))) *
                   std::cos(2 * M_PI * bonnet::uniform01(pose_gen));
          scale = std::exp(std::log(2.0) * (2 * bonnet::uniform01(pose_gen) - 1));
        }
        std::ostringstream path;
        char id[16];
        std::snprintf(id, sizeof(id), "%03d", k);
        path << out << "/" << name << "_" << id << ".off";
        const std::string tmp = path.str() + ".tmp";
        std::ofstream f(tmp);
        f << "OFF\n" << U.rows() << " " << F.rows() << " 0\n";
        f.precision(10);
        for (Eigen::Index v = 0; v < U.rows(); ++v) {
          const Eigen::Vector3d u = U.row(v).transpose();
          double s = 0;
          for (const auto& t : c) s += t.c * real_sh(t.l, t.m, u);
          if (!folds.empty()) {
            double n = 0;
            for (const auto& t : folds) n += t.c * real_sh(t.l, t.m, u);
            s += 0.03 * n - cortex_depth * std::exp(-(n / cortex_width) * (n / cortex_width));
          }
          const Eigen::Vector3d x = barr ? superquadric_point(quadric, u) : std::exp(s) * u;
          const Eigen::Vector3d p = scale * (R * x) + t;
          f << p.x() << " " << p.y() << " " << p.z() << "\n";
        }
        for (Eigen::Index i = 0; i < F.rows(); ++i)
          f << "3 " << F(i, 0) << " " << F(i, 1) << " " << F(i, 2) << "\n";
        f.close();
        if (!f) throw std::runtime_error(tmp + ": cannot write");
        std::filesystem::rename(tmp, path.str());
      }
    }
    std::fprintf(stderr, "bonnet-generate-family: %d classes x %d shapes in %s\n", class_index,
                 per_class, out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bonnet-generate-family: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
