#pragma once
// Building a validated half-edge mesh from a polygon soup, and topology figures.
#include <string>
#include <vector>

#include "mesh/io.h"
#include "mesh/mesh.h"

namespace bonnet {

/// Euler characteristic, genus and boundary loops of a connected oriented surface.
struct TopologyInfo {
  int vertices = 0;
  int edges = 0;
  int faces = 0;
  int components = 0;
  int boundary_loops = 0;
  int euler = 0;  ///< V - E + F
  int genus = 0;  ///< (2 - euler - boundary_loops) / 2 for one component
};

TopologyInfo topology(const Mesh& mesh);

/// What build_mesh() checks beyond manifoldness.
struct MeshChecks {
  bool single_component = true;    ///< several connected components -> TopologyError
  bool reject_degenerate = true;   ///< faces with (relative) zero area -> InvalidInputError
  double degenerate_area = 1e-14;  ///< relative to bounding-box diagonal squared
};

/// Builds a mesh from a soup, rejecting with a one-line message naming `path`:
/// NaN/Inf coordinates, repeated corner indices, edges shared by more than two faces,
/// inconsistent orientation, non-manifold vertices, zero-area faces, several components.
/// Unreferenced vertices are dropped (vertex order is otherwise preserved).
/// Scalar fields of the soup are carried into `fields` (re-indexed) when given.
Mesh build_mesh(const PolygonSoup& soup, const std::string& path, const MeshChecks& checks = {},
                MeshFields* fields = nullptr);

/// read_polygon_soup() + build_mesh().
Mesh read_mesh(const std::string& path, MeshFields* fields = nullptr,
               const MeshChecks& checks = {});

/// Vertices of the (first) boundary loop in the order the faces traverse it (counter-clockwise
/// seen from the side the normals point to). Empty for a closed mesh.
std::vector<int> boundary_loop(const Mesh& mesh);

/// "genus 0, 1 boundary loop" for messages.
std::string describe_topology(const TopologyInfo& t);

}  // namespace bonnet
