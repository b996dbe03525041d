#pragma once
// The validity check of a rebuilt surface, one that can fail (docs/stages/evaluate.md#validity).
// cvt's mesh is a hull and the flow keeps its connectivity, so the topology alone always
// passes; what the flow does not guarantee is an embedding: no two faces may cross, and a closed
// surface must enclose a positive volume with its normals outward.
// Built as its own library (CGAL's self-intersection test), linked only where it is used.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "mesh/mesh.h"

namespace bonnet {

struct MeshValidity {
  bool finite = true;              ///< every coordinate finite
  int components = 0;              ///< connected components
  int genus = 0;                   ///< of the first component
  int boundary_loops = 0;          ///< 0: closed (sphere domain), 1: disk
  double volume = 0;               ///< signed enclosed volume / diag³ (closed meshes; else 0)
  int64_t degenerate_faces = 0;    ///< faces of area below 1e-14 diag²
  int64_t self_intersections = 0;  ///< pairs of faces that cross (neighbours only where they
                                   ///< overlap beyond their shared vertex or edge)
  bool valid = false;
  std::string reason;  ///< the first check that failed, "" when valid
};

/// Checks `mesh` against the product's domains: finite, one component of genus 0 with no
/// boundary or one loop (`expected_boundary_loops` ≥ 0 demands that count), a positive volume
/// when closed, no degenerate face and no self-intersection.
MeshValidity check_validity(const Mesh& mesh, int expected_boundary_loops = -1);

nlohmann::json to_json(const MeshValidity& v);

}  // namespace bonnet
