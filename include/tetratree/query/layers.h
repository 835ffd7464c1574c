// Depth layers and concavities as seen from the apex O (DESIGN §7).
//
// Layer of an output triangle: the number of distinct places (points, or
// segments where the line lies in a triangle's plane) where the open segment
// from O to the triangle's centroid meets the surface; 0 = seen from O.
//
// Layers of a leaf: the largest number of its triangles whose shadows
// (central projections from O) share an interior point, i.e. the most times a
// ray from O inside the leaf crosses the surface, over the rays that cross
// each triangle they meet in its interior. Exact: pairs overlap unless an edge
// plane of one weakly separates them; then a branch and bound over sets of
// mutually overlapping shadows keeps each set's common part as an exact
// polygon and grows it while its area stays positive. A leaf has at most one
// layer exactly when no two of its triangles overlap as seen from O, so the
// star-shaped test is exact. Triangles seen edge-on (their plane holds O) cast
// no shadow and are left out.
#pragma once
#include <vector>

#include "tetratree/query/index.h"

namespace tetratree {

std::vector<int> triangle_layers(const QueryIndex& index, int threads = 1);
std::vector<int> triangle_layers(const Model& model, int threads = 1);  // builds an index

struct Concavity {
  NodeKey leaf;
  int layers = 0;
  std::size_t triangles = 0;   // of the leaf's triangles, those overlapping another
  std::array<Vec3, 2> box;     // their bounding box (double)
};

struct LayerReport {
  std::vector<int> triangle_layer;                 // per output triangle
  std::vector<std::pair<NodeKey, int>> leaf_layers;  // leaves with triangles, depth-first order
  std::vector<Concavity> concavities;              // leaves with more than one layer
  bool star_shaped = true;                         // every leaf has at most one layer
  int max_layers = 0;
};

LayerReport layers(const QueryIndex& index, int threads = 1);

}  // namespace tetratree
