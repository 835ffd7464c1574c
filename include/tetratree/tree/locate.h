// Exact point location in a tetra-tree (DESIGN §1): every leaf whose closed
// cone holds the point, with the point's location at each level. Exact
// rationals throughout; child selection reuses the parent's cone coordinates
// (α ≥ β+γ, ... no new determinant per level).
#pragma once
#include <vector>

#include "tetratree/numbers/exact.h"
#include "tetratree/tree/location.h"
#include "tetratree/mesh/mesh.h"
#include "tetratree/tree/tree.h"

namespace tetratree {

struct LevelLocation {
  NodeKey node;
  ConeLocation where;  // location of the point in this node's closed cone
};

// One path (root first, leaf last) per leaf holding p. A point inside a leaf
// gets one path; on a face shared by two leaves, two; on a ray or at the apex,
// every leaf around it. Cost: O(paths · depth) exact operations.
std::vector<std::vector<LevelLocation>> locate(const Tree& tree, const Vec3& p);

// The leaves whose closed cone holds the point O + q (q exact), in depth-first
// order. Same walk as locate(), without the paths.
std::vector<NodeKey> leaves_holding(const Tree& tree, const RVec3& q);

// Where a point lies at the leaf level: every leaf holding it, with the
// location in that leaf. `leaf_locations` is exact; `leaf_locations_fast` is
// the paper's method in double (q = P − O rounded, coordinates by the child
// recurrence, |x| <= epsilon * (|α|+|β|+|γ|) counts as zero): fast, and wrong
// in limit cases, which is what the cross-check measures.
struct LeafLocation {
  NodeKey leaf;
  ConeLocation where;
};
std::vector<LeafLocation> leaf_locations(const Tree& tree, const Vec3& p);
std::vector<LeafLocation> leaf_locations_fast(const Tree& tree, const Vec3& p, double epsilon = 0);

}  // namespace tetratree
