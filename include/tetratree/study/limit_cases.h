// Generators of limit-case inputs (DESIGN §4), each with a fixed seed, for the
// robustness study and the tests. Points are built *exactly* in double: the
// apex and every offset are dyadic numbers with few bits, so "on a face" or
// "on a ray" holds in exact arithmetic, not just approximately.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "tetratree/mesh/mesh.h"
#include "tetratree/tree/tree.h"

namespace tetratree {

struct LimitCase {
  std::string name;     // family name
  std::string detail;   // what it exercises
  Mesh mesh;
  TreeOptions tree;     // explicit apex (and roots) the family is built for
};

struct LimitCaseOptions {
  std::uint64_t seed = 1;
  std::size_t triangles = 200;  // per family (approximately)
  int depth = 3;                // deepest level whose faces and rays are used
  RootKind roots = RootKind::cube;
  Vec3 apex{0.5, -0.25, 0.125};
  int ulps = 1;                 // for the "ulps off" family
};

// The families: vertices_on_faces, vertices_on_rays, vertices_at_apex,
// triangles_through_apex, edges_in_face_planes, triangles_in_face_planes,
// ulps_off_faces, ulps_off_rays, far_from_origin, slivers_across_faces,
// closed_tetra_in_face_plane, closed_octahedron_on_rays.
std::vector<LimitCase> limit_cases(const LimitCaseOptions& options);

// One family by name (throws UsageError for an unknown name).
LimitCase limit_case(const std::string& name, const LimitCaseOptions& options);
std::vector<std::string> limit_case_names();

}  // namespace tetratree
