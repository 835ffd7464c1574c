// The straightforward all-exact remesher used as baseline (a) of the
// end-to-end benchmark (benchmarks/README.md), and the exact adaptive tree
// builder that baseline (b) reuses. Benchmark code, not library code: it takes
// only mesh reading, the apex and the cones (tree.h, cone.h) from tetratree
// and does everything else with CGAL's Epeck kernel, the way one would write
// it without any of tetratree's filtering, symbolic vertices or integer forms.
//
// Algorithm (same model as tetratree::remesh, DESIGN §2, done naively):
//  - every input triangle is a polygon of Epeck points;
//  - it is clipped (Sutherland–Hodgman, closed half-spaces) against the three
//    inward face planes of each root cone (Epeck::Plane_3 through the apex and
//    two far ray points), then level by level against the new faces of each
//    child cone (child 0..2: the face opposite its parent ray; centre: all
//    three). A piece lying in a face plane is kept by the cone whose inward
//    normal is lexicographically positive (DESIGN §2.6); touching pieces are
//    dropped;
//  - the tree is processed node by node with every piece in the node, so the
//    adaptive rule (subdivide while more than N triangles have a piece in the
//    node and depth < max) comes for free;
//  - at a leaf each piece becomes a polygon of vertex ids: input corners keep
//    their index, new vertices are merged by (input edge or input triangle,
//    exact point) in a std::map;
//  - non-uniform trees: every new vertex of the same triangle or of its edges
//    that lies strictly inside a piece's edge is inserted there (no
//    T-junctions), found by brute force with exact predicates;
//  - each piece is triangulated as a fan (ear clipping when it carries
//    flat vertices): k − 2 triangles.
#pragma once
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <unordered_set>
#include <vector>

#include "bench_args.h"
#include "tetratree/tree/cone.h"
#include "tetratree/mesh/mesh.h"
#include "tetratree/tree/node_key.h"
#include "tetratree/tree/tree.h"

namespace tetratree_bench {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using P3 = K::Point_3;
using Plane = K::Plane_3;

inline P3 to_p3(const tetratree::Vec3& v) { return P3(v[0], v[1], v[2]); }

// Inward face planes of a cone with apex O: face i (opposite ray i) through
// O, O + ray[i+1], O + ray[i+2]; with det(a, b, c) > 0 its normal points inward.
inline std::array<Plane, 3> cone_planes(const P3& O, const tetratree::Cone& c) {
  std::array<Plane, 3> p;
  for (int i = 0; i < 3; ++i) {
    const auto& u = c.ray[(i + 1) % 3];
    const auto& w = c.ray[(i + 2) % 3];
    p[i] = Plane(O, O + K::Vector_3(u[0], u[1], u[2]), O + K::Vector_3(w[0], w[1], w[2]));
  }
  return p;
}

inline bool lex_positive(const Plane& pl) {
  const K::Vector_3 n = pl.orthogonal_vector();
  for (int i = 0; i < 3; ++i) {
    const CGAL::Sign s = CGAL::sign(n[i]);
    if (s != CGAL::ZERO) return s == CGAL::POSITIVE;
  }
  return false;
}

// A vertex of a piece: an input corner (0..2 of its triangle) or a new point
// on input edge `edge` (0..2) or inside the triangle (edge == -1).
struct PV {
  P3 p;
  std::int8_t corner = -1;
  std::int8_t edge = -1;
};

// A convex piece of input triangle `tri`; e[i] = the input edge (0..2) that
// polygon edge v[i] -> v[i+1] lies on, or -1 inside the triangle.
struct Piece {
  std::uint32_t tri = 0;
  std::vector<PV> v;
  std::vector<std::int8_t> e;
};

// Clips `in` to the closed positive side of `pl`. Returns false when nothing
// of positive area remains (empty, touching, or coplanar and lost the tie).
inline bool clip(const Piece& in, const Plane& pl, Piece& out) {
  const std::size_t n = in.v.size();
  std::vector<CGAL::Oriented_side> s(n);
  int pos = 0, neg = 0;
  for (std::size_t i = 0; i < n; ++i) {
    s[i] = pl.oriented_side(in.v[i].p);
    pos += s[i] == CGAL::ON_POSITIVE_SIDE;
    neg += s[i] == CGAL::ON_NEGATIVE_SIDE;
  }
  if (neg == 0) {
    if (pos == 0 && !lex_positive(pl)) return false;  // in the plane: tie-break
    out = in;
    return true;
  }
  if (pos == 0) return false;
  out.tri = in.tri;
  out.v.clear();
  out.e.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (s[i] != CGAL::ON_NEGATIVE_SIDE) {
      out.v.push_back(in.v[i]);
      const bool keep_edge = s[i] == CGAL::ON_POSITIVE_SIDE || s[j] != CGAL::ON_NEGATIVE_SIDE;
      out.e.push_back(keep_edge ? in.e[i] : std::int8_t(-1));
    }
    if ((s[i] == CGAL::ON_POSITIVE_SIDE && s[j] == CGAL::ON_NEGATIVE_SIDE) ||
        (s[i] == CGAL::ON_NEGATIVE_SIDE && s[j] == CGAL::ON_POSITIVE_SIDE)) {
      const auto x = CGAL::intersection(K::Line_3(in.v[i].p, in.v[j].p), pl);
      const P3* q = x ? boost::get<P3>(&*x) : nullptr;
      if (!q) throw std::logic_error("baseline: no edge/plane intersection point");
      PV c;
      c.p = *q;
      c.edge = in.e[i];
      out.v.push_back(c);
      out.e.push_back(s[i] == CGAL::ON_POSITIVE_SIDE ? std::int8_t(-1) : in.e[i]);
    }
  }
  return true;
}

inline bool clip_all(Piece cur, const Plane* planes, int n, Piece& out) {
  Piece next;
  for (int i = 0; i < n; ++i) {
    if (!clip(cur, planes[i], next)) return false;
    std::swap(cur, next);
  }
  out = std::move(cur);
  return true;
}

// Node-by-node exact clipping of a whole mesh; calls leaf(key, pieces) for
// every leaf (pieces may be empty) and collects the subdivided nodes.
class EpeckClipper {
 public:
  EpeckClipper(const tetratree::Mesh& mesh, const tetratree::Vec3& apex, tetratree::RootKind roots,
               const TreeSpec& spec)
      : mesh_(mesh), apex_(apex), O_(to_p3(apex)), roots_(roots), spec_(spec) {}

  template <class Leaf>
  void run(Leaf&& leaf) {
    std::vector<Piece> base;
    for (std::uint32_t t = 0; t < mesh_.triangles.size(); ++t) {
      const auto& T = mesh_.triangles[t];
      Piece p;
      p.tri = t;
      for (int k = 0; k < 3; ++k) {
        PV v;
        v.p = to_p3(mesh_.points[T[k]]);
        v.corner = static_cast<std::int8_t>(k);
        p.v.push_back(v);
        p.e.push_back(static_cast<std::int8_t>(k));
      }
      if (CGAL::collinear(p.v[0].p, p.v[1].p, p.v[2].p)) {
        ++degenerate_;
        continue;
      }
      base.push_back(std::move(p));
    }
    const auto& roots = tetratree::root_cones(roots_);
    for (std::size_t r = 0; r < roots.size(); ++r) {
      const auto planes = cone_planes(O_, roots[r]);
      std::vector<Piece> here;
      Piece out;
      for (const Piece& p : base)
        if (clip_all(p, planes.data(), 3, out)) here.push_back(std::move(out));
      visit(tetratree::root_key(static_cast<int>(r)), roots[r], 1, here, leaf);
    }
  }

  // The tree the run made (from its subdivided nodes).
  tetratree::Tree tree() const {
    if (!spec_.adaptive) return tetratree::Tree::uniform(roots_, apex_, spec_.depth);
    return tetratree::Tree::from_internal(roots_, apex_, internal_);
  }
  std::size_t degenerate() const { return degenerate_; }

 private:
  template <class Leaf>
  void visit(tetratree::NodeKey key, const tetratree::Cone& cone, int depth, std::vector<Piece>& pieces, Leaf& leaf) {
    const bool subdivide = spec_.adaptive ? (pieces.size() > spec_.max_triangles && depth < spec_.max_depth)
                                          : depth < spec_.depth;
    if (!subdivide || (!spec_.adaptive && pieces.empty())) {
      // Uniform tree: an empty node's leaves below it get nothing; report it
      // as one leaf only when it is one.
      if (!subdivide) leaf(key, pieces);
      return;
    }
    if (spec_.adaptive) internal_.insert(key);
    for (int c = 0; c < 4; ++c) {
      const tetratree::Cone child = tetratree::child_cone(cone, c);
      const auto planes = cone_planes(O_, child);
      // Children 0..2 share two faces with the parent (already satisfied):
      // only the face opposite ray c is new. The centre child has three new faces.
      const bool one = c < 3 && !spec_.all_planes;
      const Plane* first = one ? &planes[static_cast<std::size_t>(c)] : planes.data();
      const int n = one ? 1 : 3;
      std::vector<Piece> sub;
      Piece out;
      for (const Piece& p : pieces)
        if (clip_all(p, first, n, out)) sub.push_back(std::move(out));
      visit(tetratree::child_key(key, c), child, depth + 1, sub, leaf);
    }
  }

  const tetratree::Mesh& mesh_;
  tetratree::Vec3 apex_;
  P3 O_;
  tetratree::RootKind roots_;
  TreeSpec spec_;
  std::unordered_set<tetratree::NodeKey> internal_;
  std::size_t degenerate_ = 0;
};

}  // namespace tetratree_bench
