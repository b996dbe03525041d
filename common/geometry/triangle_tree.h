#pragma once
// Axis-aligned bounding-box tree over triangles for exact closest-point queries. Used to
// project remeshed vertices back onto the input surface and for Hausdorff distances.
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bonnet {

/// Closest point on a triangle (Ericson, Real-Time Collision Detection §5.1.5).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Closest point on segment [a, b].
Eigen::Vector3d closest_point_on_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                         const Eigen::Vector3d& b);

class TriangleTree {
 public:
  struct Hit {
    Eigen::Vector3d point;
    int face = -1;
    double squared_distance = 0;
  };

  /// V: #V x 3 positions; F: #F x 3 indices. The tree copies what it needs.
  TriangleTree(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);
  explicit TriangleTree(const Mesh& mesh);

  /// Exact closest point on the triangle set.
  Hit closest(const Eigen::Vector3d& p) const;

  int n_triangles() const { return static_cast<int>(tri_.size()); }

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int left = -1, right = -1;  // children, or -1 for a leaf
    int begin = 0, end = 0;     // leaf range in order_
  };
  struct Tri {
    Eigen::Vector3d a, b, c;
  };
  int build(int begin, int end);
  void query(int node, const Eigen::Vector3d& p, Hit& best) const;

  std::vector<Tri> tri_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace bonnet
