#pragma once
// Generated shapes for tests and examples.
#include <vector>

#include "mesh/mesh.h"

namespace bonnet {

/// Unit vertices and the faces of every level 0..level of the subdivided icosahedron. The
/// 4 children of level-(k−1) face q are faces 4q..4q+3 of level k (corners 0, 1, 2, middle).
struct IcosphereHierarchy {
  Eigen::MatrixXd vertices;            ///< all vertices, unit length; level k uses a prefix
  std::vector<Eigen::MatrixXi> faces;  ///< faces[k]: 20·4^k x 3, outward orientation
};
IcosphereHierarchy icosphere_hierarchy(int level);

/// Icosahedron subdivided `level` times 1-to-4, vertices projected to the sphere of `radius`.
/// 10·4^level + 2 vertices, 20·4^level faces, outward orientation. (The hierarchical face
/// numbering of the representation grid lives in raster/, not here.)
Mesh icosphere(int level, double radius = 1.0);

/// Flat unit disk in the plane z = 0: `rings` concentric rings, ring k with 6k vertices,
/// 3·rings·(rings+1) + 1 vertices in all, counter-clockwise seen from +z.
Mesh disk(int rings);

/// Torus with `n_major` x `n_minor` quads split into triangles (genus 1).
Mesh torus(int n_major, int n_minor, double major_radius = 1.0, double minor_radius = 0.3);

}  // namespace bonnet
