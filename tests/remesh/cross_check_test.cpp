// The fast path against exact arithmetic: agreement where the fast signs are
// certain, and the known failure modes reproduced, so that the cross-check
// and the study are shown to detect them.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_support.h"
#include "tetratree/remesh/cross_check.h"
#include "tetratree/study/limit_cases.h"
#include "tetratree/tree/locate.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/study/study.h"
#include "tetratree/mesh/topology.h"

using namespace tetratree;
using namespace tetratree::test;

namespace {
bool same(const std::vector<LeafLocation>& a, const std::vector<LeafLocation>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].leaf != b[i].leaf || a[i].where.where != b[i].where.where || a[i].where.index != b[i].where.index) return false;
  return true;
}
}  // namespace

TEST(CrossCheck, FastLocationAgreesWithExactAwayFromBoundaries) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-10, 10);
  for (RootKind k : {RootKind::cube, RootKind::octahedron})
    for (int d = 1; d <= 6; ++d) {
      const Tree t = Tree::uniform(k, {0.1, -0.2, 0.3}, d);
      for (int i = 0; i < 300; ++i) {
        const Vec3 p{u(rng), u(rng), u(rng)};
        const auto e = leaf_locations(t, p);
        ASSERT_EQ(e.size(), 1u);  // a random point is inside one leaf
        EXPECT_TRUE(same(e, leaf_locations_fast(t, p))) << "depth " << d;
      }
    }
}

TEST(CrossCheck, FastMisclassifiesAPointOneUlpFromAFace) {
  // Points one ulp off a depth-3 face plane: the exact answer is one leaf,
  // off the face; the paper's double arithmetic must get some of them wrong
  // (wrong side, or "on the face").
  const Vec3 apex{0.1, -0.2, 0.3};  // not dyadic-small: P − O rounds
  const Tree t = Tree::uniform(RootKind::cube, apex, 3);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.1, 3.0);
  int wrong = 0, tried = 0;
  for (NodeKey leaf : t.leaves()) {
    const Cone c = t.cone(leaf);
    for (int rep = 0; rep < 4; ++rep, ++tried) {
      const double s = u(rng), r = u(rng);
      Vec3 p;
      for (int i = 0; i < 3; ++i) p[i] = apex[i] + s * c.ray[1][i] + r * c.ray[2][i];
      p[rep % 3] = std::nextafter(p[rep % 3], rep % 2 ? INFINITY : -INFINITY);
      if (!same(leaf_locations(t, p), leaf_locations_fast(t, p))) ++wrong;
    }
  }
  EXPECT_GT(wrong, 0) << "no fast misclassification among " << tried << " points";
}

TEST(CrossCheck, FastSplitsCrackAClosedSurface) {
  // The same split point computed in double from the two triangles of an edge
  // need not coincide: the fast output has more points and is open.
  const Mesh mesh = read_mesh(repo_mesh_dir() + "/sphere966.off");
  RemeshOptions o;
  o.tree.depth = 3;
  const CrossCheckReport cc = cross_check(mesh, o);
  EXPECT_TRUE(cc.exact_verify.ok()) << cc.exact_verify.text();
  EXPECT_GT(cc.fast_points, cc.exact_points);
  EXPECT_GT(cc.fast_verify.failures("conforming"), 0u);
  o.arithmetic = Arithmetic::fast;
  const Model fast = remesh(mesh, o);
  EXPECT_GT(topology(fast.points, fast.triangles).boundary_edges, 0u) << "the fast output should be open";
  EXPECT_EQ(topology(mesh.points, mesh.triangles).boundary_edges, 0u);
}

TEST(CrossCheck, FastSplitLeavesPiecesOutsideTheirConeOnSlivers) {
  LimitCaseOptions lo;
  lo.triangles = 100;
  const LimitCase c = limit_case("slivers_across_faces", lo);
  RemeshOptions o;
  o.tree = c.tree;
  const CrossCheckReport cc = cross_check(c.mesh, o);
  EXPECT_TRUE(cc.exact_verify.ok()) << cc.exact_verify.text();
  EXPECT_GT(cc.fast_verify.failures("in_cone"), 0u);
  EXPECT_GT(cc.case_disagreements + cc.missing_in_fast + cc.extra_in_fast, 0u);
  EXPECT_EQ(cc.exact_pair_disagreements, 0u);
}

TEST(CrossCheck, GenericMeshPairsAgree) {
  // On a generic input the fast path finds the same (triangle, leaf) pairs;
  // its failures are in the constructed points, not in which cones a triangle meets.
  const Mesh mesh = read_mesh(repo_mesh_dir() + "/mesh_with_border.off");
  RemeshOptions o;
  o.tree.depth = 3;
  o.tree.apex_mode = ApexMode::point;
  o.tree.apex_point = {0.0123, -0.0345, 0.0567};
  const CrossCheckReport cc = cross_check(mesh, o);
  EXPECT_EQ(cc.total_point_disagreements(), 0u);
  EXPECT_EQ(cc.missing_in_fast, 0u);
  EXPECT_EQ(cc.extra_in_fast, 0u);
  EXPECT_EQ(cc.piece_count_disagreements, 0u);
  EXPECT_EQ(cc.exact_pair_disagreements, 0u);
}

TEST(Study, ExactPathsHaveNoViolationsAndTheFastPathIsCaught) {
  StudyOptions o;
  o.size = 40;
  o.depth = 3;
  o.meshes = {repo_mesh_dir() + "/mesh_with_border.off"};
  const auto rows = run_study(o);
  ASSERT_EQ(rows.size(), limit_case_names().size() + 3);
  std::size_t fast_wrong_points = 0, fast_violations = 0;
  for (const auto& r : rows) {
    EXPECT_EQ(r.filtered_violations, 0u) << r.family;
    EXPECT_TRUE(r.exact_run);
    EXPECT_EQ(r.exact_violations, 0u) << r.family;
    // The engine's pairs and cases equal the exact-kernel reference's.
    EXPECT_EQ(r.cc.exact_pair_disagreements, 0u) << r.family;
    fast_wrong_points += r.cc.total_point_disagreements();
    fast_violations += r.fast_violations;
  }
  EXPECT_GT(fast_wrong_points, 0u);
  EXPECT_GT(fast_violations, 0u);
  const std::string md = study_markdown(rows), csv = study_csv(rows);
  EXPECT_NE(md.find("| ulps_off_faces |"), std::string::npos);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(rows.size() + 1));
}

TEST(CrossCheck, CliReportsDisagreements) {
  auto r = run_cli({"remesh", repo_mesh_dir() + "/sphere966.off", "--depth", "2", "--cross-check"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("cross-check: fast vs exact"), std::string::npos);
  EXPECT_NE(r.out.find("exact output, verified: all properties hold"), std::string::npos) << r.out;
}
