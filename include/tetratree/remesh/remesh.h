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
#include <string>
#include <vector>

#include "tetratree/cases/cases.h"
#include "tetratree/numbers/exact.h"
#include "tetratree/mesh/mesh.h"
#include "tetratree/tree/tree.h"

namespace tetratree {

enum class Arithmetic { fast, filtered, exact };
const char* arithmetic_name(Arithmetic a);
Arithmetic arithmetic_from_name(const std::string& name);  // throws UsageError

struct RemeshOptions {
  TreeOptions tree;
  Arithmetic arithmetic = Arithmetic::filtered;
  double epsilon = 0.0;           // fast path: |value| <= epsilon * scale counts as zero
  bool coordinates = true;        // build output coordinates (false: counts and stats only)
  bool exact_coordinates = true;  // also rational coordinates (exact/filtered; fast: its doubles)
  int threads = 1;                // worker threads (output identical for any count)
  // Called now and then with the fraction done (0..1); may be empty.
  std::function<void(double)> progress;
};

// Where a new vertex lies in the input: on input edge (a, b) (a < b, vertex
// indices) or inside input triangle a.
struct VertexSupport {
  enum Kind : std::uint8_t { edge, face } kind;
  std::uint32_t a, b;
};

struct RemeshStats {
  std::size_t input_triangles = 0, input_points = 0;
  std::size_t final_triangles = 0, final_points = 0;
  std::size_t degenerate_input_triangles = 0;  // zero area: dropped and counted
  std::uint64_t nodes = 0, leaves = 0;
  int depth = 0;                                // deepest leaf
  std::size_t pieces = 0;                       // (triangle, leaf) pieces emitted
  std::array<std::uint64_t, kCaseCodeCount> cases{};  // pairs per case code
  // Filter statistics (filtered path): sign evaluations and exact fallbacks.
  std::uint64_t sign_evaluations = 0, exact_fallbacks = 0;
  double seconds_split = 0, seconds_assemble = 0, seconds_coordinates = 0, seconds_total = 0;
  Arithmetic arithmetic = Arithmetic::filtered;
  int threads = 1;
};

struct RemeshResult {
  Tree tree = Tree::uniform(RootKind::cube, {0, 0, 0}, 1);
  std::size_t input_points = 0;          // points[0..input_points) are the input's, as given
  std::vector<Vec3> points;              // double coordinates (empty if !coordinates)
  std::vector<RVec3> exact_points;       // rational coordinates (empty unless requested)
  std::vector<VertexSupport> support;    // per new vertex (index - input_points)
  std::vector<Tri> triangles;
  std::vector<NodeKey> node;             // leaf of each output triangle
  std::vector<std::uint32_t> source;     // input triangle of each output triangle
  std::vector<std::int32_t> kase;        // Case code of its (source, leaf) pair
  RemeshStats stats;
};

// Throws UsageError on bad options; InternalError on a bug.
RemeshResult remesh(const Mesh& mesh, const RemeshOptions& options);

}  // namespace tetratree
