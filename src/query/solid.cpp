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

// The positions (in list L) of the triangles of `leaves`, each triangle once
// (a source may be listed in several of them).
void gather(const TriList& L, const std::vector<std::uint32_t>& leaves, std::vector<std::uint32_t>& pos) {
  pos.clear();
  for (std::uint32_t leaf : leaves)
    for (std::uint32_t i = L.begin[leaf]; i < L.begin[leaf + 1]; ++i) pos.push_back(i);
  if (leaves.size() < 2) return;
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
  gather(L, leaves, pos);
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
  bool valid = false;  // computed (else side_protected locates P itself)
  std::uint32_t first = 0, nleaves = 0, cell = kNoCell;
  Coords<double> fc{0, 0, 0};
  bool has_fc = false;
};

// P's leaves, found on the flat tree from q = P − O (q_box its enclosure):
// the first and their count, the first's cone coordinates, and its grid cell
// when P has one leaf with a grid. `leaves` (if given) gets every leaf.
Located locate(const IndexData& D, const std::array<double, 3>& q, const IV3& q_box, std::vector<std::uint32_t>* leaves) {
  Located l;
  l.valid = true;
  if (leaves) leaves->clear();
  for_point_leaves(D, q, q_box, [&](std::uint32_t leaf, const Coords<double>* c) {
    if (l.nleaves++ == 0) {
      l.first = leaf;
      if (c) l.fc = *c, l.has_fc = true;
    }
    if (leaves) leaves->push_back(leaf);
    return false;
  });
  const int g = l.nleaves == 1 && l.has_fc && D.by_source ? D.grid_g[l.first] : 0;
  const double S = l.fc[0] + l.fc[1] + l.fc[2];  // > 0 for q ≠ 0 (the grid needs it)
  if (g > 0 && S > 0)
    l.cell = D.grid_first[l.first] + static_cast<std::uint32_t>(grid_cell(l.fc[0] / S, g) * g + grid_cell(l.fc[1] / S, g));
  return l;
}

}  // namespace query_detail

namespace {

// The steps of the prefetching in sides(): P's leaf and cell, a few points
// ahead (only where side_protected would use them: an undeformed model, P a
// finite point other than O), then the cell's list, then its first terms.
Located locate_ahead(const IndexData& D, const Vec3& p) {
  if (D.deformed || !D.apex_double || p == D.apex || !std::isfinite(p[0]) || !std::isfinite(p[1]) ||
      !std::isfinite(p[2]))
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

SolidCounters SolidQuery::counters() const { return {queries_, outward_, inward_, fallback_, exact_}; }

Side SolidQuery::side_protected(const Vec3& p, SolidCounters& n_, const Located* pre) const {
  const IndexData& D = index_->data();
  ++n_.queries;
  if (D.apex_double && p == D.apex) return apex_side_;
  for (double x : p)
    if (!std::isfinite(x)) throw UsageError("query point is not finite");
  const IV3 pbox = to_box(p), &o = D.apex_box;
  const IV3 q = vec::sub(pbox, o);
  std::optional<RVec3> pe, qe;  // exact P and P − O, made on first need
  bool on = false, in_bad = false, out_bad = false, in_odd = false, out_odd = false;
  std::size_t exact_tests = 0;
  // q in double (rounded; the fast bounds account for it).
  const std::array<double, 3> qd{p[0] - D.apex[0], p[1] - D.apex[1], p[2] - D.apex[2]};
  const double qs = std::fabs(qd[0]) + std::fabs(qd[1]) + std::fabs(qd[2]);
  const double u16 = 16 * std::ldexp(1.0, -53);
  auto dot = [&](const double* c) { return c[0] * qd[0] + c[1] * qd[1] + c[2] * qd[2]; };
  const TriList L = solid_list(D);
  // Tests the triangle at position i; true when P is on it.
  auto test = [&](std::uint32_t i) {
    const std::uint32_t tri = L.ids[i];
    if (D.apex_double) {  // Stage 1: doubles with static-style bounds (q̂ = fl(p − O) needs O a double).
      const FastTerms& F = L.fast[i];
      // The edge signs first: two opposite ones mean no meet (most candidates).
      const int e0 = fast_sign(dot(F.m[0]), F.Rm[0] * qs), e1 = fast_sign(dot(F.m[1]), F.Rm[1] * qs);
      if (e0 * e1 == -1) return false;
      const int e2 = fast_sign(dot(F.m[2]), F.Rm[2] * qs);
      if (e2 * e0 == -1 || e2 * e1 == -1) return false;
      const double nd = dot(F.n), bnd = F.Rn * qs;
      const double pv = nd - F.k, bp = 1.01 * (bnd + F.Rk) + u16 * std::fabs(nd);
      const Meet m = classify(F.sk, fast_sign(nd, bnd), fast_sign(pv, bp), {e0, e1, e2});
      if (m.kind == Cross::none || (m.t0 != kUnknown && m.t0 <= 0)) return false;
      if (m.kind == Cross::proper && m.t0 == 1 && m.t1 != kUnknown && m.t1 != 0) {
        (m.t1 < 0 ? in_odd : out_odd) ^= true;
        return false;
      }
    }
    // Stage 2: intervals.
    const ApexTerms& T = L.terms[tri];
    const I nd = vec::dot(T.n, q);
    const int sk = sign_of(T.k), snd = sign_of(nd), sp = sign_of(nd - T.k);
    const std::array<int, 3> se{sign_of(vec::dot(q, T.m[0])), sign_of(vec::dot(q, T.m[1])), sign_of(vec::dot(q, T.m[2]))};
    const Meet m = classify(sk, snd, sp, se);
    if (m.kind == Cross::none || (m.t0 != kUnknown && m.t0 <= 0)) return false;
    if (m.kind == Cross::proper && m.t0 == 1 && m.t1 != kUnknown && m.t1 != 0) {
      (m.t1 < 0 ? in_odd : out_odd) ^= true;
      return false;
    }
    ++exact_tests;
    if (D.by_source && D.apex_double) {  // Stage 3: exact signs on the doubles (corners, O and P are doubles).
      for (std::uint32_t v : L.corners[tri])
        if (D.src_points[v] == p) return true;  // P is a corner
      const Meet x = double_corner_meet(D, L.corners[tri], p, L.fast[i].sk, snd, sp, se);
      if (x.kind != Cross::coplanar) {
        if (x.kind == Cross::none || x.t0 <= 0) return false;
        if (x.t1 == 0) return true;
        if (x.kind == Cross::proper) (x.t1 < 0 ? in_odd : out_odd) ^= true;
        else (x.t1 < 0 ? in_bad : out_bad) = true;
        return false;
      }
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
  const Located loc = pre && pre->valid && pre->nleaves == 1 ? *pre : locate(D, qd, q, &leaves);
  const std::uint32_t first = loc.first, nleaves = loc.nleaves;
  if (nleaves > 0 && D.by_source && D.apex_double) {
    // P beyond every piece of its leaves: nothing beyond P, outside; P nearer
    // than every source plane: nothing on O→P, the status of O. |q|² in
    // double is within a relative 1e-15 of the true one (the bounds allow 1e-10).
    const double qq = qd[0] * qd[0] + qd[1] * qd[1] + qd[2] * qd[2];
    double lo = D.leaf_r2[first][0], hi = D.leaf_r2[first][1];
    if (nleaves > 1)
      for (std::uint32_t leaf : leaves) lo = std::min(lo, D.leaf_r2[leaf][0]), hi = std::max(hi, D.leaf_r2[leaf][1]);
    if (qq > hi) {
      ++n_.outward;
      return Side::outside;
    }
    if (qq < lo && apex_side_ != Side::on_surface) {
      ++n_.inward;
      return apex_side_;
    }
  }
  if (loc.cell != Located::kNoCell) {  // the sources whose shadow box may hold P's direction
    const double qq = qd[0] * qd[0] + qd[1] * qd[1] + qd[2] * qd[2];
    const IndexData::Cell& cell = D.cells[loc.cell];
    if (qq > cell.r2[1]) {  // as above, over the sources whose shadow may hold P's direction
      ++n_.outward;
      return Side::outside;
    }
    if (qq < cell.r2[0] && apex_side_ != Side::on_surface) {
      ++n_.inward;
      return apex_side_;
    }
    // By decreasing distance: once the entries are nearer than P, the ray
    // beyond P is complete; unless it met the surface degenerately (then O→P
    // decides, and needs every entry).
    for (std::uint32_t j = cell.begin; j < cell.end && !on && (out_bad || D.cell_r2hi[j] >= qq); ++j)
      on = test(D.cell_pos[j]);
  } else if (nleaves == 1) {
    for (std::uint32_t i = L.begin[first]; i < L.begin[first + 1] && !on; ++i) on = test(i);
  } else if (nleaves > 1) {
    gather(L, leaves, pos);
    for (std::size_t j = 0; j < pos.size() && !on; ++j) on = test(pos[j]);
  }
  n_.exact_tests += exact_tests;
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
