// A space-filling order of the leaves (Sierpiński type, DESIGN §7): one curve
// over all roots such that every subtree is one contiguous run of leaves and
// any two consecutive leaves share a ray.
//
// A node is entered by one of its rays X and left by another, Y (Z is the
// third). Its children are visited corner(X), centre, corner(Z), corner(Y)
// with the rays (X→m_XY), (m_XY→m_ZX), (m_ZX→m_YZ), (m_YZ→Y): each child
// leaves by the ray the next one enters by, and a subtree's first (last) leaf
// holds its entry (exit) ray. With X = a and Y = b that is children 0, 3, 2, 1.
// The roots are chained the same way: an order of the roots and entry/exit
// rays with exit(r_i) = entry(r_i+1), found once by a depth-first search.
#pragma once
#include <cstdint>
#include <vector>

#include "tetratree/model/model.h"

namespace tetratree {

struct CurveStep {
  NodeKey leaf;
  Vec3 entry, exit;  // the rays (dyadic vectors, exact) it is entered and left by
};

// Every leaf of the tree, once, in curve order.
std::vector<CurveStep> curve_order(const Tree& tree);

// First and last triangle (model indices, inclusive) of a node's run, for a
// model whose triangles are in curve order (order_along_curve).
struct NodeRun {
  NodeKey node;
  std::uint32_t first, last;
};

// Reorders the model's triangles (with node, source, case) by their leaf's
// position on the curve, keeping the model order within a leaf. Vertices are
// unchanged. Returns the run of every node of the tree that holds triangles
// (leaves and internal nodes, in curve order of their first triangle).
std::vector<NodeRun> order_along_curve(Model& model);

// Whether `key` is `node` or one of its descendants.
bool in_subtree(NodeKey key, NodeKey node);
// The triangles of a node (a leaf or an internal node of the model's tree),
// in model order. Throws UsageError if the key is not a node of the tree.
std::vector<std::uint32_t> node_triangles(const Model& model, NodeKey node);

}  // namespace tetratree
