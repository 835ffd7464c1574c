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

// A point inside both shadows: the vertex mean of b clipped by a's half-spaces
// (a convex polygon of positive area when the shadows overlap).
RVec3 overlap_point(const Shadow& a, const Shadow& b) {
  std::vector<RVec3> poly(b.v.begin(), b.v.end());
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
  RVec3 g{Rational(0), Rational(0), Rational(0)};
  for (const RVec3& p : poly) g = vec::add(g, p);
  const Rational inv(1, static_cast<long>(poly.size()));
  for (auto& x : g) x *= inv;
  return g;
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
    int best = 0;
    for (std::uint32_t i = b; i < e; ++i)
      if (sh[i - b].s != 0) best = std::max(best, meets(D, vec::sub(centroid(D, D.leaf_tris[i]), D.apex_exact), false, ~0u));
    std::vector<bool> involved(e - b, false);
    for (std::uint32_t i = b; i < e; ++i)
      for (std::uint32_t j = i + 1; j < e; ++j) {
        const Shadow &x = sh[i - b], &y = sh[j - b];
        if (x.s == 0 || y.s == 0 || separated_by(x, y) || separated_by(y, x)) continue;
        involved[i - b] = involved[j - b] = true;
        best = std::max(best, meets(D, overlap_point(x, y), false, ~0u));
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
