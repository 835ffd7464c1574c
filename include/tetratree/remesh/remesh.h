// Exact-model remeshing (DESIGN §2): every input triangle is cut into its
// leaf pieces, each piece (a convex polygon with k vertices) becomes k − 2
// triangles at its leaf, new vertices are shared (conforming output).
//
// Three arithmetic paths run the same algorithm (src/remesh_engine.h):
//   fast     — double: cone coordinates by the parent-to-child recurrence,
//              zero tests with an optional relative epsilon, split points by
//              interpolation in double, vertices merged only when their
//              doubles coincide. Fast; wrong in limit cases.
//   exact    — the oracle: every sign and split point in exact rationals.
//   filtered — exact results: signs on interval boxes, redone exactly only
//              when uncertain; new vertices kept symbolic (edge ∩ plane,
//              line ∩ triangle) and built exactly only for the output.
// filtered and exact produce identical outputs (tested).
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tetratree/model/model.h"
#include "tetratree/mesh/mesh.h"
#include "tetratree/tree/tree.h"

namespace tetratree {

struct RemeshOptions {
  TreeOptions tree;
  Arithmetic arithmetic = Arithmetic::filtered;
  double epsilon = 0.0;           // fast path: |value| <= epsilon * scale counts as zero
  bool coordinates = true;        // build output coordinates (false: counts and stats only)
  bool exact_coordinates = true;  // also rational coordinates (exact/filtered; fast: its doubles)
  int threads = 1;                // worker threads (output identical for any count)
  // Locate every input vertex once before splitting, and start each
  // triangle's descent at the deepest node whose open cone holds its three
  // vertices (README "The exact model"), in the split and in the adaptive
  // construction. The model is the same either way; false (every triangle
  // descends from the roots) is for tests.
  bool locate_vertices = true;
  // Hash the input into Model::input (its fingerprint, O(mesh)). False
  // leaves it zero (Fingerprint{}): for a run whose model is not kept as
  // such (an update's run on the touched triangles, spliced into the model
  // being updated).
  bool fingerprint = true;
  // Remesh in this tree (its apex and leaves, e.g. another model's) instead of
  // building one from `tree`; `tree` is then ignored.
  std::optional<Tree> given_tree;
  // Called now and then with the fraction done (0..1); may be empty.
  std::function<void(double)> progress;
};

// The tree of DESIGN §1 for `mesh` without remeshing: uniform of
// options.depth, or adaptive (a node is subdivided while more than
// options.max_triangles input triangles have a positive-area piece in it,
// decided exactly). Options are checked by validate(); throws UsageError.
Tree build_tree(const Mesh& mesh, const TreeOptions& options, int threads = 1);

// The exact model of `mesh` (filtered and exact paths; the fast path gives
// its double approximation). Throws UsageError on bad options; InternalError
// on a bug.
Model remesh(const Mesh& mesh, const RemeshOptions& options);

}  // namespace tetratree
