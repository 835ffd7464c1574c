// Internal to the query component: the index's data and the one line/triangle
// predicate behind every query, written once for intervals (the filter) and
// exact rationals (DESIGN §4, STYLE 3).
//
// A line o + t d and a triangle (a, b, c), all relative to o: A = a − o, ...
//   n = (B − A) × (C − A), k = n·A, nd = n·d   (t* = k / nd where it meets the plane)
//   e_i = d · (V_i × V_{i+1})                  (side of the line at each edge)
// The line pierces the open triangle iff the e_i are all > 0 or all < 0; it
// passes an edge or a vertex iff no two have opposite signs and some are 0;
// it lies in the plane iff nd = k = 0 (then every e_i = 0).
#pragma once
#include <CGAL/Interval_nt.h>

#include <cmath>

#include <algorithm>
#include <array>
#include <limits>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tetratree/model/model.h"
#include "tetratree/numbers/exact.h"
#include "tetratree/numbers/vec.h"
#include "tetratree/tree/cone_coords.h"

namespace tetratree::query_detail {

using I = CGAL::Interval_nt<false>;  // callers hold CGAL::Protect_FPU_rounding<true>
using IV3 = std::array<I, 3>;
constexpr int kUnknown = 2;

inline int sign_of(const I& x) {
  if (x.inf() > 0) return 1;
  if (x.sup() < 0) return -1;
  if (x.inf() == 0 && x.sup() == 0) return 0;
  return kUnknown;
}
inline int sign_of(const Rational& x) { return static_cast<int>(CGAL::sign(x)); }
inline IV3 to_box(const Vec3& p) { return {I(p[0]), I(p[1]), I(p[2])}; }
inline IV3 to_box(const RVec3& p) {
  return {I(CGAL::to_interval(p[0])), I(CGAL::to_interval(p[1])), I(CGAL::to_interval(p[2]))};
}

// Per triangle, for lines through the apex O (o = O): n, k and V_i × V_{i+1}.
struct ApexTerms {
  IV3 n;
  I k;
  std::array<IV3, 3> m;
};

// The same terms as doubles with one error radius per vector (the first,
// cheapest filter): for a query vector q rounded to q̂, |c·q − fl(c·q̂)| <=
// R·(|q̂0| + |q̂1| + |q̂2|), R = 1.01·(radius + 16u·max|c_i|), u = 2^-53 (the
// 16u covers q̂'s rounding and the dot's, under any rounding mode).
struct FastTerms {
  double n[3], k, m[3][3];
  double Rn, Rk, Rm[3];
  int sk;  // exact sign of k
};

// Per triangle, its edges E_i = V_{i+1} − V_i as doubles with an error radius
// (R as in FastTerms) and the largest |component| of E_i and of m_i: with
// m_i (FastTerms) the Plücker form of a general ray's edge signs,
// e_i = d·((V_i − o) × (V_{i+1} − o)) = d·m_i + (o × d)·E_i (o, V relative to O).
struct EdgeTerms {
  double E[3][3], RE[3], ME[3], Mm[3];
};

struct IndexData {
  const Model* model = nullptr;
  // The apex: O, or O' in a deformed model (a rational, rounded in `apex`).
  Vec3 apex{0, 0, 0};
  RVec3 apex_exact;
  IV3 apex_box;
  bool apex_double = true;  // apex == apex_exact (always when not deformed)
  // A deformed model's leaves are the cones from O' spanned by their deformed
  // corners (interior nodes are no cones): per leaf (leaf_key order) the
  // enclosures of its frame normals (deform.h, LeafFrames).
  bool deformed = false;
  std::vector<std::array<IV3, 3>> leaf_normals;
  std::vector<IV3> box;          // enclosure of each exact point
  // The box of every point's enclosure (outward): a query point strictly
  // outside it is outside the closed surface (a ray away from the box meets
  // nothing).
  std::array<Vec3, 2> bbox{Vec3{HUGE_VAL, HUGE_VAL, HUGE_VAL}, Vec3{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}};
  std::vector<ApexTerms> terms;  // per triangle
  std::vector<FastTerms> fast;   // per position in leaf_tris (leaf order)
  std::vector<EdgeTerms> edges;  // per position in leaf_tris
  std::unordered_map<NodeKey, std::uint32_t> leaf_id;
  std::vector<NodeKey> leaf_key;
  std::vector<std::uint32_t> leaf_begin;  // triangles of leaf i: leaf_tris[leaf_begin[i], leaf_begin[i+1])
  std::vector<std::uint32_t> leaf_tris;
  std::vector<std::uint32_t> apex_triangles;  // closed triangles holding O (decided exactly)
  // The input triangles the model's triangles come from (undeformed exact
  // models only: `by_source`), each listed in every leaf holding one of its
  // pieces: the same surface (the pieces tile it, DESIGN §2), but lines
  // along tree rays and faces meet its interior where they meet the pieces'
  // edges. Corners in model numbering (input points), terms as for `terms`.
  bool by_source = false;
  std::vector<Tri> src_corners;            // per source id (compact)
  std::vector<Vec3> src_points;            // the input points (doubles, exactly)
  std::vector<std::uint32_t> src_of;       // per model triangle: its source id
  std::vector<ApexTerms> src_terms;        // per source id
  std::vector<FastTerms> src_fast;         // per position in src_ids (leaf order)
  std::vector<std::uint32_t> src_begin;    // sources of leaf i: src_ids[src_begin[i], src_begin[i+1])
  std::vector<std::uint32_t> src_ids;
  // The tree as a flat array (undeformed models): node i is a leaf iff
  // nodes[i] & 1, then nodes[i] >> 1 is its leaf index (kNoLeaf: no
  // triangles); else its four children are nodes[nodes[i] >> 1 ...]. Roots
  // are nodes 0 .. roots − 1.
  static constexpr std::uint32_t kNoLeaf = 0x7fffffff;
  std::vector<std::uint32_t> nodes;
  // Per leaf, a g × g grid on the sources' shadows seen from O, in the
  // leaf's normalised cone coordinates (a, b) = (α, β) / (α + β + γ) ∈ [0, 1]²:
  // cell (i, j) lists (positions in src_ids) the sources of the leaf whose
  // pieces there have a shadow box, grown by kGridMargin, meeting the cell.
  // g = 0: no grid (scan the leaf).
  static constexpr double kGridMargin = 1e-9;
  // Per leaf (with sources) bounds on |X − O|² over its sources' pieces: a
  // lower bound (the least squared distance from O to a source's plane) and
  // an upper one (the farthest piece vertex), both already widened by the
  // relative tolerance point in solid needs for its double |q|².
  std::vector<std::array<double, 2>> leaf_r2;
  // Per leaf, the box of its triangles' vertices (outward: interval bounds);
  // per node of `nodes`, the union of its leaves' (undeformed models).
  std::vector<std::array<Vec3, 2>> leaf_box, node_box;
  std::vector<std::uint8_t> grid_g;       // per leaf
  std::vector<std::uint32_t> grid_first;  // per leaf: its cells' entries in cell_begin
  // Cell f + c of the leaf: cell_pos[begin, end), and the bounds of leaf_r2
  // over its sources (one cache line per lookup).
  struct Cell {
    double r2[2];
    std::uint32_t begin, end;
  };
  std::vector<Cell> cells;
  std::vector<std::uint32_t> cell_pos;
  // Per entry of cell_pos: its source's farthest piece vertex |X − O|² in the
  // leaf (as in leaf_r2, rounded up to a float); a cell's entries come by
  // decreasing value, so point in solid stops at the first one nearer than P
  // (it meets neither P nor the ray beyond P, which lies in the leaf).
  std::vector<float> cell_r2hi;
};

// Whether the ray {o + t d, t >= 0} may meet the box (decided on intervals;
// callers hold the upward rounding).
inline bool ray_may_meet_box(const std::array<Vec3, 2>& box, const Vec3& o, const Vec3& d) {
  double lo = 0, hi = HUGE_VAL;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) {
      if (o[k] < box[0][k] || o[k] > box[1][k]) return false;
      continue;
    }
    const I a = (I(box[0][k]) - I(o[k])) / I(d[k]), b = (I(box[1][k]) - I(o[k])) / I(d[k]);
    lo = std::max(lo, d[k] > 0 ? a.inf() : b.inf());
    hi = std::min(hi, d[k] > 0 ? b.sup() : a.sup());
  }
  return lo <= hi;
}

// The grid cell index along one axis of a normalised coordinate x.
inline int grid_cell(double x, int g) {
  const int i = static_cast<int>(x * g);
  return i < 0 ? 0 : i >= g ? g - 1 : i;
}

// One per-leaf triangle list with its terms: the model's triangles or the sources.
struct TriList {
  const std::uint32_t* begin;  // per leaf
  const std::uint32_t* ids;    // per position
  const FastTerms* fast;       // per position
  const ApexTerms* terms;      // per id
  const Tri* corners;          // per id
};
inline TriList pieces_list(const IndexData& D) {
  return {D.leaf_begin.data(), D.leaf_tris.data(), D.fast.data(), D.terms.data(), D.model->triangles.data()};
}
// What point in solid scans: the sources when the model has them.
inline TriList solid_list(const IndexData& D) {
  if (!D.by_source) return pieces_list(D);
  return {D.src_begin.data(), D.src_ids.data(), D.src_fast.data(), D.src_terms.data(), D.src_corners.data()};
}

template <class NT>
struct LineValues {
  NT k, nd;
  std::array<NT, 3> e;
};

template <class NT>
LineValues<NT> line_values(const std::array<NT, 3>& A, const std::array<NT, 3>& B, const std::array<NT, 3>& C,
                           const std::array<NT, 3>& d) {
  const auto n = vec::cross(vec::sub(B, A), vec::sub(C, A));
  return {vec::dot(n, A), vec::dot(n, d),
          {vec::dot(d, vec::cross(A, B)), vec::dot(d, vec::cross(B, C)), vec::dot(d, vec::cross(C, A))}};
}

enum class Cross : std::uint8_t { none, proper, boundary, coplanar, unknown };

// What the signs say: `kind`, and for proper/boundary meets the signs of t*
// (t0) and of t* − 1 (t1; from p = sign(nd − k), kUnknown if not given).
struct Meet {
  Cross kind = Cross::unknown;
  int t0 = kUnknown, t1 = kUnknown;
};

inline Meet classify(int sk, int snd, int sp, const std::array<int, 3>& se) {
  int pos = 0, neg = 0, zero = 0, unk = 0;
  for (int s : se) {
    pos += s == 1;
    neg += s == -1;
    zero += s == 0;
    unk += s == kUnknown;
  }
  if (pos > 0 && neg > 0) return {Cross::none, kUnknown, kUnknown};
  if (snd == kUnknown || sk == kUnknown) return {};
  if (snd == 0) return {sk != 0 ? Cross::none : Cross::coplanar, kUnknown, kUnknown};
  Meet m;
  m.t0 = sk * snd;
  m.t1 = sp == kUnknown ? kUnknown : -sp * snd;
  m.kind = unk > 0 ? Cross::unknown : (zero == 0 ? Cross::proper : Cross::boundary);
  return m;
}

template <class NT>
Meet classify(const LineValues<NT>& v, const NT& p) {
  return classify(sign_of(v.k), sign_of(v.nd), sign_of(p), {sign_of(v.e[0]), sign_of(v.e[1]), sign_of(v.e[2])});
}

// The exact meet of the line t·d (relative coordinates) with closed triangle
// ABC: kind none, proper or boundary at t0 = t1 = t*, or coplanar over [t0, t1].
struct ExactMeet {
  Cross kind = Cross::none;
  Rational t0, t1;
};
ExactMeet exact_meet(const RVec3& A, const RVec3& B, const RVec3& C, const RVec3& d);
// Whether X lies in closed triangle ABC, given that it lies in its plane.
bool in_coplanar_triangle(const RVec3& A, const RVec3& B, const RVec3& C, const RVec3& X);

inline RVec3 exact_point(const IndexData& D, std::uint32_t v) { return D.model->exact_points[v]; }
inline RVec3 rel_exact(const IndexData& D, std::uint32_t v, const RVec3& o) { return vec::sub(D.model->exact_points[v], o); }

// Leaves whose closed cone may meet the ray {o + t d, t >= 0} (d = 0: the
// leaves that may hold o), a superset decided on intervals: u and v are the
// root cone coordinates of o − O and d. With `positive`, only t > 0 counts
// (for o = O, which every cone holds). visit(leaf index) for each leaf in the
// index; stops when visit returns true. Returns true if stopped.
// Whether {u + t v, t >= 0 (t > 0 if positive)} may meet the closed octant
// of cone coordinates (decided on intervals; true when unsure).
inline bool may_meet_cone(const Coords<I>& u, const Coords<I>& v, bool positive) {
  double lo = 0, hi = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (v[i].inf() > 0) {
      lo = std::max(lo, (-u[i] / v[i]).inf());
    } else if (v[i].sup() < 0) {
      hi = std::min(hi, (-u[i] / v[i]).sup());
    } else if (u[i].sup() < 0 && v[i].sup() <= 0) {
      return false;
    }
  }
  return !(lo > hi || (positive && hi <= 0));
}

// With `ray` (the ray's origin and direction in double), subtrees whose
// box (IndexData::node_box) the ray misses are skipped too: then only the
// leaves where it may meet a triangle are visited.
template <class Visit>
bool walk_ray_leaves(const IndexData& D, std::uint32_t node, const Coords<I>& u, const Coords<I>& v, bool positive,
                     Visit& visit, const std::array<Vec3, 2>* ray) {
  if (ray && !ray_may_meet_box(D.node_box[node], (*ray)[0], (*ray)[1])) return false;
  if (!may_meet_cone(u, v, positive)) return false;
  const std::uint32_t x = D.nodes[node];
  if (x & 1) return (x >> 1) != IndexData::kNoLeaf && visit(x >> 1);
  for (std::uint32_t c = 0; c < 4; ++c)
    if (walk_ray_leaves(D, (x >> 1) + c, child_coords(u, static_cast<int>(c)), child_coords(v, static_cast<int>(c)),
                        positive, visit, ray))
      return true;
  return false;
}

// Leaves that may hold O + q, in double with a relative tolerance: along the
// descent the sum S of a point's cone coordinates is preserved (each child map
// keeps α+β+γ for points of the child) and each level adds at most 3u·S of
// rounding, so a coordinate below −1e-12·S is certainly negative. A superset.
// Walks the flat tree (IndexData::nodes): where the three split values
// (cone_coords.h) say clearly which child holds the point, only that one.
template <class Visit>
bool walk_point_leaves(const IndexData& D, std::uint32_t node, Coords<double> c, double tol, Visit& visit) {
  for (;;) {
    if (c[0] < -tol || c[1] < -tol || c[2] < -tol) return false;
    const std::uint32_t v = D.nodes[node];
    if (v & 1) return (v >> 1) != IndexData::kNoLeaf && visit(v >> 1, &c);
    const std::uint32_t first = v >> 1;
    const double a = c[0], b = c[1], g = c[2];
    const double s0 = a - b - g, s1 = b - g - a, s2 = g - a - b;
    // Child i holds the point iff s_i >= 0 (at most one s_i > 0), the centre
    // iff all are <= 0; with every s_i away from 0 only one child may.
    const double t = 4 * tol;
    int child;
    if (s0 > t) child = 0, c = {s0, b + b, g + g};
    else if (s1 > t) child = 1, c = {a + a, s1, g + g};
    else if (s2 > t) child = 2, c = {a + a, b + b, s2};
    else if (s0 < -t && s1 < -t && s2 < -t) child = 3, c = {-s0, -s1, -s2};
    else {
      for (std::uint32_t i = 0; i < 4; ++i)
        if (walk_point_leaves(D, first + i, child_coords(c, static_cast<int>(i)), tol, visit)) return true;
      return false;
    }
    node = first + static_cast<std::uint32_t>(child);
  }
}

// A deformed model's leaves that may meet the ray (or hold the point, d = 0):
// each leaf's own cone, as the tree's cones no longer nest.
template <class Visit>
bool for_deformed_leaves(const IndexData& D, const IV3& o_rel, const IV3& d, bool positive, Visit& visit) {
  for (std::uint32_t leaf = 0; leaf < D.leaf_normals.size(); ++leaf) {
    const auto& n = D.leaf_normals[leaf];
    const Coords<I> u{vec::dot(n[0], o_rel), vec::dot(n[1], o_rel), vec::dot(n[2], o_rel)};
    const Coords<I> v{vec::dot(n[0], d), vec::dot(n[1], d), vec::dot(n[2], d)};
    if (may_meet_cone(u, v, positive) && visit(leaf)) return true;
  }
  return false;
}

// The roots whose closed cone may hold direction q (q ≠ 0): cube roots lie
// around the axis of the largest |q_i| (face-major order, four per face),
// octant roots by the signs of q; a relative tolerance admits ties. Calls
// f(root index).
template <class F>
void for_candidate_roots(RootKind kind, const std::array<double, 3>& q, F f) {
  const double m = std::max({std::fabs(q[0]), std::fabs(q[1]), std::fabs(q[2])}), tol = 1e-12 * m;
  if (kind == RootKind::cube) {
    for (int ax = 0; ax < 3; ++ax) {
      if (std::fabs(q[ax]) < m - tol) continue;
      for (int side = 0; side < 2; ++side) {
        if (side == 0 ? q[ax] < -tol : q[ax] > tol) continue;
        for (int r = 0; r < 4; ++r) f(8 * ax + 4 * side + r);
      }
    }
    return;
  }
  for (int r = 0; r < 8; ++r) {
    bool ok = true;
    for (int k = 0; k < 3; ++k) ok = ok && ((r >> k) & 1 ? q[k] <= tol : q[k] >= -tol);
    if (ok) f(r);
  }
}

// q: O + q in double (undeformed models), q_box its enclosure (deformed
// ones). visit(leaf, c): c = the point's leaf coordinates in double (as
// walk_point_leaves computes them; nullptr in a deformed model).
template <class Visit>
bool for_point_leaves(const IndexData& D, const std::array<double, 3>& q, const IV3& q_box, Visit visit) {
  if (D.deformed) {
    auto v = [&](std::uint32_t leaf) { return visit(leaf, static_cast<const Coords<double>*>(nullptr)); };
    return for_deformed_leaves(D, q_box, IV3{I(0), I(0), I(0)}, false, v);
  }
  const RootKind kind = D.model->tree.roots();
  const auto& roots = root_cones(kind);
  bool stop = false;
  for_candidate_roots(kind, q, [&](int r) {
    if (stop) return;
    const Coords<double> c = cone_coords<double>(roots[static_cast<std::size_t>(r)], q);
    const double tol = 1e-12 * (std::fabs(c[0]) + std::fabs(c[1]) + std::fabs(c[2]));
    stop = walk_point_leaves(D, static_cast<std::uint32_t>(r), c, tol, visit);
  });
  return stop;
}

// Whether p lies strictly outside D.bbox (then outside the solid).
inline bool outside_bbox(const IndexData& D, const Vec3& p) {
  const auto& b = D.bbox;
  return p[0] < b[0][0] || p[0] > b[1][0] || p[1] < b[0][1] || p[1] > b[1][1] || p[2] < b[0][2] || p[2] > b[1][2];
}

// Sign of a fast dot product with its bound: kUnknown when |v| <= bound.
inline int fast_sign(double v, double bound) { return v > bound ? 1 : v < -bound ? -1 : kUnknown; }

template <class Visit>
bool for_ray_leaves(const IndexData& D, const IV3& o_rel, const IV3& d, Visit visit, bool positive = false,
                    const std::array<Vec3, 2>* ray = nullptr) {
  if (D.deformed) return for_deformed_leaves(D, o_rel, d, positive, visit);
  const auto& roots = root_cones(D.model->tree.roots());
  for (std::size_t r = 0; r < roots.size(); ++r)
    if (walk_ray_leaves(D, static_cast<std::uint32_t>(r), cone_coords<I>(roots[r], o_rel),
                        cone_coords<I>(roots[r], d), positive, visit, ray))
      return true;
  return false;
}

}  // namespace tetratree::query_detail
