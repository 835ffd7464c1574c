// Combinatorial facts about a triangle mesh, for `info` and for the
// verifier's check that remeshing kept the topology (DESIGN §2.4).
#pragma once
#include <cstddef>
#include <vector>

#include "tetratree/mesh/mesh.h"

namespace tetratree {

struct Topology {
  std::size_t vertices = 0;             // all, as given
  std::size_t used_vertices = 0;        // referenced by a triangle
  std::size_t duplicate_vertices = 0;   // vertices equal to an earlier one
  std::size_t edges = 0;                // undirected, by vertex index
  std::size_t triangles = 0;            // all, as given; those repeating a corner (tombstones) are left out below
  std::size_t boundary_edges = 0;       // with one incident triangle
  std::size_t boundary_loops = 0;
  std::size_t non_manifold_edges = 0;   // with more than two incident triangles
  std::size_t non_manifold_vertices = 0;  // whose triangles form more than one fan
  std::size_t inconsistent_edges = 0;   // two triangles using the edge in the same direction
  std::size_t components = 0;           // connected by shared vertices
  long euler = 0;                       // used_vertices - edges + triangles without repeated corners
  bool closed() const { return boundary_edges == 0; }
  bool manifold() const { return non_manifold_edges == 0 && non_manifold_vertices == 0; }
  bool oriented() const { return inconsistent_edges == 0; }
  // Genus of an orientable manifold: (2·components − euler − boundary_loops) / 2; -1 otherwise.
  long genus() const;
};

Topology topology(const std::vector<Vec3>& points, const std::vector<Tri>& triangles);

}  // namespace tetratree
