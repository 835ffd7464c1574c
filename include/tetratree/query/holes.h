// Holes of a surface: its boundary loops (DESIGN §7). A boundary edge is an
// undirected edge (by vertex index) with an odd number of triangles (the
// parity point in solid needs: an edge of three triangles is one); a loop
// chains boundary edges head to tail, in their triangles' direction where it
// can (a wrongly oriented triangle's edge is walked backwards), and always
// closes. At a vertex with several boundary edges (a pinch) the walk takes the
// first edge leaving it in triangle order.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "tetratree/model/model.h"

namespace tetratree {

struct BoundaryLoop {
  std::vector<std::uint32_t> vertices;  // in order; the loop closes back to vertices[0]
  double length = 0;                    // sum of its edge lengths (double)
  std::vector<NodeKey> leaves;          // leaves of the triangles along it, first-seen order, each once
};

// Loops of any triangle soup (no leaves, lengths from `points`).
std::vector<BoundaryLoop> boundary_loops(const std::vector<Vec3>& points, const std::vector<Tri>& triangles);
// Loops of a model, with the leaves they pass through (lengths from the
// exact points rounded, or the double points when there are no exact ones).
std::vector<BoundaryLoop> holes(const Model& model);
// Undirected edges with an odd number of triangles (boundary edges included):
// zero exactly when the surface is closed in the sense parity needs.
std::size_t odd_edges(const std::vector<Tri>& triangles);
// "N boundary loop(s): loop 0 (E edges, length L, vertices v0 v1 ...); ..."
std::string describe_loops(const std::vector<BoundaryLoop>& loops, std::size_t max_vertices = 8);

}  // namespace tetratree
