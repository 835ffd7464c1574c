#include "tetratree/query/layers.h"

#include <algorithm>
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
};

Shadow shadow(const IndexData& D, std::uint32_t tri) {
  const Tri& t = D.model->triangles[tri];
  Shadow sh;
  for (int i = 0; i < 3; ++i) sh.v[i] = rel_exact(D, t[i], D.apex_exact);
  for (int i = 0; i < 3; ++i) sh.m[i] = vec::cross(sh.v[i], sh.v[(i + 1) % 3]);
  sh.s = sign_of(vec::dot(sh.v[2], sh.m[0]));
  return sh;
}

// Whether some edge plane of `a` weakly separates b's vertices from a's shadow.
bool separated_by(const Shadow& a, const Shadow& b) {
  for (int i = 0; i < 3; ++i) {
    bool all = true;
    for (int j = 0; j < 3 && all; ++j) all = a.s * sign_of(vec::dot(b.v[j], a.m[i])) <= 0;
    if (all) return true;
  }
  return false;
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

// The largest number of shadows with a common interior point, over the sets
// that contain `size` shadows whose common part (kept as the polygon `part`
// on the first one's plane: every ray from O through it meets that triangle)
// has positive area and grow by shadows from `cand` (each overlapping every
// one so far, pair by pair). Branch and bound: a set that cannot beat `best`
// even with every candidate is not grown.
void deepest(const std::vector<Shadow>& sh, const std::vector<std::vector<bool>>& overlap, const std::vector<RVec3>& part,
             int size, const std::vector<std::size_t>& cand, int& best) {
  best = std::max(best, size);
  for (std::size_t k = 0; k < cand.size(); ++k) {
    if (size + static_cast<int>(cand.size() - k) <= best) return;
    const std::vector<RVec3> next = clip_to_shadow(part, sh[cand[k]]);
    if (!positive_area(next)) continue;
    std::vector<std::size_t> rest;
    for (std::size_t j = k + 1; j < cand.size(); ++j)
      if (overlap[cand[k]][cand[j]]) rest.push_back(cand[j]);
    deepest(sh, overlap, next, size + 1, rest, best);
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
    std::vector<std::vector<bool>> overlap(m, std::vector<bool>(m, false));
    std::vector<bool> involved(m, false);
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = i + 1; j < m; ++j) {
        const Shadow &x = sh[i], &y = sh[j];
        if (x.s == 0 || y.s == 0 || separated_by(x, y) || separated_by(y, x)) continue;
        overlap[i][j] = overlap[j][i] = true;
        involved[i] = involved[j] = true;
      }
    int best = 0;
    for (std::size_t i = 0; i < m; ++i) {
      if (sh[i].s == 0) continue;
      std::vector<std::size_t> cand;
      for (std::size_t j = i + 1; j < m; ++j)
        if (overlap[i][j]) cand.push_back(j);
      deepest(sh, overlap, std::vector<RVec3>(sh[i].v.begin(), sh[i].v.end()), 1, cand, best);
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
