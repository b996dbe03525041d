#pragma once
// Shared test helpers: real meshes from Debian's libcgal-demo and scratch directories.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <map>

#include "geometry/quaternion.h"
#include "mesh/mesh.h"
#include "mesh/topology.h"
#include "param/parameterize.h"
#include "remesh/remesh.h"

namespace bonnet::test {

/// Path of a CGAL demo mesh, e.g. mesh_path("cow") -> .../data/meshes/cow.off
inline std::string mesh_path(const std::string& name) {
  return std::string(BONNET_MESH_DIR) + "/" + name + ".off";
}

/// The default parameterization of `surface`, aligned with the default options: #V x 3 (on
/// the unit sphere or, z = 0, in the unit disk). `name` labels error messages.
inline Eigen::MatrixXd aligned_parameterization(const Mesh& surface, const std::string& name) {
  const Parameterization p = parameterize(surface, {}, name);
  return align_parameterization(mesh_from_matrices(p.uv, face_matrix(surface)), surface, p.domain,
                                {})
      .uv;
}

/// A CGAL mesh remeshed to `vertices` (default options otherwise), computed once per run.
inline const Mesh& remeshed(const std::string& name, int vertices = 5000) {
  static std::map<std::pair<std::string, int>, Mesh> cache;
  auto it = cache.find({name, vertices});
  if (it != cache.end()) return it->second;
  RemeshOptions opt;
  opt.target_vertices = vertices;
  return cache[{name, vertices}] = remesh(read_mesh(mesh_path(name)), opt);
}

/// A fresh empty directory under the system temp dir, unique per process and name; removed
/// when the test program exits (BONNET_KEEP_TEST_DIRS=1 keeps them for a look).
inline std::string scratch_dir(const std::string& name) {
  struct Made {
    std::vector<std::filesystem::path> dirs;
    ~Made() {
      if (std::getenv("BONNET_KEEP_TEST_DIRS")) return;
      std::error_code ignored;
      for (const auto& d : dirs) std::filesystem::remove_all(d, ignored);
    }
  };
  static Made made;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("bonnet-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  made.dirs.push_back(dir);
  return dir.string();
}

/// Applies x -> s·R·x + t to every vertex.
inline Mesh transformed(Mesh mesh, const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double s) {
  for (auto v : mesh.vertices())
    mesh.set_point(v, to_openmesh(s * R * to_eigen(mesh.point(v)) + t));
  return mesh;
}

/// A random rotation from a seeded generator.
inline Eigen::Matrix3d random_rotation(unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(gen), n(gen), n(gen), n(gen));
  return q.normalized().toRotationMatrix();
}

/// A quaternion with standard normal components.
inline Quaternion random_quaternion(std::mt19937& gen) {
  std::normal_distribution<double> n;
  return {n(gen), n(gen), n(gen), n(gen)};
}

}  // namespace bonnet::test
