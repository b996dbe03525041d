#include "remesh/remesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <Eigen/Dense>

#include "core/errors.h"
#include "geometry/curvature.h"
#include "geometry/quality.h"
#include "geometry/triangle_tree.h"
#include "mesh/topology.h"

namespace bonnet {

namespace {

using Vec3 = Eigen::Vector3d;

// F ≈ 2N triangles of area √3/4·L² cover the surface.
double length_guess(const Mesh& input, const RemeshOptions& opt) {
  return std::sqrt(4.0 * face_areas(input).sum() / (std::sqrt(3.0) * 2.0 * opt.target_vertices));
}

class Remesher {
 public:
  Remesher(const Mesh& input, const RemeshOptions& opt) : opt_(opt), tree_(input), mesh_(input) {
    for (auto h : input.halfedges())
      if (input.is_boundary(h))
        boundary_.push_back({to_eigen(input.point(input.from_vertex_handle(h))),
                             to_eigen(input.point(input.to_vertex_handle(h)))});
    // Vertices inserted to pin features that uniform remeshing missed stay put.
    mesh_.add_property(locked_);
    for (auto v : mesh_.vertices()) mesh_.property(locked_, v) = false;
    diagonal_ = bounding_box_diagonal(input);
    guard_tolerance_ = 0.5 * opt.hausdorff_tolerance * diagonal_;
    input_samples_ =
        sample_surface(input, 0.25 * std::min(length_guess(input, opt), mean_edge_length(input)));
    length_ = length_guess(input, opt);
    // Per input face, the sharpest bend of its edges: where the input is that sharp, the
    // remesh may be too (a genuine crease); elsewhere no operation may create a fold.
    const Eigen::VectorXd theta = dihedral_angles(input);
    input_bend_.assign(input.n_faces(), 0.0);
    for (auto f : input.faces())
      for (auto e : input.fe_range(f))
        input_bend_[f.idx()] = std::max(input_bend_[f.idx()], std::abs(theta[e.idx()]));
    bend_limit_ = opt.max_bend_degrees * M_PI / 180.0;
    // Outward unit normals of a closed input (by the sign of its volume), for the slot test.
    if (opt.pin_min_slot > 0 && topology(input).boundary_loops == 0) {
      input_normal_ = face_normals(input);
      if (signed_volume(input) < 0) input_normal_ *= -1;
    }
  }

  Mesh run(const RemeshProgress& progress) {
    const int total = opt_.iterations + opt_.equalize_iterations + 1;
    for (int it = 0; it < opt_.iterations; ++it) {
      split_long_edges();
      collapse_short_edges();
      flip_edges();
      smooth(0.5);
      mesh_.garbage_collection();
      // V ∝ 1/L²: steer the target length toward the requested vertex count.
      const double ratio = static_cast<double>(mesh_.n_vertices()) / opt_.target_vertices;
      length_ *= std::pow(ratio, 0.5);
      if (progress) progress(it + 1, total);
    }
    fix_vertex_count();
    flip_edges();
    smooth(0.5);
    smooth(0.5);
    if (progress) progress(opt_.iterations + 1, total);
    // Equalize, then pin what the uniform mesh misses (thin features) and equalize again.
    const int rounds = opt_.refine_rounds + 1;
    int done = 0;
    for (int r = 0; r < rounds; ++r) {
      if (r > 0) {
        if (refine_to_tolerance() == 0) {
          if (progress) progress(total, total);
          break;
        }
        fix_vertex_count();
        flip_delaunay();
      }
      const int n =
          (opt_.equalize_iterations * (r + 1)) / rounds - (opt_.equalize_iterations * r) / rounds;
      for (int it = 0; it < n; ++it) {
        equalize_areas(opt_.equalize_step);
        flip_delaunay();
        if (progress) progress(opt_.iterations + 2 + done++, total);
      }
    }
    // Equalization may have pulled a little off features again: a last pinning pass.
    if (opt_.refine_rounds > 0 && refine_to_tolerance() > 0) {
      fix_vertex_count();
      flip_delaunay();
    }
    repair_degenerate();
    remove_ears();
    mesh_.garbage_collection();
    return mesh_;
  }

 private:
  bool locked(VertexHandle v) const { return mesh_.property(locked_, v); }
  Vec3 pos(VertexHandle v) const { return to_eigen(mesh_.point(v)); }
  void set_pos(VertexHandle v, const Vec3& p) { mesh_.set_point(v, to_openmesh(p)); }
  double length(EdgeHandle e) const { return mesh_.calc_edge_length(e); }

  Vec3 face_normal_raw(FaceHandle f) const {
    auto it = mesh_.cfv_begin(f);
    const Vec3 a = pos(*it++), b = pos(*it++), c = pos(*it);
    return (b - a).cross(c - a);
  }

  Vec3 vertex_normal(VertexHandle v) const {
    Vec3 n = Vec3::Zero();
    for (auto f : mesh_.vf_range(v)) n += face_normal_raw(f);
    const double len = n.norm();
    return len > 0 ? Vec3(n / len) : Vec3::UnitZ();
  }

  Vec3 project(VertexHandle v, const Vec3& p) const {
    if (!opt_.project) return p;
    if (mesh_.is_boundary(v)) {
      Vec3 best = p;
      double bd = std::numeric_limits<double>::infinity();
      for (const auto& s : boundary_) {
        const Vec3 q = closest_point_on_segment(p, s.first, s.second);
        const double d = (q - p).squaredNorm();
        if (d < bd) {
          bd = d;
          best = q;
        }
      }
      return best;
    }
    return tree_.closest(p).point;
  }

  // Would moving v to p flip or nearly degenerate one of its triangles?
  bool move_ok(VertexHandle v, const Vec3& p, VertexHandle ignore = VertexHandle()) const {
    for (auto f : mesh_.vf_range(v)) {
      Vec3 q[3];
      int k = 0;
      bool skip = false;
      for (auto w : mesh_.fv_range(f)) {
        if (w == ignore) skip = true;
        q[k++] = w == v ? p : pos(w);
      }
      if (skip) continue;  // face vanishes in the collapse
      const Vec3 n_old = face_normal_raw(f);
      const Vec3 n_new = (q[1] - q[0]).cross(q[2] - q[0]);
      if (n_old.dot(n_new) <= 0.2 * n_old.norm() * n_new.norm()) return false;
    }
    return true;
  }

  using Tri = std::array<VertexHandle, 3>;

  std::vector<Tri> faces_around(VertexHandle v) const {
    std::vector<Tri> out;
    for (auto f : mesh_.vf_range(v)) out.push_back(corners(f));
    return out;
  }

  Tri corners(FaceHandle f) const {
    Tri t;
    int k = 0;
    for (auto w : mesh_.fv_range(f)) t[k++] = w;
    return t;
  }

  // The sharpest bend (angle between face normals) across the edges of the oriented
  // triangles `tris`, with vertex `moved` at `p`. An edge shared within `tris` pairs its two
  // triangles; any other edge pairs with the mesh face across it, unless that face contains
  // `gone` (a vertex the operation removes).
  double max_bend(const std::vector<Tri>& tris, VertexHandle moved, const Vec3& p,
                  VertexHandle gone = VertexHandle()) const {
    auto at = [&](VertexHandle u) { return u == moved ? p : pos(u); };
    auto normal = [&](const Vec3& a, const Vec3& b, const Vec3& c) { return (b - a).cross(c - a); };
    auto bend = [](const Vec3& n1, const Vec3& n2) {
      return std::atan2(n1.cross(n2).norm(), n1.dot(n2));
    };
    double worst = 0;
    for (size_t i = 0; i < tris.size(); ++i) {
      const Tri& t = tris[i];
      const Vec3 n = normal(at(t[0]), at(t[1]), at(t[2]));
      for (int k = 0; k < 3; ++k) {
        const VertexHandle u = t[k], w = t[(k + 1) % 3];
        bool paired = false;
        for (size_t j = 0; j < tris.size() && !paired; ++j) {
          const Tri& s = tris[j];
          for (int m = 0; m < 3 && !paired; ++m)
            if (s[m] == w && s[(m + 1) % 3] == u) {
              paired = true;
              if (j > i) worst = std::max(worst, bend(n, normal(at(s[0]), at(s[1]), at(s[2]))));
            }
        }
        if (paired) continue;
        const auto h = mesh_.find_halfedge(w, u);
        if (!h.is_valid() || mesh_.is_boundary(h)) continue;
        const VertexHandle x = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h));
        if (x == gone || x == moved) continue;
        worst = std::max(worst, bend(n, normal(at(w), at(u), at(x))));
      }
    }
    return worst;
  }

  // The bend an operation near p may reach: the global limit, or the input's own sharpness.
  double bend_allowed(const Vec3& p) const {
    return std::max(bend_limit_, input_bend_[tree_.closest(p).face]);
  }

  // Does replacing the triangles `before` by `after` keep bends within what is allowed at
  // p, or at least not make the sharpest one sharper? (Folds make h = tan(θ/2)·… explode.)
  bool bends_ok(const std::vector<Tri>& before, const std::vector<Tri>& after, VertexHandle moved,
                const Vec3& p, VertexHandle gone = VertexHandle()) const {
    const double now = max_bend(after, moved, p, gone);
    if (now <= bend_limit_) return true;
    return now <= std::max(max_bend(before, VertexHandle(), Vec3::Zero()), bend_allowed(p));
  }

  bool move_keeps_bends(VertexHandle v, const Vec3& p) const {
    const auto fan = faces_around(v);
    return bends_ok(fan, fan, v, p);
  }

  // Triangles around v, with v moved to p, skipping faces that also contain `skip`.
  void moved_fan(VertexHandle v, const Vec3& p, VertexHandle skip,
                 std::vector<std::array<Vec3, 3>>& out) const {
    for (auto f : mesh_.vf_range(v)) {
      std::array<Vec3, 3> t;
      int k = 0;
      bool drop = false;
      for (auto w : mesh_.fv_range(f)) {
        drop = drop || w == skip;
        t[k++] = w == v ? p : pos(w);
      }
      if (!drop) out.push_back(t);
    }
  }

  // Does every point stay within the tolerance of the triangles? Guards collapses and
  // moves so that thin features (horns, tails, fingers) survive: the points given are
  // vertex positions on the input surface that the operation would remove or move.
  bool stays_close(const std::vector<std::array<Vec3, 3>>& tris,
                   std::initializer_list<Vec3> points) const {
    const double tol2 = guard_tolerance_ * guard_tolerance_;
    for (const Vec3& x : points) {
      double best = std::numeric_limits<double>::infinity();
      for (const auto& t : tris)
        best = std::min(best, (closest_point_on_triangle(x, t[0], t[1], t[2]) - x).squaredNorm());
      if (best > tol2) return false;
    }
    return true;
  }

  bool move_keeps_shape(VertexHandle v, const Vec3& p) const {
    std::vector<std::array<Vec3, 3>> tris;
    moved_fan(v, p, VertexHandle(), tris);
    return stays_close(tris, {pos(v)});
  }

  void split_long_edges() {
    const double hi = 4.0 / 3.0 * length_;
    for (bool changed = true; changed;) {
      changed = false;
      const size_t n = mesh_.n_edges();
      for (size_t i = 0; i < n; ++i) {
        const EdgeHandle e(static_cast<int>(i));
        if (mesh_.status(e).deleted() || length(e) <= hi) continue;
        split(e);
        changed = true;
      }
    }
  }

  void split(EdgeHandle e) {
    const auto h = mesh_.halfedge_handle(e, 0);
    const Vec3 mid = 0.5 * (pos(mesh_.from_vertex_handle(h)) + pos(mesh_.to_vertex_handle(h)));
    const VertexHandle v = mesh_.split(e, to_openmesh(mid));
    const Vec3 q = project(v, mid);
    if (move_ok(v, q) && move_keeps_bends(v, q)) set_pos(v, q);
  }

  // Chooses the halfedge to collapse (from -> to) so that boundaries stay in place.
  // Returns an invalid handle when the edge must not collapse.
  HalfedgeHandle collapse_direction(EdgeHandle e) {
    auto h = mesh_.halfedge_handle(e, 0);
    const auto a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
    const bool ba = mesh_.is_boundary(a), bb = mesh_.is_boundary(b);
    const bool la = locked(a), lb = locked(b);
    if (ba && bb && !mesh_.is_boundary(e)) return HalfedgeHandle();  // would pinch the surface
    if (la && lb) return HalfedgeHandle();
    // Move the interior / unlocked end into the fixed one.
    if ((ba && !bb) || (la && !lb)) {
      if ((bb && !ba) || (lb && !la)) return HalfedgeHandle();  // both ends must stay
      h = mesh_.opposite_halfedge_handle(h);
    }
    return mesh_.is_collapse_ok(h) ? h : HalfedgeHandle();
  }

  // Collapses h (from into to) if the result keeps edges short and triangles unflipped.
  bool try_collapse(HalfedgeHandle h, double max_len) {
    const auto from = mesh_.from_vertex_handle(h), to = mesh_.to_vertex_handle(h);
    const bool keep_to = (mesh_.is_boundary(to) && !mesh_.is_boundary(from)) || locked(to);
    const Vec3 target = keep_to ? pos(to) : 0.5 * (pos(from) + pos(to));
    for (auto w : mesh_.vv_range(from))
      if ((pos(w) - target).norm() > max_len) return false;
    for (auto w : mesh_.vv_range(to))
      if ((pos(w) - target).norm() > max_len) return false;
    if (!move_ok(from, target, to) || !move_ok(to, target, from)) return false;
    std::vector<std::array<Vec3, 3>> tris;
    moved_fan(from, target, to, tris);
    moved_fan(to, target, from, tris);
    if (!stays_close(tris, {pos(from), pos(to)})) return false;
    // The fan after the collapse: `from` relabelled `to`, the two faces on the edge gone.
    std::vector<Tri> before = faces_around(from), after;
    for (auto f : mesh_.vf_range(to)) {
      const Tri t = corners(f);
      if (std::find(t.begin(), t.end(), from) == t.end()) before.push_back(t);
    }
    for (const Tri& t : before) {
      Tri r = t;
      for (auto& w : r) w = w == from ? to : w;
      if (std::count(r.begin(), r.end(), to) == 1) after.push_back(r);
    }
    if (!bends_ok(before, after, to, target, from)) return false;
    mesh_.collapse(h);
    set_pos(to, target);
    const Vec3 q = project(to, target);
    if (!locked(to) && move_ok(to, q)) set_pos(to, q);
    return true;
  }

  void collapse_short_edges() {
    const double lo = 4.0 / 5.0 * length_, hi = 4.0 / 3.0 * length_;
    for (bool changed = true; changed;) {
      changed = false;
      for (auto e : mesh_.edges()) {
        if (mesh_.status(e).deleted() || length(e) >= lo) continue;
        const auto h = collapse_direction(e);
        if (h.is_valid() && try_collapse(h, hi)) changed = true;
      }
    }
  }

  // Removes faces of (numerically) zero area, which CAD models with straight creases can leave
  // (CGAL's cube_poly, fandisk_large, prim, spool): flip the face's longest edge where that
  // gives two proper faces, else collapse its shortest edge. Every later stage refuses such
  // faces.
  void repair_degenerate() {
    const double tiny = tiny_area();
    for (int round = 0; round < 10; ++round) {
      bool any = false, changed = false;
      for (auto f : mesh_.faces()) {
        if (mesh_.status(f).deleted() || !(0.5 * face_normal_raw(f).norm() <= tiny)) continue;
        any = true;
        HalfedgeHandle longest, shortest;
        for (auto h : mesh_.fh_range(f)) {
          const double l = length(mesh_.edge_handle(h));
          if (!longest.is_valid() || l > length(mesh_.edge_handle(longest))) longest = h;
          if (!shortest.is_valid() || l < length(mesh_.edge_handle(shortest))) shortest = h;
        }
        const EdgeHandle e = mesh_.edge_handle(longest);
        if (!mesh_.is_boundary(e) && mesh_.is_flip_ok(e) && flip_makes_proper_faces(e, tiny)) {
          mesh_.flip(e);
          changed = true;
        } else if (mesh_.is_collapse_ok(shortest) && try_collapse(shortest, 4 * length_)) {
          changed = true;
        } else if (mesh_.is_collapse_ok(mesh_.opposite_halfedge_handle(shortest)) &&
                   try_collapse(mesh_.opposite_halfedge_handle(shortest), 4 * length_)) {
          changed = true;
        }
      }
      if (!any || !changed) return;
    }
  }

  // An ear is a face with two boundary edges. Its three corners are consecutive boundary
  // vertices, so a disk map, which puts the boundary on the circle, makes it a sliver
  // (tooth x03: angles 0.04°, 179.9°, 0.08°, 1.3e-5 of the mean area), where the spin flow's
  // h = H/√A blows up at the first step and every step is rejected. Flips the ear's interior
  // edge, so the middle boundary vertex gets an interior neighbour; where the flip is not
  // possible, splits that edge at its midpoint (one vertex more).
  void remove_ears() {
    const double tiny = tiny_area();
    for (auto f : mesh_.faces()) {
      if (mesh_.status(f).deleted()) continue;
      EdgeHandle inner;
      int boundary_edges = 0;
      for (auto h : mesh_.fh_range(f)) {
        const EdgeHandle e = mesh_.edge_handle(h);
        if (mesh_.is_boundary(e))
          ++boundary_edges;
        else
          inner = e;
      }
      if (boundary_edges != 2 || !inner.is_valid()) continue;
      const auto h0 = mesh_.halfedge_handle(inner, 0), h1 = mesh_.halfedge_handle(inner, 1);
      const auto c = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h0));
      const auto d = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h1));
      const auto other = mesh_.face_handle(h0) == f ? d : c;  // the far corner across `inner`
      if (!mesh_.is_boundary(other) && mesh_.is_flip_ok(inner) &&
          flip_makes_proper_faces(inner, tiny)) {
        mesh_.flip(inner);
      } else {
        const auto a = mesh_.to_vertex_handle(h0), b = mesh_.to_vertex_handle(h1);
        mesh_.split(inner, mesh_.point(a) * 0.5 + mesh_.point(b) * 0.5);
      }
    }
  }

  // A face area that counts as zero (relative to the input's size).
  double tiny_area() const { return 1e-12 * diagonal_ * diagonal_; }

  bool flip_makes_proper_faces(EdgeHandle e, double tiny) const {
    const auto h0 = mesh_.halfedge_handle(e, 0), h1 = mesh_.halfedge_handle(e, 1);
    const Vec3 a = pos(mesh_.to_vertex_handle(h0)), b = pos(mesh_.to_vertex_handle(h1));
    const Vec3 c = pos(mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h0)));
    const Vec3 d = pos(mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h1)));
    const Vec3 n1 = (d - c).cross(a - c), n2 = (c - d).cross(b - d);  // faces (c, d, a), (d, c, b)
    return 0.5 * n1.norm() > tiny && 0.5 * n2.norm() > tiny && n1.dot(n2) > 0;
  }

  int target_valence(VertexHandle v) const { return mesh_.is_boundary(v) ? 4 : 6; }

  // Faces around a flip: (a, b) the edge, c and d the opposite corners.
  bool flip_geometry_ok(EdgeHandle e) const {
    const auto h0 = mesh_.halfedge_handle(e, 0), h1 = mesh_.halfedge_handle(e, 1);
    const Vec3 a = pos(mesh_.to_vertex_handle(h0)), b = pos(mesh_.to_vertex_handle(h1));
    const Vec3 c = pos(mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h0)));
    const Vec3 d = pos(mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h1)));
    // Old faces (b, a, c) and (a, b, d); new faces (c, d, a)... use consistent orientation:
    const Vec3 n_old = (a - b).cross(c - b) + (b - a).cross(d - a);
    const Vec3 n1 = (d - c).cross(a - c);  // face (c, d, a)
    const Vec3 n2 = (c - d).cross(b - d);  // face (d, c, b)
    const double tol = 0.2;
    if (!(n1.dot(n_old) > tol * n1.norm() * n_old.norm() &&
          n2.dot(n_old) > tol * n2.norm() * n_old.norm() && n1.dot(n2) > 0))
      return false;
    const auto va = mesh_.to_vertex_handle(h0), vb = mesh_.to_vertex_handle(h1);
    const auto vc = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h0));
    const auto vd = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h1));
    return bends_ok({{vb, va, vc}, {va, vb, vd}}, {{vc, vd, va}, {vd, vc, vb}}, VertexHandle(),
                    0.5 * (c + d));
  }

  void flip_edges() {
    for (auto e : mesh_.edges()) {
      if (mesh_.status(e).deleted() || mesh_.is_boundary(e) || !mesh_.is_flip_ok(e)) continue;
      const auto h0 = mesh_.halfedge_handle(e, 0), h1 = mesh_.halfedge_handle(e, 1);
      const auto a = mesh_.to_vertex_handle(h0), b = mesh_.to_vertex_handle(h1);
      const auto c = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h0));
      const auto d = mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h1));
      auto dev = [&](VertexHandle v, int delta) {
        const int x = static_cast<int>(mesh_.valence(v)) + delta - target_valence(v);
        return x * x;
      };
      const int before = dev(a, 0) + dev(b, 0) + dev(c, 0) + dev(d, 0);
      const int after = dev(a, -1) + dev(b, -1) + dev(c, 1) + dev(d, 1);
      if (after < before && flip_geometry_ok(e)) mesh_.flip(e);
    }
  }

  // Flips non-Delaunay interior edges (opposite angles summing over π), which restores angle
  // quality after the equalization moves.
  void flip_delaunay() {
    for (auto e : mesh_.edges()) {
      if (mesh_.status(e).deleted() || mesh_.is_boundary(e) || !mesh_.is_flip_ok(e)) continue;
      const auto h0 = mesh_.halfedge_handle(e, 0), h1 = mesh_.halfedge_handle(e, 1);
      const Vec3 a = pos(mesh_.to_vertex_handle(h0)), b = pos(mesh_.to_vertex_handle(h1));
      const Vec3 c = pos(mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h0)));
      const Vec3 d = pos(mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h1)));
      auto angle = [](const Vec3& p, const Vec3& q, const Vec3& r) {  // at p
        const Vec3 u = q - p, w = r - p;
        return std::atan2(u.cross(w).norm(), u.dot(w));
      };
      if (angle(c, a, b) + angle(d, a, b) > M_PI + 1e-6 && flip_geometry_ok(e)) mesh_.flip(e);
    }
  }

  // Moves each vertex to the projection of next[v] unless that flips a triangle or pulls
  // the surface away from where the vertex was. Pinned vertices stay.
  void apply_moves(const std::vector<Vec3>& next) {
    for (auto v : mesh_.vertices()) {
      if (locked(v)) continue;
      const Vec3 q = project(v, next[v.idx()]);
      if (move_ok(v, q) && move_keeps_shape(v, q) && move_keeps_bends(v, q)) set_pos(v, q);
    }
  }

  // The two neighbours of boundary vertex v along the boundary; false if it has not two.
  bool boundary_neighbours(VertexHandle v, Vec3 nb[2]) const {
    int k = 0;
    for (auto h : mesh_.voh_range(v))
      if (k < 2 && mesh_.is_boundary(mesh_.edge_handle(h)))
        nb[k++] = pos(mesh_.to_vertex_handle(h));
    return k == 2;
  }

  // Tangential smoothing toward the one-ring centroid, then projection (Botsch–Kobbelt).
  void smooth(double lambda) {
    std::vector<Vec3> next(mesh_.n_vertices());
    for (auto v : mesh_.vertices()) {
      const Vec3 p = pos(v);
      if (locked(v)) {
        next[v.idx()] = p;
        continue;
      }
      if (mesh_.is_boundary(v)) {
        // Slide along the boundary toward the midpoint of the two boundary neighbours.
        Vec3 nb[2];
        if (!boundary_neighbours(v, nb)) {
          next[v.idx()] = p;
          continue;
        }
        const Vec3 t = (nb[1] - nb[0]).normalized();
        const Vec3 c = 0.5 * (nb[0] + nb[1]);
        next[v.idx()] = p + lambda * t.dot(c - p) * t;
        continue;
      }
      Vec3 c = Vec3::Zero();
      int n = 0;
      for (auto w : mesh_.vv_range(v)) {
        c += pos(w);
        ++n;
      }
      c /= n;
      const Vec3 nrm = vertex_normal(v);
      const Vec3 d = c - p;
      next[v.idx()] = p + lambda * (d - nrm.dot(d) * nrm);
    }
    apply_moves(next);
  }

  // Single splits of the longest / collapses of the shortest edges until V == N.
  void fix_vertex_count() {
    const int target = opt_.target_vertices;
    for (int guard = 0; guard < 4 * target; ++guard) {
      mesh_.garbage_collection();
      const int n = static_cast<int>(mesh_.n_vertices());
      if (n == target) return;
      std::vector<std::pair<double, int>> edges;
      edges.reserve(mesh_.n_edges());
      for (auto e : mesh_.edges()) edges.push_back({length(e), e.idx()});
      const int todo = std::abs(n - target);
      if (n < target) {
        // Longest first; each split adds one vertex. Edges that share a face are split in
        // later rounds so that splits stay well spread.
        std::sort(edges.begin(), edges.end(), std::greater<>());
        std::vector<char> touched(mesh_.n_faces(), 0);
        int done = 0;
        for (const auto& [len, idx] : edges) {
          if (done == todo) break;
          const EdgeHandle e(idx);
          // Faces created by this round's splits count as touched.
          auto is_touched = [&](FaceHandle f) {
            return f.is_valid() &&
                   (f.idx() >= static_cast<int>(touched.size()) || touched[f.idx()]);
          };
          const auto f0 = mesh_.face_handle(mesh_.halfedge_handle(e, 0));
          const auto f1 = mesh_.face_handle(mesh_.halfedge_handle(e, 1));
          if (is_touched(f0) || is_touched(f1)) continue;
          if (f0.is_valid()) touched[f0.idx()] = 1;
          if (f1.is_valid()) touched[f1.idx()] = 1;
          split(e);
          ++done;
        }
      } else {
        std::sort(edges.begin(), edges.end());
        std::vector<char> touched(mesh_.n_vertices(), 0);
        int done = 0;
        for (const auto& [len, idx] : edges) {
          if (done == todo) break;
          const EdgeHandle e(idx);
          if (mesh_.status(e).deleted()) continue;
          const auto h = collapse_direction(e);
          if (!h.is_valid()) continue;
          const auto a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
          bool clash = touched[a.idx()] || touched[b.idx()];
          for (auto w : mesh_.vv_range(b)) clash = clash || touched[w.idx()];
          if (clash) continue;
          touched[a.idx()] = touched[b.idx()] = 1;
          for (auto w : mesh_.vv_range(b)) touched[w.idx()] = 1;
          if (try_collapse(h, 2.0 * length_)) ++done;
        }
        if (done == 0) return;  // nothing collapsible left: accept the count we have
      }
      flip_edges();
    }
  }

  // A vertex of face f to move onto point s: the nearest corner if s projects close to one,
  // else a new vertex on the nearest edge or inside f (no slivers either way).
  VertexHandle insert_vertex_near(FaceHandle f, const Vec3& s) {
    HalfedgeHandle h[3];
    Vec3 p[3];
    int k = 0;
    for (auto he : mesh_.fh_range(f)) {
      h[k] = he;
      p[k++] = pos(mesh_.from_vertex_handle(he));
    }
    // Barycentric coordinates of the projection of s onto the plane of f.
    const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double area2 = n.squaredNorm();
    if (area2 == 0) return VertexHandle();
    double b[3];
    for (int i = 0; i < 3; ++i)
      b[i] = (p[(i + 2) % 3] - p[(i + 1) % 3]).cross(s - p[(i + 1) % 3]).dot(n) / area2;
    int imax = 0, imin = 0;
    for (int i = 1; i < 3; ++i) {
      if (b[i] > b[imax]) imax = i;
      if (b[i] < b[imin]) imin = i;
    }
    if (b[imax] > 0.75) {
      const VertexHandle v = mesh_.from_vertex_handle(h[imax]);
      return locked(v) ? VertexHandle() : v;
    }
    if (b[imin] < 0.15) {
      // The edge opposite corner imin runs from corner imin+1 to imin+2.
      const EdgeHandle e = mesh_.edge_handle(h[(imin + 1) % 3]);
      split(e);
      return mesh_.to_vertex_handle(mesh_.halfedge_handle(e, 0)) ==
                     mesh_.from_vertex_handle(h[(imin + 2) % 3])
                 ? VertexHandle()  // split did not happen as expected
                 : newest_vertex();
    }
    const Vec3 c = (p[0] + p[1] + p[2]) / 3.0;
    return mesh_.split(f, to_openmesh(c));
  }

  VertexHandle newest_vertex() const {
    return VertexHandle(static_cast<int>(mesh_.n_vertices()) - 1);
  }

  // Whether input point s lies in a slot of the outside narrower than w = pin_min_slot edge
  // lengths: the point w off the surface along s's outward normal has the input within w/2.
  // A pin there pulls one vertex between walls its neighbours cannot follow (a spike and
  // slivers, which the spin flow cannot fit: docs/results.md, the remesh's pins on folds).
  bool in_narrow_slot(const Vec3& s) const {
    if (input_normal_.size() == 0) return false;
    const double w = opt_.pin_min_slot * length_;
    const Vec3 q = s + w * input_normal_.row(tree_.closest(s).face).transpose();
    return tree_.closest(q).squared_distance < 0.25 * w * w;
  }

  // Inserts a fixed vertex at input samples farther than the tolerance from the remeshed
  // surface (greedily, at least one edge length apart). Returns how many were inserted.
  int refine_to_tolerance() {
    mesh_.garbage_collection();
    const double tol = opt_.hausdorff_tolerance * diagonal_;
    const TriangleTree tree(mesh_);
    std::vector<std::pair<double, int>> far;
    for (Eigen::Index i = 0; i < input_samples_.rows(); ++i) {
      const double d2 = tree.closest(input_samples_.row(i).transpose()).squared_distance;
      if (d2 > tol * tol) far.push_back({d2, static_cast<int>(i)});
    }
    std::sort(far.begin(), far.end(), std::greater<>());
    std::vector<Vec3> picked;
    int inserted = 0;
    for (const auto& [d2, i] : far) {
      const Vec3 s = input_samples_.row(i).transpose();
      bool near = false;
      for (const auto& p : picked) near = near || (p - s).norm() < length_;
      if (near) continue;
      picked.push_back(s);
      if (in_narrow_slot(s)) continue;
      const VertexHandle v = insert_vertex_near(FaceHandle(tree.closest(s).face), s);
      // Pins reproduce tips the input has, so they may bend up to twice the limit.
      if (!v.is_valid() || !move_ok(v, s) || max_bend(faces_around(v), v, s) > 2 * bend_limit_)
        continue;
      set_pos(v, s);
      mesh_.property(locked_, v) = true;
      ++inserted;
    }
    return inserted;
  }

  // One Jacobi round of tangential moves toward equal triangle areas: each vertex takes the
  // damped Gauss–Newton step of Σ_f (log A_f − log Ā)² over its one-ring, restricted to its
  // tangent plane (boundary vertices to the boundary tangent), then projects.
  void equalize_areas(double step) {
    Eigen::VectorXd A(mesh_.n_faces());
    for (auto f : mesh_.faces()) A[f.idx()] = 0.5 * face_normal_raw(f).norm();
    const double mean = A.mean();
    std::vector<Vec3> next(mesh_.n_vertices());
    for (auto v : mesh_.vertices()) {
      const Vec3 p = pos(v);
      if (locked(v)) {
        next[v.idx()] = p;
        continue;
      }
      Eigen::Matrix3d basis =
          Eigen::Matrix3d::Zero();  // columns: tangent directions (1 for boundary, 2 for interior)
      int dims;
      if (mesh_.is_boundary(v)) {
        Vec3 nb[2];
        if (!boundary_neighbours(v, nb)) {
          next[v.idx()] = p;
          continue;
        }
        basis.col(0) = (nb[1] - nb[0]).normalized();
        dims = 1;
      } else {
        const Vec3 n = vertex_normal(v);
        Vec3 t1 = n.unitOrthogonal();
        basis.col(0) = t1;
        basis.col(1) = n.cross(t1);
        dims = 2;
      }
      Eigen::Matrix2d JtJ = Eigen::Matrix2d::Zero();
      Eigen::Vector2d Jtr = Eigen::Vector2d::Zero();
      for (auto h : mesh_.voh_range(v)) {
        const auto f = mesh_.face_handle(h);
        if (!f.is_valid()) continue;
        // Face (v, q, r) counter-clockwise: ∂A/∂p = ½ n × (r − q).
        const Vec3 q = pos(mesh_.to_vertex_handle(h));
        const Vec3 r = pos(mesh_.to_vertex_handle(mesh_.next_halfedge_handle(h)));
        const Vec3 nf = face_normal_raw(f).normalized();
        const Vec3 g = 0.5 * nf.cross(r - q) / A[f.idx()];
        Eigen::Vector2d j(g.dot(basis.col(0)), dims == 2 ? g.dot(basis.col(1)) : 0.0);
        const double res = std::log(mean / A[f.idx()]);
        JtJ += j * j.transpose();
        Jtr += j * res;
      }
      // Levenberg damping keeps steps short where the one-ring is already balanced.
      const double damp = 0.1 * JtJ.trace() + 1e-12;
      if (dims == 1) {
        JtJ(1, 1) = 1.0;
        JtJ(0, 1) = JtJ(1, 0) = 0.0;
      }
      const Eigen::Vector2d delta = (JtJ + damp * Eigen::Matrix2d::Identity()).ldlt().solve(Jtr);
      Vec3 move = basis.col(0) * delta[0];
      if (dims == 2) move += basis.col(1) * delta[1];
      // Never move more than a fraction of the local edge length.
      const double cap = 0.25 * length_;
      if (move.norm() > cap) move *= cap / move.norm();
      next[v.idx()] = p + step * move;
    }
    apply_moves(next);
  }

  RemeshOptions opt_;
  TriangleTree tree_;
  std::vector<std::pair<Vec3, Vec3>> boundary_;
  Mesh mesh_;
  double length_;
  double diagonal_;
  double guard_tolerance_;
  Eigen::MatrixXd input_samples_;
  OpenMesh::VPropHandleT<bool> locked_;
  std::vector<double> input_bend_;
  Eigen::MatrixXd input_normal_;  ///< outward unit normals, #F x 3; empty: no slot test
  double bend_limit_;
};

}  // namespace

Mesh remesh(const Mesh& input, const RemeshOptions& options, const RemeshProgress& progress,
            const std::string& path) {
  if (options.target_vertices < 4)
    throw InvalidInputError("remesh: target vertex count must be at least 4");
  if (options.iterations < 0 || options.equalize_iterations < 0)
    throw InvalidInputError("remesh: iteration counts must be non-negative");
  if (!(options.equalize_step > 0 && options.equalize_step <= 1))
    throw InvalidInputError("remesh: equalize_step must be in (0, 1]");
  if (!(options.pin_min_slot >= 0)) throw InvalidInputError("remesh: pin_min_slot must be >= 0");
  Remesher r(input, options);
  Mesh out = r.run(progress);
  // Every operation is meant to keep the topology; checked because a silent change would
  // send a wrong-genus mesh down the pipeline.
  const TopologyInfo before = topology(input), after = topology(out);
  if (after.genus != before.genus || after.boundary_loops != before.boundary_loops)
    throw SolverError(file_message(path, "remeshing changed the topology (" +
                                             describe_topology(before) + " -> " +
                                             describe_topology(after) + ")"));
  return out;
}

}  // namespace bonnet

namespace bonnet {

RemeshQuality evaluate_remesh(const Mesh& input, const Mesh& output) {
  RemeshQuality q;
  q.input_topology = topology(input);
  q.output_topology = topology(output);
  q.triangles = triangle_quality(output);
  const double diag = bounding_box_diagonal(input);
  const double spacing = 0.5 * std::min(mean_edge_length(input), mean_edge_length(output));
  const SurfaceDistance d = surface_distance(input, output, spacing);
  q.hausdorff_relative = d.hausdorff() / diag;
  q.input_to_output_relative = d.a_to_b_max / diag;
  q.output_to_input_relative = d.b_to_a_max / diag;
  q.mean_distance_relative = 0.5 * (d.a_to_b_mean + d.b_to_a_mean) / diag;
  return q;
}

nlohmann::json to_json(const RemeshQuality& q) {
  auto topo = [](const TopologyInfo& t) {
    return nlohmann::json{{"vertices", t.vertices},
                          {"faces", t.faces},
                          {"genus", t.genus},
                          {"boundary_loops", t.boundary_loops},
                          {"components", t.components}};
  };
  return {{"input", topo(q.input_topology)},
          {"output", topo(q.output_topology)},
          {"vertices", q.output_topology.vertices},
          {"min_angle_deg", q.triangles.min_angle_deg},
          {"mean_min_angle_deg", q.triangles.mean_min_angle_deg},
          {"p01_min_angle_deg", q.triangles.p01_min_angle_deg},
          {"fraction_min_angle_ge_20", q.triangles.fraction_min_angle_ge_20},
          {"area_log_std", q.triangles.area_log_std},
          {"hausdorff_relative", q.hausdorff_relative},
          {"input_to_output_relative", q.input_to_output_relative},
          {"output_to_input_relative", q.output_to_input_relative},
          {"mean_distance_relative", q.mean_distance_relative},
          {"distance_note", "surface samples, relative to the input bounding-box diagonal"}};
}

}  // namespace bonnet
