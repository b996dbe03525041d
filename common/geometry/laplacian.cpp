#include "geometry/laplacian.h"

#include <cmath>
#include <vector>

namespace bonnet {

Eigen::VectorXd opposite_angles(const Mesh& mesh) {
  Eigen::VectorXd angle = Eigen::VectorXd::Zero(mesh.n_halfedges());
  for (auto h : mesh.halfedges()) {
    if (mesh.is_boundary(h)) continue;
    const auto n = mesh.next_halfedge_handle(h);
    const Eigen::Vector3d o = to_eigen(mesh.point(mesh.to_vertex_handle(n)));
    const Eigen::Vector3d a = to_eigen(mesh.point(mesh.from_vertex_handle(h))) - o;
    const Eigen::Vector3d b = to_eigen(mesh.point(mesh.to_vertex_handle(h))) - o;
    angle[h.idx()] = std::atan2(a.cross(b).norm(), a.dot(b));
  }
  return angle;
}

Eigen::VectorXd cotan_weights(const Mesh& mesh) {
  const Eigen::VectorXd angle = opposite_angles(mesh);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(mesh.n_edges());
  for (auto e : mesh.edges())
    for (int s = 0; s < 2; ++s) {
      const auto h = mesh.halfedge_handle(e, s);
      if (!mesh.is_boundary(h)) w[e.idx()] += 0.5 / std::tan(angle[h.idx()]);
    }
  return w;
}

namespace {

// The Laplacian (L x)_i = Σ_j w_ij (x_i − x_j) of n vertices from weighted pairs (i, j, w_ij);
// a pair listed twice adds up (an edge's two halves, or two edges between the same vertices).
struct WeightedPair {
  int i, j;
  double w;
};

Eigen::SparseMatrix<double> laplacian_of(size_t n, const std::vector<WeightedPair>& pairs) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(4 * pairs.size());
  for (const WeightedPair& p : pairs) {
    t.emplace_back(p.i, p.j, -p.w);
    t.emplace_back(p.j, p.i, -p.w);
    t.emplace_back(p.i, p.i, p.w);
    t.emplace_back(p.j, p.j, p.w);
  }
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

}  // namespace

Eigen::SparseMatrix<double> cotan_laplacian(const Mesh& mesh) {
  const Eigen::VectorXd w = cotan_weights(mesh);
  std::vector<WeightedPair> pairs;
  pairs.reserve(mesh.n_edges());
  for (auto e : mesh.edges())
    pairs.push_back({mesh.from_vertex_handle(mesh.halfedge_handle(e, 0)).idx(),
                     mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)).idx(), w[e.idx()]});
  return laplacian_of(mesh.n_vertices(), pairs);
}

namespace {

// An intrinsic triangulation: three halfedge slots per face (slot 3f + k runs from origin[3f
// + k] to origin[3f + (k + 1) % 3]), each with the length of its edge and its twin's slot (−1 on
// the boundary). Slots, not handles, so that two faces may share two edges after flips, which
// intrinsic Delaunay triangulations need and OpenMesh's connectivity refuses.
struct Intrinsic {
  std::vector<int> origin, twin;
  std::vector<double> length;
  static int next(int h) { return h - h % 3 + (h + 1) % 3; }
  static int prev(int h) { return h - h % 3 + (h + 2) % 3; }
};

Intrinsic intrinsic_of(const Mesh& mesh) {
  Intrinsic t;
  const size_t n = 3 * mesh.n_faces();
  t.origin.assign(n, -1);
  t.twin.assign(n, -1);
  t.length.assign(n, 0);
  std::vector<int> slot(mesh.n_halfedges(), -1);
  for (auto f : mesh.faces()) {
    int k = 0;
    for (auto h : mesh.fh_range(f)) {
      const int s = 3 * f.idx() + k++;
      slot[h.idx()] = s;
      t.origin[s] = mesh.from_vertex_handle(h).idx();
      t.length[s] = mesh.calc_edge_length(h);
    }
  }
  for (auto h : mesh.halfedges())
    if (slot[h.idx()] >= 0) t.twin[slot[h.idx()]] = slot[mesh.opposite_halfedge_handle(h).idx()];
  return t;
}

// ½ cot of the angle opposite slot h in its triangle, from the three lengths.
double half_cot_opposite(const Intrinsic& t, int h) {
  const double a = t.length[h], b = t.length[Intrinsic::next(h)], c = t.length[Intrinsic::prev(h)];
  const double s = 0.5 * (a + b + c);
  const double area = std::sqrt(std::max(s * (s - a) * (s - b) * (s - c), 0.0));
  return (b * b + c * c - a * a) / (8 * area);
}

// Replaces the interior edge of slot h (a→b, face a b c) and its twin (b→a, face b a d) by
// the other diagonal c–d of the quad they bound, its length from the quad laid out flat.
void flip(Intrinsic& t, int h) {
  const int h1 = Intrinsic::next(h), h2 = Intrinsic::prev(h);
  const int g = t.twin[h], g1 = Intrinsic::next(g), g2 = Intrinsic::prev(g);
  const double lab = t.length[h];
  // a = (0, 0), b = (lab, 0), c above, d below.
  auto apex = [lab](double la, double lb, double side) {
    const double x = (la * la - lb * lb + lab * lab) / (2 * lab);
    return Eigen::Vector2d(x, side * std::sqrt(std::max(la * la - x * x, 0.0)));
  };
  const Eigen::Vector2d c = apex(t.length[h2], t.length[h1], 1.0);
  const Eigen::Vector2d d = apex(t.length[g1], t.length[g2], -1.0);
  const int vc = t.origin[h2], vd = t.origin[g2];
  struct Half {
    int origin, twin;
    double length;
  };
  const Half H1{t.origin[h1], t.twin[h1], t.length[h1]}, H2{t.origin[h2], t.twin[h2], t.length[h2]};
  const Half G1{t.origin[g1], t.twin[g1], t.length[g1]}, G2{t.origin[g2], t.twin[g2], t.length[g2]};
  const double lcd = (c - d).norm();
  // Face of h becomes d→c, c→a, a→d; face of g becomes c→d, d→b, b→c.
  auto put = [&t](int s, const Half& x) {
    t.origin[s] = x.origin;
    t.twin[s] = x.twin;
    t.length[s] = x.length;
    if (x.twin >= 0) t.twin[x.twin] = s;
  };
  put(h, {vd, g, lcd});
  put(h1, H2);
  put(h2, G1);
  put(g, {vc, h, lcd});
  put(g1, G2);
  put(g2, H1);
}

// Whether the quad around slot h is two distinct faces whose outer edges are four other edges
// (not so around a vertex of degree 2, where the flip would make a loop).
bool flippable(const Intrinsic& t, int h) {
  const int g = t.twin[h];
  if (g < 0 || h / 3 == g / 3) return false;
  for (int s : {Intrinsic::next(h), Intrinsic::prev(h), Intrinsic::next(g), Intrinsic::prev(g)}) {
    const int w = t.twin[s];
    if (w >= 0 && (w / 3 == h / 3 || w / 3 == g / 3)) return false;
  }
  return t.origin[Intrinsic::prev(h)] != t.origin[Intrinsic::prev(g)];
}

}  // namespace

Eigen::SparseMatrix<double> intrinsic_delaunay_laplacian(const Mesh& mesh, int* flips) {
  Intrinsic t = intrinsic_of(mesh);
  const int n = static_cast<int>(t.origin.size());
  // Flip every interior edge whose opposite angles sum past π until none is left (this ends:
  // Bobenko & Springborn 2007, Indermitte et al. 2001).
  std::vector<int> queue;
  std::vector<char> queued(n, 0);
  for (int h = 0; h < n; ++h)
    if (t.twin[h] > h) queue.push_back(h), queued[h] = 1;
  int count = 0;
  while (!queue.empty()) {
    int h = queue.back();
    queue.pop_back();
    queued[h] = 0;
    const int g = t.twin[h];
    if (g < 0) continue;
    if (half_cot_opposite(t, h) + half_cot_opposite(t, g) >= -1e-12) continue;
    if (!flippable(t, h)) continue;
    flip(t, h);
    ++count;
    // The four outer edges of the quad may have stopped being Delaunay.
    for (int s : {Intrinsic::next(h), Intrinsic::prev(h), Intrinsic::next(g), Intrinsic::prev(g)}) {
      const int e = t.twin[s] >= 0 ? std::min(s, t.twin[s]) : s;
      if (t.twin[e] >= 0 && !queued[e]) queue.push_back(e), queued[e] = 1;
    }
  }
  if (flips) *flips = count;
  // Each slot carries its half of its edge's weight.
  std::vector<WeightedPair> pairs;
  pairs.reserve(static_cast<size_t>(n));
  for (int h = 0; h < n; ++h)
    pairs.push_back({t.origin[h], t.origin[Intrinsic::next(h)], half_cot_opposite(t, h)});
  return laplacian_of(mesh.n_vertices(), pairs);
}

}  // namespace bonnet
