// Exact brute-force references for the query tests and the query benchmark:
// every triangle of the model tested with CGAL's Epeck (independent of the
// query component's own predicates, STYLE 14).
#pragma once
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <set>
#include <vector>

#include "tetratree/model/model.h"
#include "tetratree/query/solid.h"

namespace tetratree::test {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;

inline EK::FT ek_ft(const Rational& x) { return EK::FT(mpq_class(x.mpq())); }
inline Rational from_ek(const EK::FT& x) {
  Rational r;
  mpq_set(r.mpq(), CGAL::exact(x).get_mpq_t());
  return r;
}
inline EK::Point_3 ek_point(const RVec3& p) { return {ek_ft(p[0]), ek_ft(p[1]), ek_ft(p[2])}; }

struct BruteForce {
  std::vector<EK::Triangle_3> tris;
  std::vector<EK::Segment_3> edges;

  explicit BruteForce(const Model& m) {
    std::vector<EK::Point_3> pts;
    for (const RVec3& p : m.exact_points) pts.push_back(ek_point(p));
    init(pts, m.triangles);
  }
  explicit BruteForce(const Mesh& m) {
    std::vector<EK::Point_3> pts;
    for (const Vec3& p : m.points) pts.push_back({p[0], p[1], p[2]});
    init(pts, m.triangles);
  }
  void init(const std::vector<EK::Point_3>& pts, const std::vector<Tri>& triangles) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
    for (const Tri& t : triangles) {
      tris.emplace_back(pts[t[0]], pts[t[1]], pts[t[2]]);
      for (int i = 0; i < 3; ++i) {
        auto e = std::minmax(t[i], t[(i + 1) % 3]);
        if (seen.insert(e).second) edges.emplace_back(pts[e.first], pts[e.second]);
      }
    }
  }

  // Parity of a ray from p in random integer directions until one meets no
  // edge and lies in no triangle's plane.
  Side side(const RVec3& pr) const {
    const EK::Point_3 p = ek_point(pr);
    for (const auto& t : tris)
      if (t.has_on(p)) return Side::on_surface;
    std::uint64_t s = 12345;
    for (int attempt = 0; attempt < 100; ++attempt) {
      long d[3];
      for (long& x : d) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        x = static_cast<long>((s >> 33) % 2001) - 1000;
      }
      const EK::Ray_3 ray(p, EK::Vector_3(d[0], d[1], d[2]));
      bool bad = false;
      for (const auto& e : edges)
        if (CGAL::do_intersect(ray, e)) {
          bad = true;
          break;
        }
      if (bad) continue;
      std::size_t n = 0;
      for (const auto& t : tris) {
        if (!CGAL::do_intersect(ray, t)) continue;
        if (CGAL::orientation(t[0], t[1], t[2], ray.point(1)) == CGAL::COPLANAR &&
            CGAL::orientation(t[0], t[1], t[2], p) == CGAL::COPLANAR) {
          bad = true;
          break;
        }
        ++n;
      }
      if (!bad) return n % 2 ? Side::inside : Side::outside;
    }
    throw std::runtime_error("brute force: no good direction");
  }

  // Every (triangle, t) hit of ray o + t d, t >= 0 (t = entry for segments).
  std::vector<std::pair<std::uint32_t, Rational>> ray_hits(const RVec3& o, const RVec3& d) const {
    const EK::Point_3 po = ek_point(o);
    const EK::Vector_3 dv{ek_ft(d[0]), ek_ft(d[1]), ek_ft(d[2])};
    const EK::Ray_3 ray(po, dv);
    std::vector<std::pair<std::uint32_t, Rational>> out;
    auto param = [&](const EK::Point_3& x) { return from_ek(((x - po) * dv) / (dv * dv)); };
    for (std::size_t i = 0; i < tris.size(); ++i) {
      if (!CGAL::do_intersect(ray, tris[i])) continue;
      const auto r = CGAL::intersection(ray, tris[i]);
      if (const EK::Point_3* x = boost::get<EK::Point_3>(&*r)) {
        out.emplace_back(static_cast<std::uint32_t>(i), param(*x));
      } else if (const EK::Segment_3* sg = boost::get<EK::Segment_3>(&*r)) {
        out.emplace_back(static_cast<std::uint32_t>(i), std::min(param(sg->source()), param(sg->target())));
      }
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.second < b.second || (a.second == b.second && a.first < b.first); });
    return out;
  }
};

}  // namespace tetratree::test
