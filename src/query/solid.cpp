#include "tetratree/query/solid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <optional>
#include <thread>

#include <CGAL/Mpzf.h>

#include "line_triangle.h"
#include "tetratree/error.h"
#include "tetratree/query/holes.h"

namespace tetratree {

using namespace query_detail;

const char* side_name(Side s) {
  switch (s) {
    case Side::inside: return "inside";
    case Side::outside: return "outside";
    case Side::on_surface: return "on_surface";
  }
  return "?";
}

namespace {

Side flip(Side s, bool odd) {
  if (!odd) return s;
  return s == Side::inside ? Side::outside : Side::inside;
}

// Fixed integer directions for the general ray test (a deterministic sequence:
// the set of bad directions for one point is a finite union of great circles).
IVec3 fallback_direction(int i) {
  static const IVec3 first[] = {{3, 5, 7}, {-7, 2, 9}, {5, -11, 3}, {13, 7, -4}, {-2, -9, 11}};
  if (i < 5) return first[i];
  std::uint64_t s = 0x9e3779b97f4a7c15ull * static_cast<std::uint64_t>(i + 1);
  IVec3 d;
  for (auto& x : d) {
    s ^= s >> 29;
    s *= 0xbf58476d1ce4e5b9ull;
    x = static_cast<std::int64_t>(s % 2001) - 1000;
  }
  return d;
}

// The exact signs of the line O→P against a triangle whose corners are
// doubles (a source), O and P doubles: ring operations only, exact in Mpzf,
// for the signs the intervals left unknown (sk: k's sign, known; snd, sp
// (of nd − k = n·(P − a)), se: the interval signs).
Meet double_corner_meet(const IndexData& D, const Tri& t, const Vec3& p, int sk, int snd, int sp, std::array<int, 3> se) {
  using Z = CGAL::Mpzf;
  using Z3 = std::array<Z, 3>;
  auto rel = [&](const Vec3& x, const Vec3& o) { return Z3{Z(x[0]) - Z(o[0]), Z(x[1]) - Z(o[1]), Z(x[2]) - Z(o[2])}; };
  auto sg = [](const Z& z) { return static_cast<int>(z.sign()); };
  const Vec3* xyz = D.src_points.data();
  const Vec3 &a = xyz[t[0]], &b = xyz[t[1]], &c = xyz[t[2]];
  if (snd == kUnknown || sp == kUnknown) {
    const Z3 n = vec::cross(rel(b, a), rel(c, a));
    if (snd == kUnknown) snd = sg(vec::dot(n, rel(p, D.apex)));
    if (sp == kUnknown) sp = sg(vec::dot(n, rel(p, a)));
  }
  std::optional<Z3> q;
  const Vec3* v[3] = {&a, &b, &c};
  for (int i = 0; i < 3; ++i) {
    if (se[i] != kUnknown) continue;
    if (!q) q = rel(p, D.apex);
    se[i] = sg(vec::dot(*q, vec::cross(rel(*v[i], D.apex), rel(*v[(i + 1) % 3], D.apex))));
  }
  return classify(sk, snd, sp, se);
}

// The exact sign of (u × v)·w for u = u1 − u0, v = v1 − v0, w = w1 − w0 (all
// doubles), or kUnknown: a semi-static filter on the input doubles, for the
// signs of a line through P against a source near P, whose terms relative to
// O (FastTerms, intervals) carry errors of the size |P − O| where these carry
// errors of the size of the source. Each of the six monomials of the
// determinant, expanded along u, passes 8 roundings (three differences, the
// minor's product and difference, the outer product, two additions), so under
// any rounding mode (unit roundoff ε = 2^-52) the computed value is within
// γ_8 = 8ε/(1 − 8ε) < 1.8e-15 of the permanent (the sum of the monomials'
// absolute values, computed here from the rounded differences: its own
// relative error is below γ_8 too; the bound takes 3e-15). When every
// difference is exact (Sterbenz: |fl(x − y)| < min(|x|, |y|) implies
// y/2 <= x <= 2y, rounding being monotonic; or a term is 0), 5 roundings
// remain: γ_5 < 1.12e-15, the bound takes 1.2e-15. Every nonzero difference
// must lie in [1e-80, 1e80] (no product under- or overflows); else kUnknown.
// A zero permanent means a zero factor in every monomial: the sign is 0
// exactly (a rounded difference is 0 only when its terms are equal).
int det_sign(const Vec3& u1, const Vec3& u0, const Vec3& v1, const Vec3& v0, const Vec3& w1, const Vec3& w0) {
  const double u[3] = {u1[0] - u0[0], u1[1] - u0[1], u1[2] - u0[2]}, v[3] = {v1[0] - v0[0], v1[1] - v0[1], v1[2] - v0[2]},
               w[3] = {w1[0] - w0[0], w1[1] - w0[1], w1[2] - w0[2]};
  const Vec3* terms[3][2] = {{&u1, &u0}, {&v1, &v0}, {&w1, &w0}};
  const double* diffs[3] = {u, v, w};
  bool exact = true;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const double a = std::fabs(diffs[j][i]), x = (*terms[j][0])[i], y = (*terms[j][1])[i];
      if (a != 0 && !(a >= 1e-80 && a <= 1e80)) return kUnknown;
      exact = exact && (a < std::min(std::fabs(x), std::fabs(y)) || x == 0 || y == 0);
    }
  const double m0 = v[1] * w[2] - v[2] * w[1], m1 = v[2] * w[0] - v[0] * w[2], m2 = v[0] * w[1] - v[1] * w[0];
  const double det = u[0] * m0 + u[1] * m1 + u[2] * m2;
  const double a0 = std::fabs(v[1] * w[2]) + std::fabs(v[2] * w[1]), a1 = std::fabs(v[2] * w[0]) + std::fabs(v[0] * w[2]),
               a2 = std::fabs(v[0] * w[1]) + std::fabs(v[1] * w[0]);
  const double perm = std::fabs(u[0]) * a0 + std::fabs(u[1]) * a1 + std::fabs(u[2]) * a2;
  if (perm == 0) return 0;
  const double bound = (exact ? 1.2e-15 : 3e-15) * perm;
  return det > bound ? 1 : det < -bound ? -1 : kUnknown;
}

// The positions (in list L) of the triangles of n leaves, each triangle once
// (a source may be listed in several of them); with `cells` (per leaf, a
// cell of its grid or Located::kNoCell), only the cell's list of a leaf that
// has one.
void gather(const IndexData& D, const TriList& L, const std::uint32_t* leaves, const std::uint32_t* cells, std::size_t n,
            std::vector<std::uint32_t>& pos) {
  constexpr std::uint32_t kNoCell = 0xffffffffu;
  pos.clear();
  for (std::size_t k = 0; k < n; ++k) {
    if (cells && cells[k] != kNoCell) {
      const IndexData::Cell& c = D.cells[cells[k]];
      pos.insert(pos.end(), D.cell_pos.begin() + c.begin, D.cell_pos.begin() + c.end);
      continue;
    }
    for (std::uint32_t i = L.begin[leaves[k]]; i < L.begin[leaves[k] + 1]; ++i) pos.push_back(i);
  }
  if (n < 2) return;
  std::sort(pos.begin(), pos.end(), [&](std::uint32_t a, std::uint32_t b) { return L.ids[a] < L.ids[b]; });
  pos.erase(std::unique(pos.begin(), pos.end(), [&](std::uint32_t a, std::uint32_t b) { return L.ids[a] == L.ids[b]; }),
            pos.end());
}

// Parity of the crossings of {p + t d, t > 0} with the surface, or nothing
// when the ray meets an edge, a vertex or a triangle's plane. Precondition: p
// is not on the surface.
std::optional<bool> ray_parity(const IndexData& D, const RVec3& p, const IV3& pbox, const IVec3& dir,
                               std::size_t& exact_tests) {
  const RVec3 d{Rational(static_cast<double>(dir[0])), Rational(static_cast<double>(dir[1])),
                Rational(static_cast<double>(dir[2]))};
  const IV3 di{I(static_cast<double>(dir[0])), I(static_cast<double>(dir[1])), I(static_cast<double>(dir[2]))};
  const IV3& o = D.apex_box;
  const TriList L = solid_list(D);
  const bool from_apex = p == D.apex_exact;  // then only t > 0 matters (O is on no triangle)
  std::vector<std::uint32_t> leaves, pos;
  for_ray_leaves(D, vec::sub(pbox, o), di, [&](std::uint32_t leaf) {
    leaves.push_back(leaf);
    return false;
  }, from_apex);
  gather(D, L, leaves.data(), nullptr, leaves.size(), pos);
  bool odd = false;
  for (std::uint32_t i : pos) {
    const Tri& t = L.corners[L.ids[i]];
    const auto v = line_values(vec::sub(D.box[t[0]], pbox), vec::sub(D.box[t[1]], pbox), vec::sub(D.box[t[2]], pbox), di);
    const Meet m = classify(sign_of(v.k), sign_of(v.nd), kUnknown, {sign_of(v.e[0]), sign_of(v.e[1]), sign_of(v.e[2])});
    if (m.kind == Cross::none || (m.t0 != kUnknown && m.t0 < 0)) continue;
    if (m.kind == Cross::proper && m.t0 == 1) {
      odd = !odd;
      continue;
    }
    ++exact_tests;
    const ExactMeet e = exact_meet(rel_exact(D, t[0], p), rel_exact(D, t[1], p), rel_exact(D, t[2], p), d);
    if (e.kind == Cross::none || e.t1 <= 0) continue;
    if (e.kind != Cross::proper) return std::nullopt;
    odd = !odd;
  }
  return odd;
}

Side general_side(const IndexData& D, const RVec3& p, const IV3& pbox, std::size_t& exact_tests) {
  for (int i = 0; i < 256; ++i)
    if (auto odd = ray_parity(D, p, pbox, fallback_direction(i), exact_tests)) return *odd ? Side::inside : Side::outside;
  throw InternalError("internal: no non-degenerate ray direction found for a point");
}

}  // namespace

namespace query_detail {

// Where P is (stage one of a query): see locate().
struct Located {
  static constexpr std::uint32_t kNoCell = 0xffffffffu;
  static constexpr std::uint32_t kMax = 8;  // leaves kept (P on a tree ray: usually 6)
  bool valid = false;  // computed (else side_protected locates P itself)
  std::uint32_t first = 0, nleaves = 0, cell = kNoCell;
  // The first min(nleaves, kMax) leaves and their cells holding P's direction.
  std::array<std::uint32_t, kMax> leaf, cells;
};

// The grid cell of `leaf` holding the direction of cone coordinates c, or kNoCell.
std::uint32_t cell_of(const IndexData& D, std::uint32_t leaf, const Coords<double>* c) {
  if (!c || !D.by_source || D.grid_g[leaf] == 0) return Located::kNoCell;
  const int g = D.grid_g[leaf];
  const double S = (*c)[0] + (*c)[1] + (*c)[2];  // > 0 for q ≠ 0 (the grid needs it)
  if (!(S > 0)) return Located::kNoCell;
  return D.grid_first[leaf] + static_cast<std::uint32_t>(grid_cell((*c)[0] / S, g) * g + grid_cell((*c)[1] / S, g));
}

// P's leaves, found on the flat tree from q = P − O (q_box its enclosure):
// the first and their count, the first kMax with their grid cells (`cell`:
// the first's, when P has one leaf). `leaves` (if given) gets every leaf.
Located locate(const IndexData& D, const std::array<double, 3>& q, const IV3& q_box, std::vector<std::uint32_t>* leaves) {
  Located l;
  l.valid = true;
  if (leaves) leaves->clear();
  for_point_leaves(D, q, q_box, [&](std::uint32_t leaf, const Coords<double>* c) {
    if (l.nleaves < Located::kMax) l.leaf[l.nleaves] = leaf, l.cells[l.nleaves] = cell_of(D, leaf, c);
    if (l.nleaves++ == 0) l.first = leaf;
    if (leaves) leaves->push_back(leaf);
    return false;
  });
  if (l.nleaves == 1) l.cell = l.cells[0];
  return l;
}

}  // namespace query_detail

namespace {

// The steps of the prefetching in sides(): P's leaf and cell, a few points
// ahead (only where side_protected would use them: an undeformed model, P a
// finite point other than O), then the cell's list, then its first terms.
Located locate_ahead(const IndexData& D, const Vec3& p) {
  if (D.deformed || !D.apex_double || p == D.apex || !std::isfinite(p[0]) || !std::isfinite(p[1]) ||
      !std::isfinite(p[2]) || outside_bbox(D, p))
    return {};
  const Located l = locate(D, {p[0] - D.apex[0], p[1] - D.apex[1], p[2] - D.apex[2]}, D.apex_box, nullptr);
  if (l.nleaves == 1 && D.by_source) __builtin_prefetch(&D.leaf_r2[l.first]);
  if (l.cell != Located::kNoCell) __builtin_prefetch(&D.cells[l.cell]);
  return l;
}

void prefetch_cell_list(const IndexData& D, const Located& l) {
  if (l.cell != Located::kNoCell) __builtin_prefetch(&D.cell_pos[D.cells[l.cell].begin]);
}

void prefetch_terms(const IndexData& D, const Located& l) {
  if (l.cell == Located::kNoCell) return;
  const IndexData::Cell& c = D.cells[l.cell];
  for (std::uint32_t j = c.begin; j < c.end && j < c.begin + 4; ++j) {
    const char* f = reinterpret_cast<const char*>(&D.src_fast[D.cell_pos[j]]);
    for (std::size_t b = 0; b < sizeof(FastTerms); b += 64) __builtin_prefetch(f + b);
  }
}

}  // namespace

SolidQuery::SolidQuery(const QueryIndex& index) : index_(&index) {
  const IndexData& D = index.data();
  const Model& M = *D.model;
  if (odd_edges(M.triangles) > 0) {
    const auto loops = holes(M);
    throw InputError("model", "not closed, point in solid needs a closed surface: " + describe_loops(loops) +
                                  (loops.empty() ? " (edges with an odd number of triangles)" : ""));
  }
  if (!D.apex_triangles.empty()) {
    apex_side_ = Side::on_surface;
    return;
  }
  CGAL::Protect_FPU_rounding<true> guard;
  std::size_t n = 0;
  apex_side_ = general_side(D, D.apex_exact, D.apex_box, n);
}

Side SolidQuery::side(const Vec3& p) const {
  CGAL::Protect_FPU_rounding<true> guard;
  SolidCounters n;
  const Side s = side_protected(p, n);
  add(n);
  return s;
}

void SolidQuery::add(const SolidCounters& n) const {
  queries_ += n.queries;
  outward_ += n.outward;
  inward_ += n.inward;
  fallback_ += n.fallback;
  exact_ += n.exact_tests;
  near_ += n.near_filter;
}

std::vector<Side> SolidQuery::sides(const std::vector<Vec3>& points, int threads) const {
  std::vector<Side> out(points.size());
  const std::size_t nt = static_cast<std::size_t>(std::max(1, threads));
  const IndexData& D = index_->data();
  // A query's error (a non-finite point) is thrown here, after the join.
  std::vector<std::exception_ptr> error(nt);
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < nt; ++w)
    pool.emplace_back([&, w]() {
      CGAL::Protect_FPU_rounding<true> guard;
      SolidCounters n;  // counted per thread, added once
      const std::size_t lo = w * points.size() / nt, hi = (w + 1) * points.size() / nt;
      // A query is a chain of dependent loads (leaf bounds, grid cell, its
      // list, the triangles' terms) that miss the cache on scattered points:
      // the leaf of a point kAhead ahead is found (on the small flat tree)
      // and what its query reads is prefetched in steps, so that the loads of
      // several queries overlap. Answers are those of side().
      constexpr std::size_t kAhead = 8;
      std::array<Located, kAhead> ring;
      auto stage = [&](std::size_t i) {
        if (i < hi) ring[i % kAhead] = locate_ahead(D, points[i]);
      };
      try {
        for (std::size_t i = lo; i < std::min(hi, lo + kAhead); ++i) stage(i);
        for (std::size_t i = lo; i < hi; ++i) {
          if (i + kAhead / 2 < hi) prefetch_cell_list(D, ring[(i + kAhead / 2) % kAhead]);
          if (i + 2 < hi) prefetch_terms(D, ring[(i + 2) % kAhead]);
          const Located l = ring[i % kAhead];
          stage(i + kAhead);
          out[i] = side_protected(points[i], n, &l);
        }
      } catch (...) {
        error[w] = std::current_exception();
      }
      add(n);
    });
  for (auto& t : pool) t.join();
  for (const auto& e : error)
    if (e) std::rethrow_exception(e);
  return out;
}

SolidCounters SolidQuery::counters() const { return {queries_, outward_, inward_, fallback_, exact_, near_}; }

Side SolidQuery::side_protected(const Vec3& p, SolidCounters& n_, const Located* pre) const {
  const IndexData& D = index_->data();
  ++n_.queries;
  if (D.apex_double && p == D.apex) return apex_side_;
  for (double x : p)
    if (!std::isfinite(x)) throw UsageError("query point is not finite");
  if (outside_bbox(D, p)) {
    ++n_.outward;
    return Side::outside;
  }
  const IV3 pbox = to_box(p), &o = D.apex_box;
  const IV3 q = vec::sub(pbox, o);
  std::optional<RVec3> pe, qe;  // exact P and P − O, made on first need
  bool on = false, in_bad = false, out_bad = false, in_odd = false, out_odd = false;
  std::size_t exact_tests = 0, near_tests = 0;
  // q in double (rounded; the fast bounds account for it).
  const std::array<double, 3> qd{p[0] - D.apex[0], p[1] - D.apex[1], p[2] - D.apex[2]};
  const double qs = std::fabs(qd[0]) + std::fabs(qd[1]) + std::fabs(qd[2]);
  const double u16 = 16 * std::ldexp(1.0, -53);
  auto dot = [&](const double* c) { return c[0] * qd[0] + c[1] * qd[1] + c[2] * qd[2]; };
  const TriList L = solid_list(D);
  // Exact signs met: 1 P is on the triangle, 0 it is not (the parities and
  // flags updated), -1 undecided (a sign still open, or the line in its plane).
  auto settle = [&](const Meet& m) {
    if (m.kind == Cross::none || (m.t0 != kUnknown && m.t0 <= 0)) return 0;
    if ((m.kind != Cross::proper && m.kind != Cross::boundary) || m.t1 == kUnknown) return -1;
    if (m.t1 == 0) return 1;  // P in the plane, on the closed triangle
    if (m.kind == Cross::proper) (m.t1 < 0 ? in_odd : out_odd) ^= true;
    else (m.t1 < 0 ? in_bad : out_bad) = true;
    return 0;
  };
  // Tests the triangle at position i; true when P is on it.
  auto test = [&](std::uint32_t i) {
    const std::uint32_t tri = L.ids[i];
    // The signs of k, nd, nd − k and the e_i; kUnknown until known exactly.
    int sk = kUnknown, snd = kUnknown, sp = kUnknown;
    std::array<int, 3> se{kUnknown, kUnknown, kUnknown};
    const bool doubles = D.by_source && D.apex_double;  // corners, O and P are doubles
    if (D.apex_double) {  // Stage 1: doubles with static-style bounds (q̂ = fl(p − O) needs O a double).
      const FastTerms& F = L.fast[i];
      sk = F.sk;  // exact
      // The edge signs first: two opposite ones mean no meet (most candidates).
      const int e0 = fast_sign(dot(F.m[0]), F.Rm[0] * qs), e1 = fast_sign(dot(F.m[1]), F.Rm[1] * qs);
      if (e0 * e1 == -1) return false;
      const int e2 = fast_sign(dot(F.m[2]), F.Rm[2] * qs);
      if (e2 * e0 == -1 || e2 * e1 == -1) return false;
      const double nd = dot(F.n), bnd = F.Rn * qs;
      const double pv = nd - F.k, bp = 1.01 * (bnd + F.Rk) + u16 * std::fabs(nd);
      snd = fast_sign(nd, bnd), sp = fast_sign(pv, bp);
      se = {e0, e1, e2};
      const int r = settle(classify(sk, snd, sp, se));
      if (r >= 0) return r == 1;
      if (doubles) {
        const Tri& t = L.corners[tri];
        if (p == D.src_points[t[0]] || p == D.src_points[t[1]] || p == D.src_points[t[2]]) {  // P is a corner
          ++near_tests;
          return true;
        }
      }
    }
    {  // Stage 2: intervals, for the signs still open.
      const ApexTerms& T = L.terms[tri];
      if (sk == kUnknown) sk = sign_of(T.k);
      if (snd == kUnknown || sp == kUnknown) {
        const I nd = vec::dot(T.n, q);
        if (snd == kUnknown) snd = sign_of(nd);
        if (sp == kUnknown) sp = sign_of(nd - T.k);
      }
      for (int e = 0; e < 3; ++e)
        if (se[e] == kUnknown) se[e] = sign_of(vec::dot(q, T.m[e]));
      const int r = settle(classify(sk, snd, sp, se));
      if (r >= 0) return r == 1;
    }
    if (doubles) {
      // Stage 2b: the signs still open, on the input doubles near P
      // (det_sign: errors of the size of the source, not of |P − O|).
      const Vec3* xyz = D.src_points.data();
      const Tri& t = L.corners[tri];
      const Vec3 &a = xyz[t[0]], &b = xyz[t[1]], &c = xyz[t[2]];
      if (sp == kUnknown) sp = det_sign(b, a, c, a, p, a);  // n·(P − a)
      if (snd == kUnknown) snd = det_sign(b, a, c, a, p, D.apex);  // n·(P − O)
      for (int e = 0; e < 3; ++e)  // (P − O)·(V_e × V_e+1) = ((V_e − P) × (V_e+1 − P))·(P − O)
        if (se[e] == kUnknown) se[e] = det_sign(xyz[t[e]], p, xyz[t[(e + 1) % 3]], p, p, D.apex);
      int r = settle(classify(sk, snd, sp, se));
      if (r >= 0) {
        ++near_tests;
        return r == 1;
      }
      // Stage 3: exact signs on the doubles (Mpzf), for those still open.
      ++exact_tests;
      r = settle(double_corner_meet(D, t, p, sk, snd, sp, se));
      if (r >= 0) return r == 1;
    } else {
      ++exact_tests;
    }
    if (!pe) {
      pe = to_rational(p);
      qe = vec::sub(*pe, D.apex_exact);
    }
    const Tri& t = L.corners[tri];
    const ExactMeet e = exact_meet(rel_exact(D, t[0], D.apex_exact), rel_exact(D, t[1], D.apex_exact),
                                   rel_exact(D, t[2], D.apex_exact), *qe);
    if (e.kind == Cross::none || e.t1 <= 0) return false;
    if (e.t0 <= 1 && e.t1 >= 1) return true;
    if (e.kind == Cross::proper) {
      (e.t0 < 1 ? in_odd : out_odd) ^= true;
    } else {
      if (e.t0 < 1) in_bad = true;
      if (e.t1 > 1) out_bad = true;
    }
    return false;
  };
  // The leaves holding P: usually one; on a tree ray or face several, which
  // may list the same source (then listed in `leaves`).
  thread_local std::vector<std::uint32_t> leaves, pos;
  Located loc = pre && pre->valid ? *pre : locate(D, qd, q, nullptr);
  if (loc.nleaves > Located::kMax) loc = locate(D, qd, q, &leaves);  // every leaf, whole
  const std::uint32_t first = loc.first, nleaves = loc.nleaves;
  const std::uint32_t* lv = nleaves <= Located::kMax ? loc.leaf.data() : leaves.data();
  // Radial bounds [lo, hi] of |X − O|² over the pieces that may hold P: P
  // beyond all of them, nothing beyond P: outside; P nearer than all, nothing
  // on O→P: the status of O. |q|² in double is within a relative 1e-15 of the
  // true one (the bounds allow 1e-10).
  const double qq = qd[0] * qd[0] + qd[1] * qd[1] + qd[2] * qd[2];
  Side decided = Side::outside;
  auto radial = [&](double lo, double hi) {
    if (qq > hi) {
      ++n_.outward;
      decided = Side::outside;
      return true;
    }
    if (qq < lo && apex_side_ != Side::on_surface) {
      ++n_.inward;
      decided = apex_side_;
      return true;
    }
    return false;
  };
  if (nleaves > 0 && D.by_source && D.apex_double) {  // over every piece of P's leaves
    double lo = D.leaf_r2[first][0], hi = D.leaf_r2[first][1];
    for (std::uint32_t k = 1; k < nleaves; ++k) lo = std::min(lo, D.leaf_r2[lv[k]][0]), hi = std::max(hi, D.leaf_r2[lv[k]][1]);
    if (radial(lo, hi)) return decided;
  }
  if (loc.cell != Located::kNoCell) {  // the sources whose shadow box may hold P's direction
    const IndexData::Cell& cell = D.cells[loc.cell];
    if (radial(cell.r2[0], cell.r2[1])) return decided;
    // By decreasing distance: once the entries are nearer than P, the ray
    // beyond P is complete; unless it met the surface degenerately (then O→P
    // decides, and needs every entry).
    for (std::uint32_t j = cell.begin; j < cell.end && !on && (out_bad || D.cell_r2hi[j] >= qq); ++j)
      on = test(D.cell_pos[j]);
  } else if (nleaves == 1) {
    for (std::uint32_t i = L.begin[first]; i < L.begin[first + 1] && !on; ++i) on = test(i);
  } else if (nleaves > 1) {
    // P on a face or ray of the tree: in each leaf, the cell holding P's
    // direction (the line O P has one direction), each source once.
    const bool cells = nleaves <= Located::kMax;
    if (cells && D.by_source && D.apex_double) {  // the radial bounds over those cells (and whole leaves)
      double lo = HUGE_VAL, hi = 0;
      for (std::uint32_t k = 0; k < nleaves; ++k) {
        const double* r = loc.cells[k] != Located::kNoCell ? D.cells[loc.cells[k]].r2 : D.leaf_r2[lv[k]].data();
        lo = std::min(lo, r[0]), hi = std::max(hi, r[1]);
      }
      if (radial(lo, hi)) return decided;
    }
    gather(D, L, lv, cells ? loc.cells.data() : nullptr, nleaves, pos);
    for (std::size_t j = 0; j < pos.size() && !on; ++j) on = test(pos[j]);
  }
  n_.exact_tests += exact_tests;
  n_.near_filter += near_tests;
  if (on) return Side::on_surface;
  if (!out_bad) {
    ++n_.outward;
    return out_odd ? Side::inside : Side::outside;
  }
  if (!in_bad && apex_side_ != Side::on_surface) {
    ++n_.inward;
    return flip(apex_side_, in_odd);
  }
  ++n_.fallback;
  if (!pe) pe = to_rational(p);
  std::size_t n = 0;
  const Side s = general_side(D, *pe, pbox, n);
  n_.exact_tests += n;
  return s;
}

}  // namespace tetratree
