// Tests of locate.h: exact point location in uniform trees of depths 1..6 and
// in adaptive trees, for points strictly inside a leaf and for every limit
// case (on a root face, on root rays, at the apex, on deeper rays and faces,
// far from the origin). Every answer is checked against a reference that
// rebuilds each node's rays by midpoints and classifies the point with exact
// rational determinants (no face forms, no child recurrence).
#include "tetratree/tree/locate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <unordered_set>
#include <vector>

#include "tetratree/numbers/exact.h"

namespace tetratree {
namespace {

const RootKind kKinds[] = {RootKind::cube, RootKind::octahedron};

using Rays = std::array<RVec3, 3>;
using Paths = std::vector<std::vector<LevelLocation>>;

Rational det(const RVec3& a, const RVec3& b, const RVec3& c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}

RVec3 mid(const RVec3& p, const RVec3& q) {
  const Rational h(1, 2);
  return {h * (p[0] + q[0]), h * (p[1] + q[1]), h * (p[2] + q[2])};
}

Rays root_rays(RootKind kind, int r) {
  const Cone& k = root_cones(kind).at(static_cast<std::size_t>(r));
  return {to_rational(k.ray[0]), to_rational(k.ray[1]), to_rational(k.ray[2])};
}

// DESIGN §1: 0 = (a, m_ab, m_ca), 1 = (m_ab, b, m_bc), 2 = (m_ca, m_bc, c), 3 = (m_bc, m_ca, m_ab).
Rays child_rays(const Rays& p, int i) {
  const RVec3 &a = p[0], &b = p[1], &c = p[2];
  switch (i) {
    case 0: return {a, mid(a, b), mid(c, a)};
    case 1: return {mid(a, b), b, mid(b, c)};
    case 2: return {mid(c, a), mid(b, c), c};
    default: return {mid(b, c), mid(c, a), mid(a, b)};
  }
}

Rays node_rays(RootKind kind, NodeKey key) {
  Rays r = root_rays(kind, key_root(key));
  for (int c : key_path(key)) r = child_rays(r, c);
  return r;
}

// Location of q = P − O by Cramer's rule on the rays.
ConeLocation classify(const Rays& k, const RVec3& q) {
  const int s = CGAL::sign(det(k[0], k[1], k[2]));
  return location_from_signs({s * CGAL::sign(det(q, k[1], k[2])), s * CGAL::sign(det(k[0], q, k[2])),
                              s * CGAL::sign(det(k[0], k[1], q))});
}

RVec3 offset(const Tree& t, const Vec3& p) {
  const RVec3 pr = to_rational(p), o = to_rational(t.apex());
  return {pr[0] - o[0], pr[1] - o[1], pr[2] - o[2]};
}

// Reference location: descend into every child whose closed cone holds q.
Paths reference_locate(const Tree& t, const Vec3& p) {
  const RVec3 q = offset(t, p);
  Paths out;
  std::vector<LevelLocation> path;
  std::function<void(NodeKey, const Rays&)> walk = [&](NodeKey key, const Rays& rays) {
    const ConeLocation l = classify(rays, q);
    if (l.where == Location::outside) return;
    path.push_back({key, l});
    if (t.is_leaf(key))
      out.push_back(path);
    else
      for (int i = 0; i < 4; ++i) walk(child_key(key, i), child_rays(rays, i));
    path.pop_back();
  };
  for (std::size_t r = 0; r < t.root_count(); ++r)
    walk(root_key(static_cast<int>(r)), root_rays(t.roots(), static_cast<int>(r)));
  return out;
}

std::string describe(const std::vector<LevelLocation>& path) {
  std::string s;
  for (const auto& l : path) s += key_to_string(l.node) + "=" + to_string(l.where) + " ";
  return s;
}

bool same_level(const LevelLocation& a, const LevelLocation& b) {
  return a.node == b.node && a.where.where == b.where.where && a.where.index == b.where.index;
}

// locate() agrees with the reference: same leaves, and for each the same nodes
// and locations at every level, in whatever order the paths come.
::testing::AssertionResult agrees_with_reference(const Tree& t, const Vec3& p, const Paths& got) {
  Paths expect = reference_locate(t, p);
  std::map<NodeKey, const std::vector<LevelLocation>*> by_leaf;
  for (const auto& path : got) {
    if (path.empty()) return ::testing::AssertionFailure() << "an empty path";
    if (!by_leaf.emplace(path.back().node, &path).second)
      return ::testing::AssertionFailure() << "leaf " << key_to_string(path.back().node) << " twice";
  }
  if (got.size() != expect.size())
    return ::testing::AssertionFailure() << got.size() << " paths, reference " << expect.size();
  for (const auto& e : expect) {
    auto it = by_leaf.find(e.back().node);
    if (it == by_leaf.end()) return ::testing::AssertionFailure() << "missing leaf " << describe(e);
    const auto& g = *it->second;
    if (g.size() != e.size() || !std::equal(g.begin(), g.end(), e.begin(), same_level))
      return ::testing::AssertionFailure() << "path " << describe(g) << "reference " << describe(e);
  }
  return ::testing::AssertionSuccess();
}

// p = O + t·d computed in double, checked to be exact.
Vec3 exact_point(const Vec3& apex, const RVec3& d) {
  Vec3 p;
  for (int k = 0; k < 3; ++k) {
    p[k] = rational_to_double(to_rational(apex)[k] + d[k]);
    EXPECT_EQ(Rational(p[k]) - Rational(apex[k]), d[k]) << "point not exact in double";
  }
  return p;
}
Vec3 exact_point(const Vec3& apex, const Vec3& d) { return exact_point(apex, to_rational(d)); }

RVec3 scaled(const Rational& s, const RVec3& v) { return {s * v[0], s * v[1], s * v[2]}; }
RVec3 plus(const RVec3& a, const RVec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

const Vec3 kDyadicApex = {0.5, -0.25, 0.125};

std::uint64_t leaves_at(RootKind kind, int d) {
  std::uint64_t n = kind == RootKind::cube ? 24 : 8;
  for (int i = 1; i < d; ++i) n *= 4;
  return n;
}

// Checks a point: number of leaves at depths 1..6 (expect[d-1]), agreement with
// the reference, and that every level of every path has location `leaf_where`
// at the leaf (when given).
void check_counts(RootKind kind, const Vec3& apex, const Vec3& p, const std::vector<std::size_t>& expect,
                  const std::vector<Location>& leaf_where = {}) {
  for (int d = 1; d <= static_cast<int>(expect.size()); ++d) {
    SCOPED_TRACE("depth " + std::to_string(d));
    const Tree t = Tree::uniform(kind, apex, d);
    const Paths paths = locate(t, p);
    EXPECT_EQ(paths.size(), expect[d - 1]);
    EXPECT_TRUE(agrees_with_reference(t, p, paths));
    for (const auto& path : paths) {
      EXPECT_EQ(path.size(), static_cast<std::size_t>(d));
      EXPECT_TRUE(t.is_leaf(path.back().node));
      if (!leaf_where.empty()) { EXPECT_EQ(path.back().where.where, leaf_where[d - 1]) << describe(path); }
    }
  }
}

// ---------------------------------------------------------------------------
// Generic points.

TEST(Locate, RandomPointInsideALeafIsInsideAtEveryLevel) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-5, 5);
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(root_kind_name(kind));
    const Vec3 apex = {0.3183098861837907, -1.4142135623730951, 2.718281828459045};
    for (int d = 1; d <= 6; ++d) {
      SCOPED_TRACE("depth " + std::to_string(d));
      const Tree t = Tree::uniform(kind, apex, d);
      for (int n = 0; n < 40; ++n) {
        const Vec3 p = {u(rng), u(rng), u(rng)};
        const Paths paths = locate(t, p);
        ASSERT_EQ(paths.size(), 1u) << "point " << n;
        ASSERT_EQ(paths[0].size(), static_cast<std::size_t>(d));
        for (std::size_t i = 0; i < paths[0].size(); ++i) {
          EXPECT_EQ(paths[0][i].where.where, Location::inside) << describe(paths[0]);
          EXPECT_EQ(paths[0][i].where.index, -1);
          if (i > 0) { EXPECT_EQ(parent_key(paths[0][i].node), paths[0][i - 1].node); }
        }
        EXPECT_EQ(key_depth(paths[0].back().node), d);
        EXPECT_TRUE(agrees_with_reference(t, p, paths)) << "point " << n;
      }
    }
  }
}

// The octahedron's octant diagonal (1,1,1) is the centroid direction of its
// root and of every centre child below: always strictly inside one leaf.
TEST(Locate, OctantDiagonalIsInsideOneCentreLeaf) {
  const Vec3 p = exact_point(kDyadicApex, Vec3{1, 1, 1});
  check_counts(RootKind::octahedron, kDyadicApex, p, {1, 1, 1, 1, 1, 1},
               std::vector<Location>(6, Location::inside));
  const Paths paths = locate(Tree::uniform(RootKind::octahedron, kDyadicApex, 4), p);
  ASSERT_EQ(paths.size(), 1u);
  EXPECT_EQ(key_to_string(paths[0].back().node), "r0.3.3.3");
}

// ---------------------------------------------------------------------------
// Root faces and rays.

TEST(Locate, PointOnRootFaceIsInTwoLeaves) {
  // Cube: one point inside each of the six diagonal planes' root faces.
  // Octahedron: one point inside each coordinate-plane face.
  const std::map<RootKind, std::vector<Vec3>> points = {
      // 0.3 is exact next to the apex's 0.125; 0.296875 = 19/64 elsewhere. Neither
      // is a vertex position along a root edge at depth <= 6 (k/32).
      {RootKind::cube,
       {{1, 1, 0.3}, {1, -1, 0.3}, {0.296875, 1, 1}, {-0.296875, 1, -1}, {1, -0.296875, 1}, {-1, 0.296875, 1}}},
      {RootKind::octahedron, {{1, 0, 0.3}, {0, -1, 0.3}, {0.296875, 1, 0}, {-1, 0, -0.703125}}}};
  for (const auto& [kind, dirs] : points) {
    SCOPED_TRACE(root_kind_name(kind));
    for (const Vec3& dir : dirs) {
      SCOPED_TRACE(std::to_string(dir[0]) + "," + std::to_string(dir[1]) + "," + std::to_string(dir[2]));
      const Vec3 p = exact_point(kDyadicApex, dir);
      check_counts(kind, kDyadicApex, p, {2, 2, 2, 2, 2, 2}, std::vector<Location>(6, Location::on_face));
      // At depth 1, on_face at the root level of both paths, in two different roots.
      const Paths paths = locate(Tree::uniform(kind, kDyadicApex, 1), p);
      ASSERT_EQ(paths.size(), 2u);
      EXPECT_NE(paths[0][0].node, paths[1][0].node);
      for (const auto& path : paths) EXPECT_EQ(path[0].where.where, Location::on_face);
    }
  }
}

TEST(Locate, PointOnCornerRayIsInSixRoots) {
  // Every cube corner direction is shared by six cube roots, and stays a ray
  // of exactly one leaf in each below.
  for (double x : {1.0, -1.0})
    for (double y : {1.0, -1.0})
      for (double z : {1.0, -1.0}) {
        SCOPED_TRACE(std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(z));
        const Vec3 p = exact_point(kDyadicApex, Vec3{3 * x, 3 * y, 3 * z});
        check_counts(RootKind::cube, kDyadicApex, p, {6, 6, 6, 6, 6, 6}, std::vector<Location>(6, Location::on_ray));
        const Paths paths = locate(Tree::uniform(RootKind::cube, kDyadicApex, 3), p);
        for (const auto& path : paths)
          for (const auto& l : path) EXPECT_EQ(l.where.where, Location::on_ray) << describe(path);
      }
}

TEST(Locate, PointOnFaceCentreRayIsInFourRoots) {
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(root_kind_name(kind));
    for (int axis = 0; axis < 3; ++axis)
      for (double s : {1.0, -1.0}) {
        Vec3 dir{0, 0, 0};
        dir[axis] = 0.75 * s;
        SCOPED_TRACE("axis " + std::to_string(axis) + " sign " + std::to_string(s));
        const Vec3 p = exact_point(kDyadicApex, dir);
        check_counts(kind, kDyadicApex, p, {4, 4, 4, 4, 4, 4}, std::vector<Location>(6, Location::on_ray));
      }
  }
}

TEST(Locate, ApexIsInEveryLeaf) {
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(root_kind_name(kind));
    for (const Vec3& apex : {Vec3{0, 0, 0}, kDyadicApex, Vec3{0.1, 1e-300, -7e12}}) {
      for (int d = 1; d <= 6; ++d) {
        SCOPED_TRACE("depth " + std::to_string(d));
        const Tree t = Tree::uniform(kind, apex, d);
        const Paths paths = locate(t, apex);
        ASSERT_EQ(paths.size(), leaves_at(kind, d));
        std::unordered_set<NodeKey> leaves;
        for (const auto& path : paths) {
          ASSERT_EQ(path.size(), static_cast<std::size_t>(d));
          for (const auto& l : path) ASSERT_EQ(l.where.where, Location::apex) << describe(path);
          leaves.insert(path.back().node);
        }
        EXPECT_EQ(leaves.size(), paths.size());
        for (NodeKey k : t.leaves()) EXPECT_TRUE(leaves.count(k)) << key_to_string(k);
      }
    }
  }
}

TEST(Locate, PointsBehindTheApexOnARayAreOnTheOppositeRay) {
  // -(1,1,1) from the apex is the opposite corner: six roots too, not zero.
  const Vec3 p = exact_point(kDyadicApex, Vec3{-0.5, -0.5, -0.5});
  check_counts(RootKind::cube, kDyadicApex, p, {6, 6, 6});
  const Paths a = locate(Tree::uniform(RootKind::cube, kDyadicApex, 1), p);
  const Paths b = locate(Tree::uniform(RootKind::cube, kDyadicApex, 1), exact_point(kDyadicApex, Vec3{1, 1, 1}));
  for (const auto& pa : a)
    for (const auto& pb : b) EXPECT_NE(pa[0].node, pb[0].node);
}

// ---------------------------------------------------------------------------
// Deeper rays and faces.

// The midpoint rays of a root: on a root face (2 roots) at depth 1, then a
// ray of three children in each of them (6 leaves).
TEST(Locate, PointOnRootMidpointRayIsInTwoThenSixLeaves) {
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(root_kind_name(kind));
    for (int r : {0, 5, static_cast<int>(root_cones(kind).size()) - 1}) {
      const Rays k = root_rays(kind, r);
      for (int e = 0; e < 3; ++e) {
        SCOPED_TRACE("root " + std::to_string(r) + " edge " + std::to_string(e));
        const RVec3 m = scaled(Rational(3), mid(k[e], k[(e + 1) % 3]));
        const Vec3 p = exact_point(kDyadicApex, m);
        check_counts(kind, kDyadicApex, p, {2, 6, 6, 6, 6, 6},
                     {Location::on_face, Location::on_ray, Location::on_ray, Location::on_ray, Location::on_ray,
                      Location::on_ray});
      }
    }
  }
}

// A ray that first appears at depth 3: the midpoint of the centre child's
// edge (m_bc, m_ca) of a root. Strictly inside the root (1 leaf), on the face
// between children 2 and 3 (2 leaves), then a ray of six leaves.
TEST(Locate, PointOnDepth3RayIsInOneTwoThenSixLeaves) {
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(root_kind_name(kind));
    for (int r = 0; r < static_cast<int>(root_cones(kind).size()); r += 3) {
      SCOPED_TRACE("root " + std::to_string(r));
      // Built from the library's cones (child_cone), checked by the reference.
      const Cone centre = child_cone(root_cones(kind)[r], 3);
      const Cone sub = child_cone(centre, 0);  // (m_bc, mid(m_bc, m_ca), ...)
      const RVec3 d = scaled(Rational(2), to_rational(sub.ray[1]));
      const Vec3 p = exact_point(kDyadicApex, d);
      check_counts(kind, kDyadicApex, p, {1, 2, 6, 6, 6, 6},
                   {Location::inside, Location::on_face, Location::on_ray, Location::on_ray, Location::on_ray,
                    Location::on_ray});
      const Paths paths = locate(Tree::uniform(kind, kDyadicApex, 2), p);
      std::vector<std::string> leaves;
      for (const auto& path : paths) leaves.push_back(key_to_string(path.back().node));
      std::sort(leaves.begin(), leaves.end());
      const std::string rs = "r" + std::to_string(r);
      EXPECT_EQ(leaves, (std::vector<std::string>{rs + ".2", rs + ".3"}));
    }
  }
}

// A point on the internal face between child 0 and the centre child, at a
// non-dyadic position along it (1:2), so it never becomes a ray.
TEST(Locate, PointOnInternalFaceIsInTwoLeavesAtEveryDepth) {
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(root_kind_name(kind));
    for (int r = 0; r < static_cast<int>(root_cones(kind).size()); r += 5) {
      SCOPED_TRACE("root " + std::to_string(r));
      const Rays k = root_rays(kind, r);
      const RVec3 q = plus(mid(k[0], k[1]), scaled(Rational(2), mid(k[2], k[0])));
      const Vec3 p = exact_point(kDyadicApex, q);
      check_counts(kind, kDyadicApex, p, {1, 2, 2, 2, 2, 2},
                   {Location::inside, Location::on_face, Location::on_face, Location::on_face, Location::on_face,
                    Location::on_face});
      const Paths paths = locate(Tree::uniform(kind, kDyadicApex, 2), p);
      std::vector<std::string> leaves;
      for (const auto& path : paths) leaves.push_back(key_to_string(path.back().node));
      std::sort(leaves.begin(), leaves.end());
      const std::string rs = "r" + std::to_string(r);
      EXPECT_EQ(leaves, (std::vector<std::string>{rs + ".0", rs + ".3"}));
    }
  }
}

// Rays of random depth-6 nodes, and points on their faces: whatever the
// count, it is the reference's.
TEST(Locate, RaysAndFacesOfDeepNodesMatchReference) {
  std::mt19937 rng(8);
  std::uniform_int_distribution<int> child(0, 3);
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(root_kind_name(kind));
    std::uniform_int_distribution<int> root(0, static_cast<int>(root_cones(kind).size()) - 1);
    const Tree t = Tree::uniform(kind, kDyadicApex, 6);
    for (int n = 0; n < 20; ++n) {
      NodeKey key = root_key(root(rng));
      for (int d = 2; d <= 6; ++d) key = child_key(key, child(rng));
      const Rays k = node_rays(kind, key);
      for (int j = 0; j < 3; ++j) {
        const Vec3 on_ray = exact_point(kDyadicApex, k[j]);
        const Paths pr = locate(t, on_ray);
        EXPECT_GE(pr.size(), 4u);
        EXPECT_TRUE(agrees_with_reference(t, on_ray, pr)) << key_to_string(key) << " ray " << j;
        const Vec3 on_face = exact_point(kDyadicApex, plus(k[j], scaled(Rational(3), k[(j + 1) % 3])));
        const Paths pf = locate(t, on_face);
        EXPECT_EQ(pf.size(), 2u) << key_to_string(key) << " face";
        EXPECT_TRUE(agrees_with_reference(t, on_face, pf)) << key_to_string(key) << " face " << j;
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Far from the origin.

TEST(Locate, FarPointIsLocatedExactly) {
  const Vec3 origin = {0, 0, 0};
  // On the corner ray: six roots.
  check_counts(RootKind::cube, origin, {1e15, 1e15, 1e15}, {6, 6, 6});
  // One ulp off the ray along y (ulp(1e15) = 0.125): x == z, so on the plane
  // z = x, inside a +y face: two roots.
  check_counts(RootKind::cube, origin, {1e15, 1e15 + 0.125, 1e15}, {2, 2, 2}, {Location::on_face, Location::on_face,
                                                                               Location::on_face});
  // Off every plane: one root.
  check_counts(RootKind::cube, origin, {1e15, 1e15 + 0.125, 1e15 + 0.25}, {1, 1, 1});
  // A far apex, a point a small dyadic step away on a corner ray and on a face.
  const Vec3 far_apex = {1e15, -3e15, 2.5e15};
  check_counts(RootKind::cube, far_apex, exact_point(far_apex, Vec3{0.5, 0.5, -0.5}), {6, 6, 6, 6});
  // (ulp(2.5e15) = 0.5; z/x = -1/6 and the 1:2 split are never vertex positions.)
  check_counts(RootKind::cube, far_apex, exact_point(far_apex, Vec3{6, 6, -1}), {2, 2, 2, 2});
  check_counts(RootKind::octahedron, far_apex, exact_point(far_apex, Vec3{0, 1, -0.5}), {2, 2, 2, 2});
  check_counts(RootKind::octahedron, far_apex, exact_point(far_apex, Vec3{0, 0, -0.5}), {4, 4, 4, 4});
  // A far point seen from a near apex: the difference is not representable
  // in double, location is still exact.
  const Vec3 near_apex = {0.1, 0.2, 0.3};
  const Vec3 p = {1e15 + 0.125, 1e15 + 0.25, 1e15};
  const Tree t = Tree::uniform(RootKind::cube, near_apex, 4);
  EXPECT_TRUE(agrees_with_reference(t, p, locate(t, p)));
}

// ---------------------------------------------------------------------------
// Adaptive trees.

NodeKey key_of(int root, const std::vector<int>& path) {
  NodeKey k = root_key(root);
  for (int c : path) k = child_key(k, c);
  return k;
}

TEST(Locate, AdaptiveTreeMatchesReference) {
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(root_kind_name(kind));
    const std::unordered_set<NodeKey> internal = {key_of(0, {}), key_of(0, {3}), key_of(0, {3, 1}),
                                                  key_of(1, {}), key_of(1, {0}), key_of(1, {0, 0}),
                                                  key_of(1, {0, 0, 2}), key_of(4, {})};
    const Tree t = Tree::from_internal(kind, kDyadicApex, internal);
    std::vector<Vec3> points = {kDyadicApex};
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(-2, 2);
    for (int n = 0; n < 200; ++n) points.push_back({u(rng), u(rng), u(rng)});
    // Rays and face points of every leaf, including those where a deep leaf
    // meets a shallow one.
    for (NodeKey leaf : t.leaves()) {
      const Rays k = node_rays(kind, leaf);
      for (int j = 0; j < 3; ++j) {
        points.push_back(exact_point(kDyadicApex, k[j]));
        points.push_back(exact_point(kDyadicApex, plus(k[j], scaled(Rational(3), k[(j + 1) % 3]))));
        points.push_back(exact_point(kDyadicApex, mid(k[j], k[(j + 1) % 3])));
      }
    }
    for (const Vec3& p : points) {
      const Paths paths = locate(t, p);
      ASSERT_FALSE(paths.empty());
      for (const auto& path : paths) ASSERT_TRUE(t.is_leaf(path.back().node));
      ASSERT_TRUE(agrees_with_reference(t, p, paths)) << p[0] << "," << p[1] << "," << p[2];
    }
    EXPECT_EQ(locate(t, kDyadicApex).size(), t.leaf_count());
  }
}

// The midpoint of the centre child's edge (m_bc, m_ca), with r0.3 subdivided
// and r0.2 not: held by the leaf r0.2 (on its face) and by three children of r0.3.
TEST(Locate, AdaptiveTJunctionPointIsInFourLeaves) {
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(root_kind_name(kind));
    const Tree t = Tree::from_internal(kind, kDyadicApex, {key_of(0, {}), key_of(0, {3})});
    const Rays k = root_rays(kind, 0);
    const RVec3 m = mid(mid(k[1], k[2]), mid(k[2], k[0]));
    const Vec3 p = exact_point(kDyadicApex, scaled(Rational(4), m));
    const Paths paths = locate(t, p);
    std::map<std::string, Location> leaves;
    for (const auto& path : paths) leaves[key_to_string(path.back().node)] = path.back().where.where;
    const std::map<std::string, Location> expect = {{"r0.2", Location::on_face},
                                                    {"r0.3.0", Location::on_ray},
                                                    {"r0.3.1", Location::on_ray},
                                                    {"r0.3.3", Location::on_ray}};
    EXPECT_EQ(leaves, expect);
    EXPECT_TRUE(agrees_with_reference(t, p, paths));
  }
}

}  // namespace
}  // namespace tetratree
