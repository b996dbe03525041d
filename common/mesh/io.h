#pragma once
// Mesh files. Readers for OFF, OBJ, PLY (ascii and binary) and STL are our own rather than
// OpenMesh's: OpenMesh's readers silently drop faces that would make the mesh non-manifold
// and accept truncated files, and we must reject both with a message naming the file.
// OpenMesh is the half-edge structure the soup is built into (topology.h).
//
// Output is always binary little-endian PLY (MeshLab and Blender open it): x, y, z as
// double, then any named per-vertex / per-face scalar fields as double.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bonnet {

/// A named scalar per vertex or per face (e.g. "h", "density", "quality").
struct ScalarField {
  std::string name;
  std::vector<double> values;
  /// The values as an Eigen vector.
  Eigen::VectorXd vector() const {
    return Eigen::Map<const Eigen::VectorXd>(values.data(),
                                             static_cast<Eigen::Index>(values.size()));
  }
};

/// Named scalar fields that travel with a mesh in a PLY file.
struct MeshFields {
  std::vector<ScalarField> vertex;
  std::vector<ScalarField> face;

  /// The field of that name, or nullptr.
  const ScalarField* find_vertex(const std::string& name) const;
  const ScalarField* find_face(const std::string& name) const;
  /// Adds or replaces a field.
  void set_vertex(const std::string& name, std::vector<double> values);
  void set_face(const std::string& name, std::vector<double> values);
  void set_face(const std::string& name, const Eigen::VectorXd& values) {
    set_face(name, std::vector<double>(values.data(), values.data() + values.size()));
  }
};

/// Triangles exactly as the file has them (polygons fan-triangulated), before any checks.
struct PolygonSoup {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> triangles;
  MeshFields fields;  ///< only PLY carries fields; face fields follow fan triangulation
};

/// What a mesh file may claim, checked before anything is allocated, so that a corrupt or
/// hostile header is refused with a message rather than by the out-of-memory killer: at most
/// kMaxMeshElements vertices and as many faces (four times a 50-million-vertex scan), no more
/// elements than the file's bytes can hold (a binary element takes its record size, an ASCII
/// number at least two bytes), and at most kMaxInflatedBytes from a compressed stream.
constexpr size_t kMaxMeshElements = size_t{1} << 28;
constexpr size_t kMaxInflatedBytes = size_t{1} << 31;

/// Reads OFF/OBJ/PLY/STL by extension. Throws InvalidInputError naming the file (missing or
/// unreadable, empty, truncated, unparsable, bad index, over the bounds above). Checks no geometry
/// or topology: read_mesh() in mesh/topology.h builds the mesh from the soup and checks it.
PolygonSoup read_polygon_soup(const std::string& path);

/// Writes a binary PLY directly at `path` (use StagedOutputs for the write-then-rename rule).
/// Field sizes must match the vertex / face counts.
void write_ply(const std::string& path, const Mesh& mesh, const MeshFields& fields = {});

}  // namespace bonnet
