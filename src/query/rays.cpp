#include "tetratree/query/rays.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <CGAL/Mpzf.h>

#include "line_triangle.h"
#include "tetratree/error.h"

namespace tetratree {

using namespace query_detail;

const char* hit_kind_name(HitKind k) {
  switch (k) {
    case HitKind::interior: return "interior";
    case HitKind::boundary: return "boundary";
    case HitKind::in_plane: return "in_plane";
  }
  return "?";
}

namespace {
// t where the ray o + t d meets the plane of the triangle with double
// corners t (given that it crosses it: n·d ≠ 0), exactly.
Rational source_plane_t(const IndexData& D, const Tri& t, const Vec3& o, const Vec3& d) {
  using Z = CGAL::Mpzf;
  using Z3 = std::array<Z, 3>;
  auto rel = [](const Vec3& x, const Vec3& y) { return Z3{Z(x[0]) - Z(y[0]), Z(x[1]) - Z(y[1]), Z(x[2]) - Z(y[2])}; };
  const Vec3 &a = D.src_points[t[0]], &b = D.src_points[t[1]], &c = D.src_points[t[2]];
  const Z3 n = vec::cross(rel(b, a), rel(c, a));
  const Z k = vec::dot(n, rel(a, o)), nd = vec::dot(n, Z3{Z(d[0]), Z(d[1]), Z(d[2])});
  return Rational(k) / Rational(nd);
}

// CGAL 5.5's Mpzf(Gmpz) drops the sign and mishandles 0: from |g|, signed.
CGAL::Mpzf to_mpzf(const CGAL::Gmpz& g) {
  if (g == 0) return CGAL::Mpzf(0);
  const CGAL::Mpzf a(CGAL::abs(g));
  return g < 0 ? -a : a;
}

// A rational point as integers X over one positive L (the lcm of its
// denominators), in Mpzf; relative to the ray origin o: X − o·L.
std::array<CGAL::Mpzf, 4> homogeneous(const RVec3& v, const Vec3& o) {
  using Z = CGAL::Mpzf;
  CGAL::Gmpz L(1);
  for (int i = 0; i < 3; ++i) mpz_lcm(L.mpz(), L.mpz(), v[i].denominator().mpz());
  std::array<Z, 4> out;
  out[3] = to_mpzf(L);
  for (int i = 0; i < 3; ++i) {
    CGAL::Gmpz x;
    mpz_divexact(x.mpz(), L.mpz(), v[i].denominator().mpz());
    out[static_cast<std::size_t>(i)] = to_mpzf(x * v[i].numerator()) - Z(o[i]) * out[3];
  }
  return out;
}

// The exact meet of the ray (o, d doubles) with a triangle of rational
// corners, in ring operations on their homogeneous coordinates (Ã_i = L_i·A_i,
// L_i > 0): e_i' = d·(Ã_i × Ã_i+1), k' = det(Ã_0, Ã_1, Ã_2) and
// nd' = L_2 e_0' + L_0 e_1' + L_1 e_2' have the signs of e_i, k, nd, and
// t* = k'/nd'. nullopt when the ray lies in the triangle's plane.
std::optional<std::pair<Meet, Rational>> homogeneous_meet(const std::array<std::array<CGAL::Mpzf, 4>, 3>& h, const Vec3& d) {
  using Z = CGAL::Mpzf;
  using Z3 = std::array<Z, 3>;
  const Z3 dz{Z(d[0]), Z(d[1]), Z(d[2])};
  Z3 A[3];
  for (int i = 0; i < 3; ++i) A[i] = {h[i][0], h[i][1], h[i][2]};
  const Z3 c01 = vec::cross(A[0], A[1]), c12 = vec::cross(A[1], A[2]), c20 = vec::cross(A[2], A[0]);
  const Z e0 = vec::dot(dz, c01), e1 = vec::dot(dz, c12), e2 = vec::dot(dz, c20);
  const Z k = vec::dot(A[0], c12), nd = h[2][3] * e0 + h[0][3] * e1 + h[1][3] * e2;
  auto sg = [](const Z& z) { return static_cast<int>(z.sign()); };
  const Meet m = classify(sg(k), sg(nd), kUnknown, {sg(e0), sg(e1), sg(e2)});
  if (m.kind == Cross::coplanar) return std::nullopt;
  if (m.kind == Cross::none || m.t0 < 0) return std::make_pair(m, Rational(0));
  return std::make_pair(m, m.t0 == 0 ? Rational(0) : Rational(k) / Rational(nd));
}
}  // namespace

std::vector<RayHit> ray_hits(const QueryIndex& index, const Vec3& origin, const Vec3& direction) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(origin[i]) || !std::isfinite(direction[i])) throw UsageError("ray is not finite");
  if (direction[0] == 0 && direction[1] == 0 && direction[2] == 0) throw UsageError("ray direction is zero");
  const IndexData& D = index.data();
  const Model& M = *D.model;
  std::optional<RVec3> oe, de;  // made on first need
  std::unordered_map<std::uint32_t, std::array<CGAL::Mpzf, 4>> homog;
  std::vector<RayHit> hits;
  CGAL::Protect_FPU_rounding<true> guard;
  const IV3 ob = to_box(origin), db = to_box(direction);
  // From the apex, every cone holds the origin: leaves met for t > 0, and the
  // triangles holding O for t = 0.
  const bool from_apex = D.apex_double && origin == D.apex;
  // The double filter (EdgeTerms), in the upward rounding (each operation
  // off by at most 2u): ô = fl(o − O), ŵ = fl(ô × d), |w − ŵ|₁ <= 36u·|ô|∞·|d|∞
  // (ô's rounding and the products'; 64u allowed), F.Rm and G.RE cover the
  // radii and the dots' rounding, 2u·(...) the final sum's, so each e_i is
  // known within B_i below; two certainly opposite signs: no meet.
  const double u = std::ldexp(1.0, -53);
  const Vec3 od{origin[0] - D.apex[0], origin[1] - D.apex[1], origin[2] - D.apex[2]};
  const Vec3 w = vec::cross(od, direction);
  const double d1 = std::fabs(direction[0]) + std::fabs(direction[1]) + std::fabs(direction[2]);
  const double w1 = std::fabs(w[0]) + std::fabs(w[1]) + std::fabs(w[2]);
  const double dw = 64 * u * std::max({std::fabs(od[0]), std::fabs(od[1]), std::fabs(od[2])}) *
                    std::max({std::fabs(direction[0]), std::fabs(direction[1]), std::fabs(direction[2])});
  auto misses = [&](std::uint32_t i) {
    const FastTerms& F = D.fast[i];
    const EdgeTerms& G = D.edges[i];
    int pos = 0, neg = 0;
    for (int k = 0; k < 3; ++k) {
      const double e = vec::dot(direction, Vec3{F.m[k][0], F.m[k][1], F.m[k][2]}) + vec::dot(w, Vec3{G.E[k][0], G.E[k][1], G.E[k][2]});
      const double B = 1.01 * (F.Rm[k] * d1 + G.RE[k] * w1 + dw * (G.ME[k] + G.RE[k]) + 2 * u * (d1 * G.Mm[k] + w1 * G.ME[k])) + 1e-300;
      pos += e > B;
      neg += e < -B;
    }
    return pos > 0 && neg > 0;
  };
  auto test = [&](std::uint32_t tri) {
      const Tri& t = M.triangles[tri];
      const auto v = line_values(vec::sub(D.box[t[0]], ob), vec::sub(D.box[t[1]], ob), vec::sub(D.box[t[2]], ob), db);
      const Meet m = classify(sign_of(v.k), sign_of(v.nd), kUnknown, {sign_of(v.e[0]), sign_of(v.e[1]), sign_of(v.e[2])});
      if (m.kind == Cross::none || (m.t0 != kUnknown && m.t0 < 0)) return;
      RayHit h;
      h.triangle = tri;
      h.source = M.source[tri];
      if (m.kind == Cross::proper && m.t0 == 1 && D.by_source) {
        // Through the piece's interior: only t is needed, exactly, from its
        // source's plane (double corners, ring operations in Mpzf).
        h.kind = HitKind::interior;
        h.t = source_plane_t(D, D.src_corners[D.src_of[tri]], origin, direction);
        h.t_double = rational_to_double(h.t);
        hits.push_back(std::move(h));
        return;
      }
      if (D.by_source) {  // not in the plane: exact signs and t in Mpzf (corners cached per ray)
        std::array<std::array<CGAL::Mpzf, 4>, 3> hv;
        for (int k = 0; k < 3; ++k) {
          auto it = homog.find(t[k]);
          if (it == homog.end()) it = homog.emplace(t[k], homogeneous(M.exact_points[t[k]], origin)).first;
          hv[static_cast<std::size_t>(k)] = it->second;
        }
        if (const auto x = homogeneous_meet(hv, direction)) {
          if (x->first.kind == Cross::none || x->first.t0 < 0) return;
          h.kind = x->first.kind == Cross::proper ? HitKind::interior : HitKind::boundary;
          h.t = x->second;
          h.t_double = rational_to_double(h.t);
          hits.push_back(std::move(h));
          return;
        }
      }
      if (!oe) oe = to_rational(origin), de = to_rational(direction);
      const ExactMeet e = exact_meet(rel_exact(D, t[0], *oe), rel_exact(D, t[1], *oe), rel_exact(D, t[2], *oe), *de);
      if (e.kind == Cross::none || e.t1 < 0) return;
      h.kind = e.kind == Cross::proper ? HitKind::interior : e.kind == Cross::boundary ? HitKind::boundary : HitKind::in_plane;
      h.t = e.t0 < 0 ? Rational(0) : e.t0;
      h.t_double = rational_to_double(h.t);
      hits.push_back(std::move(h));
  };
  const std::array<Vec3, 2> ray{origin, direction};
  for_ray_leaves(
      D, vec::sub(ob, D.apex_box), db,
      [&](std::uint32_t leaf) {
        if (!ray_may_meet_box(D.leaf_box[leaf], origin, direction)) return false;
        for (std::uint32_t i = D.leaf_begin[leaf]; i < D.leaf_begin[leaf + 1]; ++i)
          if (!D.apex_double || !misses(i)) test(D.leaf_tris[i]);
        return false;
      },
      from_apex, D.deformed ? nullptr : &ray);
  if (from_apex)
    for (std::uint32_t tri : D.apex_triangles) test(tri);
  std::sort(hits.begin(), hits.end(), [](const RayHit& a, const RayHit& b) {
    return a.t < b.t || (a.t == b.t && a.triangle < b.triangle);
  });
  hits.erase(std::unique(hits.begin(), hits.end(), [](const RayHit& a, const RayHit& b) { return a.triangle == b.triangle; }),
             hits.end());
  return hits;
}

std::optional<RayHit> first_hit(const QueryIndex& index, const Vec3& origin, const Vec3& direction) {
  auto hits = ray_hits(index, origin, direction);
  if (hits.empty()) return std::nullopt;
  return std::move(hits.front());
}

}  // namespace tetratree

namespace tetratree {
std::vector<NodeKey> ray_leaves(const QueryIndex& index, const Vec3& origin, const Vec3& direction) {
  using namespace query_detail;
  const IndexData& D = index.data();
  std::vector<NodeKey> out;
  CGAL::Protect_FPU_rounding<true> guard;
  for_ray_leaves(
      D, vec::sub(to_box(origin), D.apex_box), to_box(direction),
      [&](std::uint32_t leaf) {
        out.push_back(D.leaf_key[leaf]);
        return false;
      },
      D.apex_double && origin == D.apex && !vec::is_zero(direction));
  return out;
}
}  // namespace tetratree
