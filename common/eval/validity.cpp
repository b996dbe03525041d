#include "eval/validity.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <boost/iterator/function_output_iterator.hpp>

#include "geometry/curvature.h"
#include "mesh/topology.h"

namespace bonnet {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

int64_t count_self_intersections(const Mesh& mesh) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(mesh.n_vertices());
  for (auto vh : mesh.vertices()) {
    const auto& p = mesh.point(vh);
    v.push_back(sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2])));
  }
  for (auto f : mesh.faces()) {
    std::vector<SurfaceMesh::Vertex_index> c;
    for (auto vh : mesh.fv_range(f)) c.push_back(v[static_cast<size_t>(vh.idx())]);
    sm.add_face(c);
  }
  int64_t n = 0;
  CGAL::Polygon_mesh_processing::self_intersections(
      faces(sm), sm, boost::make_function_output_iterator([&n](const auto&) { ++n; }));
  return n;
}
}  // namespace

MeshValidity check_validity(const Mesh& mesh, int expected_boundary_loops) {
  MeshValidity r;
  r.finite = vertex_matrix(mesh).allFinite();
  const TopologyInfo t = topology(mesh);
  r.components = t.components;
  r.genus = t.genus;
  r.boundary_loops = t.boundary_loops;
  auto fail = [&r](const std::string& why) {
    if (r.reason.empty()) r.reason = why;
  };
  if (!r.finite) {
    fail("non-finite coordinates");
    return r;  // nothing geometric is meaningful
  }
  const double diag = bounding_box_diagonal(mesh);
  r.degenerate_faces = (face_areas(mesh).array() < 1e-14 * diag * diag).count();
  if (t.boundary_loops == 0 && diag > 0) r.volume = signed_volume(mesh) / (diag * diag * diag);
  r.self_intersections = count_self_intersections(mesh);

  if (t.components != 1) fail(std::to_string(t.components) + " components");
  if (t.genus != 0) fail("genus " + std::to_string(t.genus));
  if (expected_boundary_loops >= 0 ? t.boundary_loops != expected_boundary_loops
                                   : t.boundary_loops > 1)
    fail(std::to_string(t.boundary_loops) + " boundary loops");
  if (t.boundary_loops == 0 && !(r.volume > 0)) fail("non-positive volume (inside out?)");
  if (r.degenerate_faces > 0) fail(std::to_string(r.degenerate_faces) + " degenerate faces");
  if (r.self_intersections > 0)
    fail(std::to_string(r.self_intersections) + " self-intersecting face pairs");
  r.valid = r.reason.empty();
  return r;
}

nlohmann::json to_json(const MeshValidity& v) {
  return {{"valid", v.valid},
          {"reason", v.reason},
          {"finite", v.finite},
          {"components", v.components},
          {"genus", v.genus},
          {"boundary_loops", v.boundary_loops},
          {"volume", v.volume},
          {"degenerate_faces", v.degenerate_faces},
          {"self_intersections", v.self_intersections}};
}

}  // namespace bonnet
