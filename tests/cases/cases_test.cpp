// The case taxonomy (DESIGN §3) is complete: every (input triangle, leaf)
// pair gets one documented code; for generic inputs the code is the table's
// entry for counts computed here independently with exact arithmetic; every
// table case occurs; every special case is produced by its configuration.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "test_support.h"
#include "tetratree/cases/cases.h"
#include "tetratree/numbers/exact.h"
#include "tetratree/numbers/vec.h"

using namespace tetratree;
using namespace tetratree::test;

namespace {

using R = Rational;
using vec::cross;
using vec::dot;
using vec::sub;
RVec3 rv(const IVec3& g) { return {R(double(g[0])), R(double(g[1])), R(double(g[2]))}; }

// Counts of DESIGN §3 from first principles: vertices in the open cone, rays
// piercing the open triangle, faces (open wedges) crossed by the open edges.
CaseCounts independent_counts(const Cone& c, const RVec3& o, const std::array<RVec3, 3>& t) {
  CaseCounts k;
  for (const auto& v : t) {
    bool in = true;
    for (int i = 0; i < 3; ++i) in = in && CGAL::sign(dot(rv(c.plane[i]), sub(v, o))) > 0;
    k.n_in += in;
  }
  const RVec3 n = cross(sub(t[1], t[0]), sub(t[2], t[0]));
  for (int j = 0; j < 3; ++j) {
    const RVec3 r = to_rational(c.ray[j]);
    const R nr = dot(n, r);
    if (CGAL::sign(nr) == 0) continue;
    const R s = dot(n, sub(t[0], o)) / nr;  // X = O + s r on T's plane
    if (CGAL::sign(s) <= 0) continue;
    const RVec3 x{o[0] + s * r[0], o[1] + s * r[1], o[2] + s * r[2]};
    bool inside = true;
    for (int e = 0; e < 3; ++e) inside = inside && CGAL::sign(dot(cross(sub(t[(e + 1) % 3], t[e]), sub(x, t[e])), n)) > 0;
    k.n_rays += inside;
  }
  for (int i = 0; i < 3; ++i) {
    const RVec3 g = rv(c.plane[i]);
    bool crossed = false;
    for (int e = 0; e < 3 && !crossed; ++e) {
      const RVec3 &p = t[e], &q = t[(e + 1) % 3];
      const R gp = dot(g, sub(p, o)), gq = dot(g, sub(q, o));
      if (CGAL::sign(gp) * CGAL::sign(gq) >= 0) continue;
      const R u = gp / (gp - gq);
      const RVec3 x{p[0] + u * (q[0] - p[0]), p[1] + u * (q[1] - p[1]), p[2] + u * (q[2] - p[2])};
      bool in_wedge = true;
      for (int j = 0; j < 3; ++j)
        if (j != i) in_wedge = in_wedge && CGAL::sign(dot(rv(c.plane[j]), sub(x, o))) > 0;
      crossed = in_wedge;
    }
    k.n_faces += crossed;
  }
  return k;
}

}  // namespace

TEST(Cases, GenericPairsGetTheTableCaseOfTheirIndependentCounts) {
  std::mt19937_64 rng(5);
  std::map<int, std::size_t> seen;
  std::set<std::tuple<int, int, int>> unlisted;
  for (double scale : {0.05, 0.3, 1.0, 3.0}) {
    std::uniform_real_distribution<double> u(-2, 2), d(-scale, scale);
    std::vector<Vec3> pts;
    std::vector<Tri> tris;
    for (std::uint32_t i = 0; i < 400; ++i) {
      const Vec3 c{u(rng), u(rng), u(rng)};
      for (int k = 0; k < 3; ++k) pts.push_back({c[0] + d(rng), c[1] + d(rng), c[2] + d(rng)});
      tris.push_back({3 * i, 3 * i + 1, 3 * i + 2});
    }
    const Mesh m = make_mesh(pts, tris);
    TreeOptions t;
    t.apex_mode = ApexMode::point;
    t.apex_point = {0.01234567, -0.0234567, 0.0345678};
    for (int depth = 1; depth <= 3; ++depth) {
      const Model r = run(m, Arithmetic::filtered, depth, t);
      ASSERT_TRUE(verify_result(r, m).ok());
      const RVec3 o = to_rational(r.tree.apex());
      std::set<std::pair<std::uint32_t, NodeKey>> done;
      for (std::size_t f = 0; f < r.triangles.size(); ++f) {
        if (!done.insert({r.source[f], r.node[f]}).second) continue;
        const Case code = static_cast<Case>(r.kase[f]);
        ++seen[r.kase[f]];
        ASSERT_FALSE(code >= Case::vertex_on_boundary && code <= Case::coplanar) << "special case on generic input";
        if (code == Case::whole) continue;
        const Tri& T = m.triangles[r.source[f]];
        const std::array<RVec3, 3> tri{to_rational(m.points[T[0]]), to_rational(m.points[T[1]]), to_rational(m.points[T[2]])};
        const CaseCounts k = independent_counts(r.tree.cone(r.node[f]), o, tri);
        EXPECT_EQ(code, generic_case(k)) << "n_in " << k.n_in << " n_rays " << k.n_rays << " n_faces " << k.n_faces;
        if (code == Case::unlisted) unlisted.insert({k.n_in, k.n_rays, k.n_faces});
      }
    }
  }
  for (int c = 1; c <= 11; ++c) EXPECT_GT(seen[c], 0u) << "case " << c << " never occurred";
  EXPECT_GT(seen[static_cast<int>(Case::three_rays)], 0u);
  // The generic combinations outside the paper's table, all named `unlisted`:
  // a vertex inside with two faces crossed and a ray, etc. They must be rare
  // and of known shape.
  for (const auto& [a, b, c] : unlisted) {
    EXPECT_LE(a + b, 3);
    EXPECT_EQ(c, 3) << "unlisted generic combination (" << a << ", " << b << ", " << c << ")";
  }
}

TEST(Cases, EverySpecialCaseHasItsConfiguration) {
  // Apex at the origin; root planes x = ±y, y = ±z, z = ±x.
  TreeOptions t;
  t.apex_mode = ApexMode::point;
  t.apex_point = {0, 0, 0};
  auto codes_of = [&](const std::vector<Vec3>& p) {
    const Mesh m = make_mesh(p, {{0, 1, 2}});
    const Model r = run(m, Arithmetic::filtered, 1, t);
    EXPECT_TRUE(verify_result(r, m).ok()) << verify_result(r, m).text();
    std::set<int> c(r.kase.begin(), r.kase.end());
    for (int k : {20, 21})
      if (r.stats.cases[k]) c.insert(k);
    return c;
  };
  // A vertex on the face x = y of two roots, the triangle crossing it.
  EXPECT_TRUE(codes_of({{1, 1, 0.3}, {2, 0.5, 0.2}, {0.6, 2, 0.25}}).count(static_cast<int>(Case::vertex_on_boundary)));
  // An edge through the corner ray (1,1,1).
  EXPECT_TRUE(codes_of({{2, 1, 1.5}, {0, 1, 0.5}, {1, 3, 0.2}}).count(static_cast<int>(Case::edge_on_ray)));
  // A triangle containing the apex.
  EXPECT_TRUE(codes_of({{1, 0.25, 0.125}, {-0.5, 1, -0.375}, {-0.5, -1.25, 0.25}}).count(static_cast<int>(Case::through_apex)));
  // A triangle in the face plane x = y: kept by one side, rejected by the other.
  const auto cop = codes_of({{1, 1, 0.2}, {2, 2, 0.5}, {1, 1, 1.8}});
  EXPECT_TRUE(cop.count(static_cast<int>(Case::coplanar)));
  EXPECT_TRUE(cop.count(static_cast<int>(Case::rejected_coplanar)));
  // A triangle touching a cone at a vertex only.
  EXPECT_TRUE(codes_of({{1, 1, 0.3}, {2, 0.5, 0.2}, {2, 0.2, 0.5}}).count(static_cast<int>(Case::rejected_touch)));
  // Whole: inside one root.
  EXPECT_EQ(codes_of({{2, 0.5, 0.1}, {2, 0.6, 0.2}, {2.5, 0.7, 0.15}}), std::set<int>{0});
}

TEST(Cases, CodesAreDocumentedAndNamed) {
  for (int c = 0; c < kCaseCodeCount; ++c) {
    if (!is_case_code(c)) continue;
    EXPECT_STRNE(case_name(static_cast<Case>(c)), "?");
  }
  EXPECT_TRUE(is_rejected(Case::rejected_touch));
  EXPECT_FALSE(is_rejected(Case::coplanar));
  EXPECT_EQ(generic_case({1, 0, 1}), Case::c3);
  EXPECT_EQ(generic_case({2, 0, 1}), Case::c4);
  EXPECT_EQ(generic_case({0, 3, 0}), Case::three_rays);
}
