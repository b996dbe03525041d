#include "mesh/primitives.h"

#include <array>
#include <cmath>
#include <map>
#include <vector>

namespace bonnet {

IcosphereHierarchy icosphere_hierarchy(int level) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> P = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : P) p.normalize();
  IcosphereHierarchy h;
  auto store = [&h](const std::vector<std::array<int, 3>>& faces) {
    Eigen::MatrixXi M(faces.size(), 3);
    for (size_t i = 0; i < faces.size(); ++i) M.row(i) << faces[i][0], faces[i][1], faces[i][2];
    h.faces.push_back(M);
  };
  store(F);
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    P.push_back((P[a] + P[b]).normalized());
    return mid[key] = static_cast<int>(P.size()) - 1;
  };
  for (int l = 0; l < level; ++l) {
    std::vector<std::array<int, 3>> next;
    next.reserve(4 * F.size());
    for (const auto& f : F) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    F = std::move(next);
    store(F);
  }
  h.vertices.resize(P.size(), 3);
  for (size_t i = 0; i < P.size(); ++i) h.vertices.row(i) = P[i].transpose();
  return h;
}

Mesh icosphere(int level, double radius) {
  const IcosphereHierarchy h = icosphere_hierarchy(level);
  return mesh_from_matrices(radius * h.vertices, h.faces.back());
}

Mesh disk(int rings) {
  Mesh mesh;
  std::vector<std::vector<VertexHandle>> ring(rings + 1);
  ring[0].push_back(mesh.add_vertex({0, 0, 0}));
  for (int k = 1; k <= rings; ++k)
    for (int j = 0; j < 6 * k; ++j) {
      const double r = static_cast<double>(k) / rings, a = 2 * M_PI * j / (6 * k);
      ring[k].push_back(mesh.add_vertex({r * std::cos(a), r * std::sin(a), 0}));
    }
  for (int k = 1; k <= rings; ++k) {
    // Merge ring k−1 (inner) and ring k (outer) by angle.
    const auto& in = ring[k - 1];
    const auto& out = ring[k];
    const int ni = static_cast<int>(in.size()), no = static_cast<int>(out.size());
    if (k == 1) {
      for (int o = 0; o < no; ++o) mesh.add_face(in[0], out[o], out[(o + 1) % no]);
      continue;
    }
    int i = 0, o = 0;
    while (i < ni || o < no) {
      // Advance on the ring whose next vertex comes first by angle.
      const double ai = static_cast<double>(i + 1) / ni, ao = static_cast<double>(o + 1) / no;
      if (o < no && (i >= ni || ao <= ai)) {
        mesh.add_face(in[i % ni], out[o], out[(o + 1) % no]);
        ++o;
      } else {
        mesh.add_face(in[i % ni], out[o % no], in[(i + 1) % ni]);
        ++i;
      }
    }
  }
  return mesh;
}

Mesh torus(int n_major, int n_minor, double R, double r) {
  Mesh mesh;
  std::vector<VertexHandle> vh;
  for (int i = 0; i < n_major; ++i)
    for (int j = 0; j < n_minor; ++j) {
      const double u = 2 * M_PI * i / n_major, v = 2 * M_PI * j / n_minor;
      vh.push_back(mesh.add_vertex({(R + r * std::cos(v)) * std::cos(u),
                                    (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)}));
    }
  auto id = [&](int i, int j) { return vh[(i % n_major) * n_minor + (j % n_minor)]; };
  for (int i = 0; i < n_major; ++i)
    for (int j = 0; j < n_minor; ++j) {
      mesh.add_face(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      mesh.add_face(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return mesh;
}

}  // namespace bonnet
