// The tetra-tree: roots, apex and which nodes are subdivided (DESIGN §1).
//
// A uniform tree of TT depth d has every node of depth < d subdivided. An
// adaptive tree stores its subdivided (internal) nodes explicitly; it is built
// by the remesher (remesh.h), which subdivides a node while it holds more than
// `max_triangles` triangle pieces and its depth is below `max_depth`.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "tetratree/tree/cone.h"
#include "tetratree/mesh/mesh.h"
#include "tetratree/tree/node_key.h"

namespace tetratree {

enum class ApexMode { bbox_centre, centroid, point };

struct TreeOptions {
  RootKind roots = RootKind::cube;
  ApexMode apex_mode = ApexMode::bbox_centre;
  Vec3 apex_point{0, 0, 0};       // used when apex_mode == point
  int depth = 1;                  // uniform TT depth (1 = roots are leaves)
  bool adaptive = false;          // adaptive subdivision instead of uniform
  std::size_t max_triangles = 64; // adaptive: subdivide while more pieces than this
  int max_depth = 6;              // adaptive: never deeper than this
};

// Checks the options once for every command and library call: depth in
// 1..kMaxDepth for a uniform tree; for an adaptive one max_depth in
// 1..kMaxDepth and max_triangles >= 1; a finite given apex. Throws UsageError.
void validate(const TreeOptions& options);

// O per DESIGN §1: bbox centre 0.5*(lo+hi) per axis (0.5*lo + 0.5*hi where
// lo + hi overflows: the same bits wherever the first is finite), or the vertex
// mean summed in file order, or the given point. Throws UsageError if the
// result is not finite (a centroid of coordinates near the double limit).
Vec3 compute_apex(const Mesh& mesh, const TreeOptions& options);

const char* root_kind_name(RootKind kind);
RootKind root_kind_from_name(const std::string& name);  // throws UsageError

class Tree {
 public:
  // A uniform tree of the given TT depth (1..kMaxDepth).
  static Tree uniform(RootKind roots, const Vec3& apex, int depth);
  // An adaptive tree from its set of subdivided nodes (each one's ancestors
  // must be in the set too; checked).
  static Tree from_internal(RootKind roots, const Vec3& apex,
                            std::unordered_set<NodeKey> internal);
  // A tree from its leaves (each key valid; they must tile the roots; checked).
  static Tree from_leaves(RootKind roots, const Vec3& apex, const std::vector<NodeKey>& leaves);

  RootKind roots() const { return roots_; }
  const Vec3& apex() const { return apex_; }
  bool is_uniform() const { return uniform_depth_ > 0; }
  int uniform_depth() const { return uniform_depth_; }  // 0 when adaptive
  int max_depth() const;                                 // deepest leaf

  std::size_t root_count() const { return root_cones(roots_).size(); }
  bool is_leaf(NodeKey key) const;
  bool contains(NodeKey key) const;  // key is a node of this tree
  // Cone of a node, walking down from its root (cost O(depth)).
  Cone cone(NodeKey key) const;

  std::uint64_t node_count() const;
  std::uint64_t leaf_count() const;
  // Leaves in depth-first order (root 0 first, children 0..3). Cost O(nodes).
  std::vector<NodeKey> leaves() const;
  void for_each_leaf(const std::function<void(NodeKey)>& f) const;

  // Self-description recorded in output files, e.g.
  // "roots=cube apex=<x>,<y>,<z> depth=3" (uniform) or "... adaptive leaves=N".
  std::string describe() const;

 private:
  RootKind roots_ = RootKind::cube;
  Vec3 apex_{0, 0, 0};
  int uniform_depth_ = 0;
  std::unordered_set<NodeKey> internal_;
};

}  // namespace tetratree
