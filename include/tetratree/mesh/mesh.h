// The indexed triangle mesh every component works on.
//
// Order is the file's: vertex i is the i-th vertex of the file (duplicates
// stay), and every triangle records in `source_face` the index of the file face
// it came from. Faces with k > 3 vertices are fanned from their first vertex:
// (v0, v_i, v_i+1) for i = 1..k-2, in that order.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tetratree {

using Vec3 = std::array<double, 3>;
using Tri = std::array<std::uint32_t, 3>;

// Whether t names one vertex twice (an edited mesh's tombstone (a, a, a), or
// (a, a, b)): such a triangle has no edges and no area.
inline bool repeats_a_corner(const Tri& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

struct Mesh {
  std::vector<Vec3> points;               // as in the file, in file order
  std::vector<Tri> triangles;             // after fanning polygons
  std::vector<std::uint32_t> source_face; // triangles.size() entries
  std::size_t file_faces = 0;             // faces in the file (before fanning)
};

// Axis-aligned bounding box of the points (lo, hi); precondition: points non-empty.
std::array<Vec3, 2> bounding_box(const Mesh& mesh);

}  // namespace tetratree
