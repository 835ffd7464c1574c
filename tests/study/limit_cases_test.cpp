// Limit-case inputs (vertices exactly on faces, rays and the apex; edges and
// triangles in face planes; triangles through the apex; ulp slivers; far from
// the origin; closed solids on the boundaries): filtered and exact outputs are
// proved by the verifier at several depths and are identical.
#include <gtest/gtest.h>

#include "test_support.h"
#include "tetratree/study/limit_cases.h"

#include <random>

using namespace tetratree;
using namespace tetratree::test;

namespace {

void check_family(const std::string& name, RootKind roots, int max_depth, std::size_t n) {
  LimitCaseOptions o;
  o.roots = roots;
  o.triangles = n;
  o.depth = max_depth;
  o.seed = 7;
  const LimitCase c = limit_case(name, o);
  ASSERT_FALSE(c.mesh.triangles.empty());
  for (int d = 1; d <= max_depth; ++d) {
    const Model f = run(c.mesh, Arithmetic::filtered, d, c.tree);
    const VerifyReport rep = verify_result(f, c.mesh);
    EXPECT_TRUE(rep.ok()) << name << " depth " << d << "\n" << rep.text();
    const Model e = run(c.mesh, Arithmetic::exact, d, c.tree);
    EXPECT_EQ(compare_models(f, e), "") << name << " depth " << d;
    // The fast path must not crash on any of them (it may be wrong).
    RemeshOptions fo;
    fo.tree = c.tree;
    fo.tree.depth = d;
    fo.arithmetic = Arithmetic::fast;
    EXPECT_NO_THROW(remesh(c.mesh, fo)) << name;
  }
}

}  // namespace

// One test per family of limit_case_names(): a new family is tested as soon
// as it exists.
class LimitCaseFamily : public ::testing::TestWithParam<std::string> {};
TEST_P(LimitCaseFamily, FilteredIsVerifiedAndIdenticalToTheOracle) {
  check_family(GetParam(), RootKind::cube, 4, 60);
  check_family(GetParam(), RootKind::octahedron, 3, 30);
}
INSTANTIATE_TEST_SUITE_P(Families, LimitCaseFamily, ::testing::ValuesIn(limit_case_names()),
                         [](const auto& info) { return info.param; });

TEST(LimitCases, AdaptiveTreesOnLimitCases) {
  LimitCaseOptions o;
  o.triangles = 80;
  for (const auto& name : {"vertices_on_rays", "triangles_in_face_planes", "closed_octahedron_on_rays"}) {
    LimitCase c = limit_case(name, o);
    c.tree.adaptive = true;
    c.tree.max_triangles = 6;
    c.tree.max_depth = 5;
    const Model f = run(c.mesh, Arithmetic::filtered, 1, c.tree);
    const VerifyReport rep = verify_result(f, c.mesh);
    EXPECT_TRUE(rep.ok()) << name << "\n" << rep.text();
    EXPECT_EQ(compare_models(f, run(c.mesh, Arithmetic::exact, 1, c.tree)), "") << name;
  }
}

TEST(LimitCases, ZeroAreaInputTrianglesAreDroppedAndCounted) {
  const Mesh m = make_mesh({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0.5}, {1, 1, 1}},
                           {{0, 1, 2}, {0, 1, 3}, {1, 1, 4}, {1, 4, 3}});
  TreeOptions t;
  t.apex_mode = ApexMode::point;
  t.apex_point = {0.25, 0.5, 0.125};
  const Model r = run(m, Arithmetic::filtered, 2, t);
  EXPECT_EQ(r.stats.degenerate_input_triangles, 2u);
  for (auto s : r.source) EXPECT_TRUE(s == 1 || s == 3);
  EXPECT_TRUE(verify_result(r, m).ok()) << verify_result(r, m).text();
}

TEST(LimitCases, NonManifoldSoupWithDuplicateVerticesKeepsItsTopology) {
  // Three triangles on one edge (non-manifold), a duplicated vertex, an isolated vertex.
  const Mesh m = make_mesh({{-1, -1, -1}, {1, 1, 1}, {1, -1, 0.5}, {-1, 1, 0.25}, {0.5, 0.5, -1}, {1, 1, 1}, {9, 9, 9}},
                           {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {5, 2, 3}});
  for (int d = 1; d <= 4; ++d) {
    const Model r = run(m, Arithmetic::filtered, d);
    EXPECT_EQ(r.input_points, 7u);
    const VerifyReport rep = verify_result(r, m);
    EXPECT_TRUE(rep.ok()) << "depth " << d << "\n" << rep.text();
  }
}

TEST(LimitCases, ExtremeMagnitudesAreExact) {
  // Coordinates near the top and the bottom of the double range: intervals
  // overflow or underflow, and the exact fallback must carry the run.
  for (double scale : {1e300, 1e-300, 1e15}) {
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Vec3> pts;
    std::vector<Tri> tris;
    for (std::uint32_t i = 0; i < 15; ++i) {
      for (int k = 0; k < 3; ++k) pts.push_back({u(rng) * scale, u(rng) * scale, u(rng) * scale});
      tris.push_back({3 * i, 3 * i + 1, 3 * i + 2});
    }
    const Mesh m = make_mesh(pts, tris);
    for (int d : {1, 3}) {
      const Model r = run(m, Arithmetic::filtered, d);
      EXPECT_EQ(r.stats.degenerate_input_triangles, 0u);
      const VerifyReport rep = verify_result(r, m);
      EXPECT_TRUE(rep.ok()) << "scale " << scale << " depth " << d << "\n" << rep.text();
      EXPECT_EQ(compare_models(r, run(m, Arithmetic::exact, d)), "") << scale;
    }
  }
}
