#pragma once
// The fixed spherical domain of the representation (docs/design.md#grids): a level-L icosphere
// whose faces carry P x P tangent-plane patches.
//
// Numbering: the 20 icosahedron faces are 0..19; the 4 children of level-(k−1) face q are
// 4q..4q+3 at level k (corner children for corners 0, 1, 2, then the middle one), so merging
// the 4 children in the network is a plain reshape.
//
// Patch of face q: the plane tangent to the sphere at the normalized barycentre c_q, frame
// t1 = direction from c_q toward the face's first corner (projected into the plane, unit),
// t2 = c_q × t1 (so (t1, t2, c_q) is right-handed, counter-clockwise seen from outside).
// Points map into the plane by gnomonic projection x = p/(p·c) − c; the grid is P x P points
// at (u_j, v_i) = (−l + 2l·j/(P−1), −l + 2l·i/(P−1)), row i along t2, column j along t1,
// with l the smallest half-width such that every face's projected triangle lies in its patch.
// A grid point goes back to the sphere by normalizing c + u·t1 + v·t2.
#include <vector>

#include <Eigen/Core>

namespace bonnet {

class IcosphereGrid {
 public:
  /// The cached grid for (level, patch); built once per process.
  static const IcosphereGrid& get(int level, int patch);

  IcosphereGrid(int level, int patch);

  int level() const { return level_; }
  int patch() const { return patch_; }
  int n_faces() const { return static_cast<int>(faces_[level_].rows()); }
  double half_width() const { return half_width_; }

  /// Unit vertices and faces of the level-k icosphere, k = 0..level.
  const Eigen::MatrixXd& vertices() const { return vertices_; }
  const Eigen::MatrixXi& faces(int k) const { return faces_[k]; }

  const Eigen::Vector3d& center(int f) const { return center_[f]; }
  const Eigen::Vector3d& t1(int f) const { return t1_[f]; }
  const Eigen::Vector3d& t2(int f) const { return t2_[f]; }

  /// All grid points on the unit sphere, (F·P·P) x 3, ordered face, row i, column j.
  const Eigen::MatrixXd& grid_points() const { return grid_points_; }

  /// The level-L face containing unit vector p (hierarchical descent).
  int locate(const Eigen::Vector3d& p) const;

  /// Gnomonic patch coordinates (u, v) of p in face f's tangent plane.
  Eigen::Vector2d patch_coordinates(int f, const Eigen::Vector3d& p) const;

 private:
  int level_, patch_;
  double half_width_ = 0;
  Eigen::MatrixXd vertices_;
  std::vector<Eigen::MatrixXi> faces_;
  std::vector<Eigen::Vector3d> center_, t1_, t2_;
  Eigen::MatrixXd grid_points_;
};

}  // namespace bonnet
