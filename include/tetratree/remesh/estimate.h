// What a remesh will produce and need, estimated before it runs, so that a
// run that will not fit can be refused at once (the CLI's limits, README
// "Limits"). From the tree's leaf count L and the input's triangle count T:
//
//   output triangles  ~ T + 8 sqrt(L T) + 1.2 L
//   memory (bytes)    ~ 500 per output triangle (1000 with exact coordinates)
//                       + 64 per leaf
//
// The sqrt(L T) term counts the triangles the cone boundaries cross (a
// boundary curve of length ~ sqrt(L) cells crosses ~ sqrt(T / L) triangles
// per cell), the L term the pieces when leaves outnumber triangles. Fitted on
// measured runs (sphere966, camel, fandisk_large at depths 2-8; tests/remesh/
// estimate_test.cpp checks it stays within [0.8, 1.6] of the measured count).
// For an adaptive tree L is bounded by roots + 3 max_depth ceil(T / max_triangles)
// (each split node holds more than max_triangles pieces) and by the uniform
// tree of depth max_depth.
#pragma once
#include "tetratree/mesh/mesh.h"
#include "tetratree/tree/tree.h"

namespace tetratree {

struct RemeshEstimate {
  double leaves = 0, triangles = 0, memory_bytes = 0;
};

// For a tree of `leaves` leaves (a given tree: Tree::leaf_count()).
RemeshEstimate estimate_remesh(const Mesh& mesh, double leaves, bool exact_coordinates);
// For the tree `tree` would build (its leaf count, or its bound if adaptive).
RemeshEstimate estimate_remesh(const Mesh& mesh, const TreeOptions& tree, bool exact_coordinates);

}  // namespace tetratree
