#include "tetratree/query/layers.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "line_triangle.h"
#include "tetratree/error.h"

namespace tetratree {

using namespace query_detail;

namespace {

RVec3 centroid(const IndexData& D, std::uint32_t tri) {
  const Tri& t = D.model->triangles[tri];
  const Rational third(1, 3);
  RVec3 g;
  for (int k = 0; k < 3; ++k)
    g[k] = third * (D.model->exact_points[t[0]][k] + D.model->exact_points[t[1]][k] + D.model->exact_points[t[2]][k]);
  return g;
}

// Distinct places where {O + t q : 0 < t < t_max} meets the surface (t_max =
// 1, or none for the whole ray), skipping triangle `skip`.
int meets(const IndexData& D, const RVec3& qe, bool to_one, std::uint32_t skip) {
  const IV3 q = to_box(qe);
  const IV3 zero{I(0), I(0), I(0)};
  std::vector<std::pair<Rational, Rational>> spans;
  for_ray_leaves(D, q, zero, [&](std::uint32_t leaf) {
    for (std::uint32_t i = D.leaf_begin[leaf]; i < D.leaf_begin[leaf + 1]; ++i) {
      const std::uint32_t tri = D.leaf_tris[i];
      if (tri == skip) continue;
      const ApexTerms& T = D.terms[tri];
      const I nd = vec::dot(T.n, q);
      const Meet m = classify(sign_of(T.k), sign_of(nd), sign_of(nd - T.k),
                              {sign_of(vec::dot(q, T.m[0])), sign_of(vec::dot(q, T.m[1])), sign_of(vec::dot(q, T.m[2]))});
      if (m.kind == Cross::none || (m.t0 != kUnknown && m.t0 <= 0)) continue;
      if (to_one && m.kind != Cross::unknown && m.kind != Cross::coplanar && m.t1 != kUnknown && m.t1 >= 0) continue;
      const Tri& t = D.model->triangles[tri];
      const ExactMeet e = exact_meet(rel_exact(D, t[0], D.apex_exact), rel_exact(D, t[1], D.apex_exact),
                                     rel_exact(D, t[2], D.apex_exact), qe);
      if (e.kind == Cross::none || e.t1 <= 0 || (to_one && e.t0 >= 1)) continue;
      spans.emplace_back(e.t0, e.t1);
    }
    return false;
  });
  std::sort(spans.begin(), spans.end());
  int n = 0;
  std::optional<Rational> end;
  for (const auto& [a, b] : spans) {
    if (!end || a > *end) {
      ++n;
      end = b;
    } else if (b > *end) {
      end = b;
    }
  }
  return n;
}

// Shadow of a triangle from O: s·(X − O)·m_i >= 0 for its three edge planes
// (s = sign of det(A, B, C)); 0 when seen edge-on.
struct Shadow {
  int s = 0;
  std::array<RVec3, 3> m, v;  // edge-plane normals and vertices, relative to O
  std::array<IV3, 3> mi, vi;  // their interval enclosures (callers hold the rounding mode)
};

Shadow shadow(const IndexData& D, std::uint32_t tri) {
  const Tri& t = D.model->triangles[tri];
  Shadow sh;
  for (int i = 0; i < 3; ++i) sh.v[i] = rel_exact(D, t[i], D.apex_exact);
  for (int i = 0; i < 3; ++i) sh.m[i] = vec::cross(sh.v[i], sh.v[(i + 1) % 3]);
  sh.s = sign_of(vec::dot(sh.v[2], sh.m[0]));
  for (int i = 0; i < 3; ++i) sh.vi[i] = vec::sub(D.box[t[i]], D.apex_box);
  for (int i = 0; i < 3; ++i) sh.mi[i] = vec::cross(sh.vi[i], sh.vi[(i + 1) % 3]);
  return sh;
}

// Whether some edge plane of `a` weakly separates b's vertices from a's
// shadow (signs on intervals, exact where an interval holds 0).
bool separated_by(const Shadow& a, const Shadow& b) {
  for (int i = 0; i < 3; ++i) {
    bool all = true;
    for (int j = 0; j < 3 && all; ++j) {
      int sg = sign_of(vec::dot(b.vi[j], a.mi[i]));
      if (sg == kUnknown) sg = sign_of(vec::dot(b.v[j], a.m[i]));
      all = a.s * sg <= 0;
    }
    if (all) return true;
  }
  return false;
}

// The pairs of shadows (indices into sh, i < j) that may overlap: a sweep over
// enclosing boxes in a central projection X ↦ (X·e1, X·e2) / X·d with X·d > 0
// on every vertex (certified on intervals; when it is not, every pair).
std::vector<std::pair<std::size_t, std::size_t>> candidate_pairs(const std::vector<Shadow>& sh) {
  std::vector<std::size_t> live;
  for (std::size_t i = 0; i < sh.size(); ++i)
    if (sh[i].s != 0) live.push_back(i);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  auto all_pairs = [&]() {
    for (std::size_t a = 0; a < live.size(); ++a)
      for (std::size_t b = a + 1; b < live.size(); ++b) out.push_back({live[a], live[b]});
    return out;
  };
  Vec3 d{0, 0, 0};
  for (std::size_t i : live)
    for (const IV3& x : sh[i].vi) {
      const Vec3 c{x[0].inf() + 0.5 * (x[0].sup() - x[0].inf()), x[1].inf() + 0.5 * (x[1].sup() - x[1].inf()),
                   x[2].inf() + 0.5 * (x[2].sup() - x[2].inf())};
      const double n = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
      if (!(n > 0) || !std::isfinite(n)) return all_pairs();
      for (int k = 0; k < 3; ++k) d[k] += c[k] / n;
    }
  const int ax = std::fabs(d[0]) <= std::fabs(d[1]) && std::fabs(d[0]) <= std::fabs(d[2]) ? 0 : std::fabs(d[1]) <= std::fabs(d[2]) ? 1 : 2;
  Vec3 e1{0, 0, 0};
  e1[ax] = 1;
  const Vec3 e2 = vec::cross(d, e1), e3 = vec::cross(e2, d);
  const IV3 D3 = to_box(d), E2 = to_box(e2), E3 = to_box(e3);
  struct Box {
    double lo[2], hi[2];
    std::size_t i;
  };
  std::vector<Box> boxes;
  for (std::size_t i : live) {
    Box b{{HUGE_VAL, HUGE_VAL}, {-HUGE_VAL, -HUGE_VAL}, i};
    for (const IV3& x : sh[i].vi) {
      const I den = vec::dot(x, D3);
      if (!(den.inf() > 0)) return all_pairs();
      const I u = vec::dot(x, E2) / den, w = vec::dot(x, E3) / den;
      b.lo[0] = std::min(b.lo[0], u.inf()), b.hi[0] = std::max(b.hi[0], u.sup());
      b.lo[1] = std::min(b.lo[1], w.inf()), b.hi[1] = std::max(b.hi[1], w.sup());
    }
    boxes.push_back(b);
  }
  std::sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) { return a.lo[0] < b.lo[0]; });
  for (std::size_t a = 0; a < boxes.size(); ++a)
    for (std::size_t b = a + 1; b < boxes.size() && boxes[b].lo[0] <= boxes[a].hi[0]; ++b)
      if (boxes[b].lo[1] <= boxes[a].hi[1] && boxes[a].lo[1] <= boxes[b].hi[1])
        out.push_back({std::min(boxes[a].i, boxes[b].i), std::max(boxes[a].i, boxes[b].i)});
  return out;
}

// A convex polygon (on some plane) clipped by a's closed shadow: its three
// half-spaces s·(X − O)·m_i >= 0 (planes through O).
std::vector<RVec3> clip_to_shadow(std::vector<RVec3> poly, const Shadow& a) {
  for (int i = 0; i < 3; ++i) {
    std::vector<RVec3> next;
    for (std::size_t j = 0; j < poly.size(); ++j) {
      const RVec3 &p = poly[j], &r = poly[(j + 1) % poly.size()];
      const Rational fp = a.s * vec::dot(p, a.m[i]), fr = a.s * vec::dot(r, a.m[i]);
      if (fp >= 0) next.push_back(p);
      if ((fp > 0 && fr < 0) || (fp < 0 && fr > 0)) {
        const Rational w = fp / (fp - fr);
        next.push_back({p[0] + w * (r[0] - p[0]), p[1] + w * (r[1] - p[1]), p[2] + w * (r[2] - p[2])});
      }
    }
    poly = std::move(next);
  }
  return poly;
}

// Whether a convex polygon has positive area (its vector area is not zero).
bool positive_area(const std::vector<RVec3>& poly) {
  if (poly.size() < 3) return false;
  RVec3 a{Rational(0), Rational(0), Rational(0)};
  for (std::size_t i = 0; i < poly.size(); ++i) a = vec::add(a, vec::cross(poly[i], poly[(i + 1) % poly.size()]));
  return !vec::is_zero(a);
}

using Adjacency = std::vector<std::vector<std::size_t>>;  // sorted neighbours
bool adjacent(const Adjacency& g, std::size_t a, std::size_t b) { return std::binary_search(g[a].begin(), g[a].end(), b); }

// The largest number of shadows with a common interior point, over the sets
// that contain `size` shadows whose common part (kept as the polygon `part`
// on the first one's plane: every ray from O through it meets that triangle)
// has positive area and grow by shadows from `cand` (each overlapping every
// one so far, pair by pair). Branch and bound as in maximum-clique search: a
// greedy colouring of the candidates' overlap graph bounds how many of them
// can join (mutually overlapping shadows need distinct colours), and a set
// that cannot beat `best` is not grown.
void deepest(const std::vector<Shadow>& sh, const Adjacency& overlap, const std::vector<RVec3>& part, int size,
             std::vector<std::size_t> cand, int& best) {
  best = std::max(best, size);
  // Colour classes, then the candidates in colour order with their colours.
  std::vector<std::vector<std::size_t>> classes;
  for (std::size_t v : cand) {
    std::size_t c = 0;
    for (; c < classes.size(); ++c) {
      bool free = true;
      for (std::size_t w : classes[c])
        if (adjacent(overlap, v, w)) {
          free = false;
          break;
        }
      if (free) break;
    }
    if (c == classes.size()) classes.emplace_back();
    classes[c].push_back(v);
  }
  std::vector<int> colour;
  cand.clear();
  for (std::size_t c = 0; c < classes.size(); ++c)
    for (std::size_t v : classes[c]) {
      cand.push_back(v);
      colour.push_back(static_cast<int>(c) + 1);
    }
  while (!cand.empty()) {
    if (size + colour.back() <= best) return;
    const std::size_t v = cand.back();
    cand.pop_back();
    colour.pop_back();
    const std::vector<RVec3> next = clip_to_shadow(part, sh[v]);
    if (!positive_area(next)) continue;
    std::vector<std::size_t> rest;
    for (std::size_t w : cand)
      if (adjacent(overlap, v, w)) rest.push_back(w);
    deepest(sh, overlap, next, size + 1, std::move(rest), best);
  }
}

template <class F>
void parallel_for(std::size_t n, int threads, F f) {
  const std::size_t nt = static_cast<std::size_t>(std::max(1, threads));
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < nt; ++w)
    pool.emplace_back([&, w]() {
      CGAL::Protect_FPU_rounding<true> guard;
      for (std::size_t i = w; i < n; i += nt) f(i);
    });
  for (auto& t : pool) t.join();
}

}  // namespace

std::vector<int> triangle_layers(const QueryIndex& index, int threads) {
  const IndexData& D = index.data();
  std::vector<int> out(D.model->triangles.size(), 0);
  parallel_for(out.size(), threads, [&](std::size_t t) {
    const std::uint32_t tri = static_cast<std::uint32_t>(t);
    out[t] = meets(D, vec::sub(centroid(D, tri), D.apex_exact), true, tri);
  });
  return out;
}

std::vector<int> triangle_layers(const Model& model, int threads) {
  return triangle_layers(QueryIndex(model), threads);
}

LayerReport layers(const QueryIndex& index, int threads) {
  const IndexData& D = index.data();
  LayerReport rep;
  rep.triangle_layer = triangle_layers(index, threads);
  const std::size_t L = D.leaf_key.size();
  std::vector<int> leaf_layers(L, 0);
  std::vector<Concavity> conc(L);
  parallel_for(L, threads, [&](std::size_t leaf) {
    const std::uint32_t b = D.leaf_begin[leaf], e = D.leaf_begin[leaf + 1];
    std::vector<Shadow> sh;
    for (std::uint32_t i = b; i < e; ++i) sh.push_back(shadow(D, D.leaf_tris[i]));
    // Overlap pair by pair (exact: two triangles' shadows have disjoint
    // interiors iff an edge plane of one weakly separates them), then the
    // deepest common part of mutually overlapping shadows.
    const std::size_t m = e - b;
    Adjacency overlap(m);
    std::vector<bool> involved(m, false);
    for (const auto& [i, j] : candidate_pairs(sh)) {
      if (separated_by(sh[i], sh[j]) || separated_by(sh[j], sh[i])) continue;
      overlap[i].push_back(j);
      overlap[j].push_back(i);
      involved[i] = involved[j] = true;
    }
    for (auto& n : overlap) std::sort(n.begin(), n.end());
    int best = 0;
    for (std::size_t i = 0; i < m; ++i) {
      if (sh[i].s == 0) continue;
      std::vector<std::size_t> cand;
      for (std::size_t j : overlap[i])
        if (j > i) cand.push_back(j);
      if (1 + static_cast<int>(cand.size()) <= best) continue;
      deepest(sh, overlap, std::vector<RVec3>(sh[i].v.begin(), sh[i].v.end()), 1, std::move(cand), best);
    }
    leaf_layers[leaf] = best;
    Concavity& c = conc[leaf];
    c.leaf = D.leaf_key[leaf];
    c.layers = best;
    c.box = {Vec3{HUGE_VAL, HUGE_VAL, HUGE_VAL}, Vec3{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}};
    for (std::uint32_t i = b; i < e; ++i) {
      if (!involved[i - b]) continue;
      ++c.triangles;
      for (std::uint32_t v : D.model->triangles[D.leaf_tris[i]])
        for (int k = 0; k < 3; ++k) {
          const double x = rational_to_double(D.model->exact_points[v][k]);
          c.box[0][k] = std::min(c.box[0][k], x);
          c.box[1][k] = std::max(c.box[1][k], x);
        }
    }
  });
  for (std::size_t leaf = 0; leaf < L; ++leaf) {
    rep.leaf_layers.emplace_back(D.leaf_key[leaf], leaf_layers[leaf]);
    rep.max_layers = std::max(rep.max_layers, leaf_layers[leaf]);
    if (leaf_layers[leaf] > 1) rep.concavities.push_back(conc[leaf]);
  }
  rep.star_shaped = rep.concavities.empty();
  return rep;
}

}  // namespace tetratree
