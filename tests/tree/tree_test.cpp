// Tests of tree.h: node and leaf counts of uniform trees (the paper's "TT
// generated" column), leaf order, adaptive trees from their internal nodes or
// their leaves (and rejection of everything that does not tile the roots), the
// apex modes, and the self-description.
#include "tetratree/tree/tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <unordered_set>
#include <vector>

#include "tetratree/error.h"

namespace tetratree {
namespace {

const RootKind kKinds[] = {RootKind::cube, RootKind::octahedron};

std::uint64_t pow4(int e) {
  std::uint64_t p = 1;
  for (int i = 0; i < e; ++i) p *= 4;
  return p;
}

NodeKey key_of(int root, const std::vector<int>& path) {
  NodeKey k = root_key(root);
  for (int c : path) k = child_key(k, c);
  return k;
}

// Depth-first order = lexicographic order of (root, child path).
bool dfs_before(NodeKey a, NodeKey b) {
  if (key_root(a) != key_root(b)) return key_root(a) < key_root(b);
  const auto pa = key_path(a), pb = key_path(b);
  return std::lexicographical_compare(pa.begin(), pa.end(), pb.begin(), pb.end());
}

// Reference leaves of a tree given by its internal nodes: a node is a leaf iff
// it is not internal and its parent is internal (or it is a root).
std::vector<NodeKey> reference_leaves(std::size_t roots, const std::set<NodeKey>& internal) {
  std::vector<NodeKey> out;
  std::vector<NodeKey> stack;
  for (std::size_t r = 0; r < roots; ++r) stack.push_back(root_key(static_cast<int>(r)));
  while (!stack.empty()) {
    const NodeKey k = stack.back();
    stack.pop_back();
    if (internal.count(k))
      for (int i = 0; i < 4; ++i) stack.push_back(child_key(k, i));
    else
      out.push_back(k);
  }
  std::sort(out.begin(), out.end(), dfs_before);
  return out;
}

// ---------------------------------------------------------------------------
// Uniform trees.

TEST(Tree, UniformCubeNodeCountsAreThePapers) {
  const std::uint64_t expect[] = {24, 120, 504, 2040};
  for (int d = 1; d <= 4; ++d) {
    const Tree t = Tree::uniform(RootKind::cube, {0, 0, 0}, d);
    EXPECT_EQ(t.node_count(), expect[d - 1]) << "depth " << d;
    EXPECT_EQ(t.leaf_count(), 24 * pow4(d - 1)) << "depth " << d;
  }
}

TEST(Tree, UniformCountsAtEveryDepth) {
  for (RootKind kind : kKinds) {
    const std::uint64_t r = kind == RootKind::cube ? 24 : 8;
    for (int d = 1; d <= kMaxDepth; ++d) {
      SCOPED_TRACE(std::string(root_kind_name(kind)) + " depth " + std::to_string(d));
      const Tree t = Tree::uniform(kind, {1, 2, 3}, d);
      EXPECT_EQ(t.root_count(), r);
      EXPECT_EQ(t.leaf_count(), r * pow4(d - 1));
      EXPECT_EQ(t.node_count(), r * (pow4(d) - 1) / 3);
      EXPECT_TRUE(t.is_uniform());
      EXPECT_EQ(t.uniform_depth(), d);
      EXPECT_EQ(t.max_depth(), d);
    }
  }
  EXPECT_EQ(Tree::uniform(RootKind::octahedron, {0, 0, 0}, 1).node_count(), 8u);
  EXPECT_EQ(Tree::uniform(RootKind::octahedron, {0, 0, 0}, 2).node_count(), 40u);
  EXPECT_EQ(Tree::uniform(RootKind::octahedron, {0, 0, 0}, 3).node_count(), 168u);
  EXPECT_EQ(Tree::uniform(RootKind::octahedron, {0, 0, 0}, 4).node_count(), 680u);
}

TEST(Tree, UniformDepthOutOfRangeThrows) {
  EXPECT_THROW(Tree::uniform(RootKind::cube, {0, 0, 0}, 0), UsageError);
  EXPECT_THROW(Tree::uniform(RootKind::cube, {0, 0, 0}, -1), UsageError);
  EXPECT_THROW(Tree::uniform(RootKind::cube, {0, 0, 0}, kMaxDepth + 1), UsageError);
  EXPECT_NO_THROW(Tree::uniform(RootKind::cube, {0, 0, 0}, kMaxDepth));
}

TEST(Tree, UniformLeavesAreInDepthFirstOrder) {
  for (RootKind kind : kKinds) {
    for (int d = 1; d <= 5; ++d) {
      SCOPED_TRACE(std::string(root_kind_name(kind)) + " depth " + std::to_string(d));
      const Tree t = Tree::uniform(kind, {0, 0, 0}, d);
      const std::vector<NodeKey> leaves = t.leaves();
      ASSERT_EQ(leaves.size(), t.leaf_count());
      EXPECT_TRUE(std::is_sorted(leaves.begin(), leaves.end(), dfs_before));
      EXPECT_EQ(std::set<NodeKey>(leaves.begin(), leaves.end()).size(), leaves.size());
      for (NodeKey k : leaves) {
        ASSERT_TRUE(t.is_leaf(k)) << key_to_string(k);
        ASSERT_EQ(key_depth(k), d);
      }
      EXPECT_EQ(leaves.front(), key_of(0, std::vector<int>(d - 1, 0)));
      EXPECT_EQ(leaves.back(), key_of(static_cast<int>(t.root_count()) - 1, std::vector<int>(d - 1, 3)));
      std::vector<NodeKey> visited;
      t.for_each_leaf([&](NodeKey k) { visited.push_back(k); });
      EXPECT_EQ(visited, leaves);
    }
  }
}

TEST(Tree, UniformContainsAndIsLeaf) {
  const Tree t = Tree::uniform(RootKind::cube, {0, 0, 0}, 3);
  EXPECT_TRUE(t.contains(root_key(0)));
  EXPECT_FALSE(t.is_leaf(root_key(0)));
  EXPECT_TRUE(t.contains(key_of(23, {3, 3})));
  EXPECT_TRUE(t.is_leaf(key_of(23, {3, 3})));
  EXPECT_FALSE(t.contains(key_of(23, {3, 3, 0})));  // too deep
  EXPECT_FALSE(t.is_leaf(key_of(23, {3, 3, 0})));
  EXPECT_FALSE(t.contains(root_key(24)));  // no such root
  EXPECT_FALSE(t.contains(5));             // not a key
  const Tree o = Tree::uniform(RootKind::octahedron, {0, 0, 0}, 2);
  EXPECT_TRUE(o.contains(key_of(7, {1})));
  EXPECT_FALSE(o.contains(root_key(8)));
  EXPECT_FALSE(o.contains(key_of(8, {1})));
}

TEST(Tree, ConeOfANodeWalksFromItsRoot) {
  const Tree t = Tree::uniform(RootKind::cube, {0, 0, 0}, 4);
  Cone expect = root_cones(RootKind::cube)[17];
  for (int c : {2, 3, 1}) expect = child_cone(expect, c);
  const Cone got = t.cone(key_of(17, {2, 3, 1}));
  EXPECT_EQ(got.ray, expect.ray);
  EXPECT_EQ(got.form, expect.form);
  EXPECT_EQ(got.plane, expect.plane);
}

// ---------------------------------------------------------------------------
// Adaptive trees.

// Subdivides roots 3 and 7, then r3.2, r7.0 and r7.0.3.
std::set<NodeKey> hand_made_internal() {
  return {key_of(3, {}), key_of(3, {2}), key_of(7, {}), key_of(7, {0}), key_of(7, {0, 3})};
}

TEST(Tree, AdaptiveFromInternalNodes) {
  const std::set<NodeKey> internal = hand_made_internal();
  const Tree t = Tree::from_internal(RootKind::cube, {0, 0, 0},
                                     std::unordered_set<NodeKey>(internal.begin(), internal.end()));
  EXPECT_FALSE(t.is_uniform());
  EXPECT_EQ(t.uniform_depth(), 0);
  EXPECT_EQ(t.max_depth(), 4);
  EXPECT_EQ(t.leaf_count(), 24u + 3 * 5);
  EXPECT_EQ(t.node_count(), 24u + 4 * 5);
  const std::vector<NodeKey> leaves = t.leaves();
  EXPECT_EQ(leaves, reference_leaves(24, internal));
  EXPECT_EQ(leaves.size(), t.leaf_count());
  for (NodeKey k : leaves) EXPECT_TRUE(t.is_leaf(k)) << key_to_string(k);
  for (NodeKey k : internal) {
    EXPECT_TRUE(t.contains(k)) << key_to_string(k);
    EXPECT_FALSE(t.is_leaf(k)) << key_to_string(k);
  }
  // Written out: r0..r2, r3.0, r3.1, r3.2.0..3, r3.3, r4..r6, r7.0.0..2,
  // r7.0.3.0..3, r7.1..3, r8..r23.
  std::vector<std::string> names;
  for (NodeKey k : leaves) names.push_back(key_to_string(k));
  const std::vector<std::string> head = {"r0",       "r1",       "r2",       "r3.0",     "r3.1",     "r3.2.0",
                                         "r3.2.1",   "r3.2.2",   "r3.2.3",   "r3.3",     "r4",       "r5",
                                         "r6",       "r7.0.0",   "r7.0.1",   "r7.0.2",   "r7.0.3.0", "r7.0.3.1",
                                         "r7.0.3.2", "r7.0.3.3", "r7.1",     "r7.2",     "r7.3",     "r8"};
  ASSERT_GE(names.size(), head.size());
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + head.size()), head);
  EXPECT_EQ(names.back(), "r23");
  // Not in the tree: children of leaves, nodes under unsubdivided roots.
  EXPECT_FALSE(t.contains(key_of(0, {1})));
  EXPECT_FALSE(t.contains(key_of(3, {0, 0})));
  EXPECT_TRUE(t.contains(key_of(3, {0})));
}

TEST(Tree, FromInternalRejectsOrphansAndBadKeys) {
  // r3.2 subdivided but not r3.
  EXPECT_THROW(Tree::from_internal(RootKind::cube, {0, 0, 0}, {key_of(3, {2})}), UsageError);
  EXPECT_THROW(Tree::from_internal(RootKind::cube, {0, 0, 0}, {key_of(3, {}), key_of(3, {2, 1})}), UsageError);
  EXPECT_THROW(Tree::from_internal(RootKind::cube, {0, 0, 0}, {root_key(24)}), UsageError);
  EXPECT_THROW(Tree::from_internal(RootKind::octahedron, {0, 0, 0}, {root_key(8)}), UsageError);
  EXPECT_THROW(Tree::from_internal(RootKind::cube, {0, 0, 0}, {NodeKey(7)}), UsageError);
  EXPECT_NO_THROW(Tree::from_internal(RootKind::cube, {0, 0, 0}, {}));
}

TEST(Tree, FromLeavesRoundTripsUniformTrees) {
  for (RootKind kind : kKinds) {
    for (int d = 1; d <= 4; ++d) {
      SCOPED_TRACE(std::string(root_kind_name(kind)) + " depth " + std::to_string(d));
      const Tree u = Tree::uniform(kind, {0.5, -1, 2}, d);
      const Tree t = Tree::from_leaves(kind, {0.5, -1, 2}, u.leaves());
      EXPECT_EQ(t.leaves(), u.leaves());
      EXPECT_EQ(t.leaf_count(), u.leaf_count());
      EXPECT_EQ(t.node_count(), u.node_count());
      EXPECT_EQ(t.max_depth(), d);
      EXPECT_EQ(t.roots(), kind);
      EXPECT_EQ(t.apex(), (Vec3{0.5, -1, 2}));
      // Given in another order, the same tree.
      std::vector<NodeKey> rev = u.leaves();
      std::reverse(rev.begin(), rev.end());
      EXPECT_EQ(Tree::from_leaves(kind, {0.5, -1, 2}, rev).leaves(), u.leaves());
    }
  }
}

TEST(Tree, FromLeavesRoundTripsAdaptiveTree) {
  const std::set<NodeKey> internal = hand_made_internal();
  const Tree a = Tree::from_internal(RootKind::cube, {0, 0, 0},
                                     std::unordered_set<NodeKey>(internal.begin(), internal.end()));
  const Tree b = Tree::from_leaves(RootKind::cube, {0, 0, 0}, a.leaves());
  EXPECT_EQ(b.leaves(), a.leaves());
  EXPECT_EQ(b.node_count(), a.node_count());
  EXPECT_EQ(b.max_depth(), a.max_depth());
  for (NodeKey k : internal) EXPECT_FALSE(b.is_leaf(k));
  EXPECT_EQ(b.describe(), a.describe());
}

TEST(Tree, FromLeavesRejectsNonTilings) {
  const std::set<NodeKey> internal = hand_made_internal();
  const std::vector<NodeKey> good = reference_leaves(24, internal);
  ASSERT_NO_THROW(Tree::from_leaves(RootKind::cube, {0, 0, 0}, good));
  auto rejects = [](const std::vector<NodeKey>& leaves, RootKind kind = RootKind::cube) {
    try {
      (void)Tree::from_leaves(kind, {0, 0, 0}, leaves);
    } catch (const UsageError&) {
      return true;
    }
    return false;
  };
  // Missing leaves: one of each depth, and a whole root.
  for (std::size_t i = 0; i < good.size(); ++i) {
    std::vector<NodeKey> v = good;
    v.erase(v.begin() + static_cast<long>(i));
    EXPECT_TRUE(rejects(v)) << "without " << key_to_string(good[i]);
  }
  // Duplicates.
  for (NodeKey k : {key_of(0, {}), key_of(3, {2, 1}), key_of(7, {0, 3, 3})}) {
    std::vector<NodeKey> v = good;
    v.push_back(k);
    EXPECT_TRUE(rejects(v)) << "twice " << key_to_string(k);
  }
  // Overlaps: a subdivided node listed as a leaf too; a leaf's child added.
  for (NodeKey k : internal) {
    std::vector<NodeKey> v = good;
    v.push_back(k);
    EXPECT_TRUE(rejects(v)) << "with internal " << key_to_string(k);
  }
  for (NodeKey k : {key_of(0, {1}), key_of(3, {0, 2}), key_of(7, {0, 3, 1, 0})}) {
    std::vector<NodeKey> v = good;
    v.push_back(k);
    EXPECT_TRUE(rejects(v)) << "with child " << key_to_string(k);
  }
  // Same size, one leaf replaced by an overlapping ancestor of another.
  {
    std::vector<NodeKey> v = good;
    std::replace(v.begin(), v.end(), key_of(3, {0}), key_of(7, {0}));
    EXPECT_TRUE(rejects(v));
  }
  // A leaf replaced by its four children (the tree would differ from the set).
  {
    std::vector<NodeKey> v = good;
    v.erase(std::find(v.begin(), v.end(), key_of(5, {})));
    for (int i = 0; i < 3; ++i) v.push_back(key_of(5, {i}));  // only three: a hole
    EXPECT_TRUE(rejects(v));
  }
  // Nothing, bad keys, roots of another family.
  EXPECT_TRUE(rejects({}));
  {
    std::vector<NodeKey> v = good;
    v.push_back(5);
    EXPECT_TRUE(rejects(v));
  }
  {
    std::vector<NodeKey> v = good;
    v.push_back(root_key(24));
    EXPECT_TRUE(rejects(v));
  }
  EXPECT_TRUE(rejects(Tree::uniform(RootKind::cube, {0, 0, 0}, 1).leaves(), RootKind::octahedron));
  EXPECT_FALSE(rejects(Tree::uniform(RootKind::octahedron, {0, 0, 0}, 2).leaves(), RootKind::octahedron));
}

// ---------------------------------------------------------------------------
// The apex.

Mesh mesh_of(const std::vector<Vec3>& pts) {
  Mesh m;
  m.points = pts;
  m.triangles = {{0, 1, 2}};
  m.source_face = {0};
  m.file_faces = 1;
  return m;
}

// Chosen so that the formulas differ in the last bit: 0.5*(0.1+0.7) =
// 0.39999999999999997 while 0.1 + 0.5*(0.7-0.1) = 0.4. Summing x in file order
// gives 3 (1e16 + 1 + 1 rounds back to 1e16), so the mean is 3/5 = 0.6; the
// reverse or sorted order gives 0.8, an exact sum 1.0, multiplying by 1/5
// 0.6000000000000001, summing x/5 1.1.
const std::vector<Vec3> kApexPoints = {
    {1e16, 0.1, 3.0}, {1.0, 0.2, -7.5}, {1.0, 0.3, 2.25}, {-1e16, 0.7, 1.0}, {3.0, 0.4, 0.5}};

TEST(Tree, ApexBboxCentreIsHalfOfLoPlusHi) {
  TreeOptions o;
  o.apex_mode = ApexMode::bbox_centre;
  const Vec3 apex = compute_apex(mesh_of(kApexPoints), o);
  EXPECT_EQ(apex[0], 0.0);
  EXPECT_EQ(apex[1], 0.39999999999999997);
  EXPECT_NE(apex[1], 0.4);
  EXPECT_EQ(apex[2], -2.25);
  EXPECT_EQ(compute_apex(mesh_of({{1, -2, 3}, {-1, 5, 0}, {0, 0, 7}}), o), (Vec3{0, 1.5, 3.5}));
}

TEST(Tree, ApexCentroidIsFileOrderSumOverN) {
  TreeOptions o;
  o.apex_mode = ApexMode::centroid;
  const Vec3 apex = compute_apex(mesh_of(kApexPoints), o);
  EXPECT_EQ(apex[0], 0.6);
  EXPECT_EQ(apex[1], 0.34);
  EXPECT_EQ(apex[2], -0.15);
  // The same points in another order sum differently: the order matters.
  const Vec3 moved = compute_apex(
      mesh_of({kApexPoints[1], kApexPoints[2], kApexPoints[0], kApexPoints[3], kApexPoints[4]}), o);
  EXPECT_EQ(moved[0], 1.0);
  EXPECT_EQ(moved[1], 0.33999999999999997);
  EXPECT_THROW(compute_apex(Mesh{}, o), UsageError);
}

TEST(Tree, ApexExplicitPoint) {
  TreeOptions o;
  o.apex_mode = ApexMode::point;
  o.apex_point = {0.1, -3e300, 5};
  EXPECT_EQ(compute_apex(mesh_of(kApexPoints), o), (Vec3{0.1, -3e300, 5}));
  o.apex_point = {0, std::numeric_limits<double>::quiet_NaN(), 0};
  EXPECT_THROW(compute_apex(mesh_of(kApexPoints), o), UsageError);
  o.apex_point = {std::numeric_limits<double>::infinity(), 0, 0};
  EXPECT_THROW(compute_apex(mesh_of(kApexPoints), o), UsageError);
}

TEST(Tree, RootKindNames) {
  EXPECT_STREQ(root_kind_name(RootKind::cube), "cube");
  EXPECT_STREQ(root_kind_name(RootKind::octahedron), "octahedron");
  EXPECT_EQ(root_kind_from_name("cube"), RootKind::cube);
  EXPECT_EQ(root_kind_from_name("octahedron"), RootKind::octahedron);
  EXPECT_THROW(root_kind_from_name("foo"), UsageError);
  EXPECT_THROW(root_kind_from_name(""), UsageError);
}

// ---------------------------------------------------------------------------
// Self-description.

TEST(Tree, DescribeUniform) {
  EXPECT_EQ(Tree::uniform(RootKind::cube, {0.5, -0.25, 1}, 3).describe(), "roots=cube apex=0.5,-0.25,1 depth=3");
  EXPECT_EQ(Tree::uniform(RootKind::octahedron, {0, 0, 0}, 1).describe(), "roots=octahedron apex=0,0,0 depth=1");
}

TEST(Tree, DescribeAdaptive) {
  const std::set<NodeKey> internal = hand_made_internal();
  const Tree t = Tree::from_internal(RootKind::cube, {1, 2, 3},
                                     std::unordered_set<NodeKey>(internal.begin(), internal.end()));
  EXPECT_EQ(t.describe(), "roots=cube apex=1,2,3 adaptive leaves=39 max_depth=4");
}

TEST(Tree, DescribeKeepsTheApexExactly) {
  // 17 significant digits: the apex read back from the description is the same double.
  const Vec3 apex = {0.1, -1.0 / 3.0, 123456.789e-300};
  const std::string d = Tree::uniform(RootKind::cube, apex, 2).describe();
  const auto at = d.find("apex=");
  ASSERT_NE(at, std::string::npos);
  std::string a = d.substr(at + 5, d.find(' ', at) - at - 5);
  std::replace(a.begin(), a.end(), ',', ' ');
  std::istringstream s(a);
  Vec3 back;
  ASSERT_TRUE(s >> back[0] >> back[1] >> back[2]) << d;
  EXPECT_EQ(back, apex) << d;
}

}  // namespace
}  // namespace tetratree
