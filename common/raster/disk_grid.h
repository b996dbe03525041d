#pragma once
// The fixed disk domain of the representation (docs/design.md#grids): an n x n grid on the square
// [−1, 1]², carried onto the unit disk by the Schwarz–Christoffel conformal map of the square
// onto the disk. The map is computed numerically, once per process, as the discrete conformal
// map (boundary-first flattening to a circle, common/param) of the triangulated grid itself,
// normalized by the square's symmetry: centre -> 0, corner (1, 1) -> e^{iπ/4}.
// Grid point (i, j) is x = −1 + 2j/(n−1), y = −1 + 2i/(n−1): row i along y, column j along x.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "geometry/triangle_tree.h"
#include "mesh/mesh.h"

namespace bonnet {

class DiskGrid {
 public:
  static const DiskGrid& get(int n);
  explicit DiskGrid(int n);

  int size() const { return n_; }
  /// Disk positions of the grid points, (n·n) x 3 (z = 0), row-major (i, j).
  const Eigen::MatrixXd& disk_points() const { return disk_; }
  /// Square coordinates (x, y) of a point of the closed unit disk (inverse map).
  Eigen::Vector2d square_coordinates(const Eigen::Vector2d& z) const;

 private:
  int n_;
  Eigen::MatrixXd square_, disk_;
  Eigen::MatrixXi faces_;
  std::unique_ptr<TriangleTree> tree_;
  // Point location: the triangles whose bounding box meets each of bins_n_² square bins over
  // [−1, 1]² (CSR: bin b's triangles are bin_faces_[bin_start_[b] .. bin_start_[b + 1])); the
  // tree answers only for points no triangle contains (on the rim between its chords).
  int bins_n_ = 0;
  std::vector<int> bin_start_, bin_faces_;
  int bin_of(double x, double y) const;
};

}  // namespace bonnet
