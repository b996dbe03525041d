#include "mesh/topology.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>

#include "core/errors.h"

namespace bonnet {

TopologyInfo topology(const Mesh& mesh) {
  TopologyInfo t;
  t.vertices = static_cast<int>(mesh.n_vertices());
  t.edges = static_cast<int>(mesh.n_edges());
  t.faces = static_cast<int>(mesh.n_faces());
  t.euler = t.vertices - t.edges + t.faces;

  // Components by flood fill over vertices.
  std::vector<int> comp(mesh.n_vertices(), -1);
  for (auto v0 : mesh.vertices()) {
    if (comp[v0.idx()] >= 0) continue;
    std::queue<VertexHandle> q;
    q.push(v0);
    comp[v0.idx()] = t.components;
    while (!q.empty()) {
      auto v = q.front();
      q.pop();
      for (auto w : mesh.vv_range(v))
        if (comp[w.idx()] < 0) {
          comp[w.idx()] = t.components;
          q.push(w);
        }
    }
    ++t.components;
  }

  std::vector<char> seen(mesh.n_halfedges(), 0);
  for (auto h : mesh.halfedges()) {
    if (!mesh.is_boundary(h) || seen[h.idx()]) continue;
    ++t.boundary_loops;
    auto g = h;
    do {
      seen[g.idx()] = 1;
      g = mesh.next_halfedge_handle(g);
    } while (g != h);
  }
  t.genus = (2 * t.components - t.euler - t.boundary_loops) / 2;
  return t;
}

std::vector<int> boundary_loop(const Mesh& mesh) {
  std::vector<int> loop;
  for (auto h0 : mesh.halfedges()) {
    if (!mesh.is_boundary(h0)) continue;
    // Boundary halfedges run against the faces; walk them and reverse.
    auto h = h0;
    do {
      loop.push_back(mesh.from_vertex_handle(h).idx());
      h = mesh.next_halfedge_handle(h);
    } while (h != h0);
    std::reverse(loop.begin(), loop.end());
    break;
  }
  return loop;
}

std::string describe_topology(const TopologyInfo& t) {
  std::string s = "genus " + std::to_string(t.genus) + ", " + std::to_string(t.boundary_loops) +
                  " boundary loop" + (t.boundary_loops == 1 ? "" : "s");
  if (t.components != 1) s += ", " + std::to_string(t.components) + " components";
  return s;
}

Mesh build_mesh(const PolygonSoup& soup, const std::string& path, const MeshChecks& checks,
                MeshFields* fields) {
  auto fail = [&](const std::string& what) -> void {
    throw InvalidInputError(file_message(path, what));
  };
  auto fail_topology = [&](const std::string& what) -> void {
    throw TopologyError(file_message(path, what));
  };
  if (soup.points.empty() || soup.triangles.empty()) fail("mesh is empty");

  for (size_t i = 0; i < soup.points.size(); ++i)
    if (!soup.points[i].allFinite())
      fail("vertex " + std::to_string(i) + " has NaN/Inf coordinates");

  // Edge use count and orientation, before OpenMesh sees the faces (it would drop bad ones).
  std::map<std::pair<int, int>, int> directed;
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    const auto& t = soup.triangles[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      fail("face " + std::to_string(f) + " repeats a vertex");
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (++directed[{a, b}] > 1) {
        const bool three = directed.count({b, a}) && directed[{b, a}] > 0;
        fail_topology(
            std::string(three ? "non-manifold edge" : "inconsistently oriented faces at edge") +
            " (" + std::to_string(a) + ", " + std::to_string(b) + ")");
      }
    }
  }

  // Drop unreferenced vertices, keeping order.
  std::vector<int> remap(soup.points.size(), -1);
  for (const auto& t : soup.triangles)
    for (int i : t) remap[i] = 0;
  int n = 0;
  for (auto& r : remap)
    if (r == 0) r = n++;

  Mesh mesh;
  std::vector<VertexHandle> vh(n);
  for (size_t i = 0; i < soup.points.size(); ++i)
    if (remap[i] >= 0) vh[remap[i]] = mesh.add_vertex(to_openmesh(soup.points[i]));
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    const auto& t = soup.triangles[f];
    // With every edge used at most once per direction, add_face can only fail at a vertex
    // whose faces form several fans (a "bow-tie" vertex).
    const auto fh = mesh.add_face(vh[remap[t[0]]], vh[remap[t[1]]], vh[remap[t[2]]]);
    if (!fh.is_valid())
      fail_topology("non-manifold vertex at face " + std::to_string(f) + " (" +
                    std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
                    std::to_string(t[2]) + ")");
  }
  // A vertex may still join two fans if faces arrive in a favourable order.
  for (auto v : mesh.vertices()) {
    int boundary_out = 0;
    for (auto h : mesh.voh_range(v))
      if (mesh.is_boundary(h)) ++boundary_out;
    if (boundary_out > 1) fail_topology("non-manifold vertex " + std::to_string(v.idx()));
  }

  if (checks.reject_degenerate) {
    const double diag = bounding_box_diagonal(mesh);
    for (auto f : mesh.faces()) {
      auto it = mesh.fv_begin(f);
      const auto a = to_eigen(mesh.point(*it++));
      const auto b = to_eigen(mesh.point(*it++));
      const auto c = to_eigen(mesh.point(*it));
      const double area = 0.5 * (b - a).cross(c - a).norm();
      if (!(area > checks.degenerate_area * diag * diag))
        fail("face " + std::to_string(f.idx()) + " has zero area (degenerate triangle)");
    }
  }
  if (checks.single_component) {
    const TopologyInfo t = topology(mesh);
    if (t.components != 1)
      fail_topology("mesh has " + std::to_string(t.components) +
                    " connected components (expected one)");
  }

  if (fields) {
    *fields = MeshFields{};
    for (const auto& f : soup.fields.vertex) {
      if (f.values.size() != soup.points.size()) continue;
      std::vector<double> vals(n);
      for (size_t i = 0; i < soup.points.size(); ++i)
        if (remap[i] >= 0) vals[remap[i]] = f.values[i];
      fields->vertex.push_back({f.name, std::move(vals)});
    }
    for (const auto& f : soup.fields.face)
      if (f.values.size() == soup.triangles.size()) fields->face.push_back(f);
  }
  return mesh;
}

Mesh read_mesh(const std::string& path, MeshFields* fields, const MeshChecks& checks) {
  return build_mesh(read_polygon_soup(path), path, checks, fields);
}

}  // namespace bonnet
