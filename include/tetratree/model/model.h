// The exact model (DESIGN §2) as one object: the tree, the input points, the
// new vertices with their support and definition, and the output triangles
// with their leaf, source and case. `remesh` returns it; `read_model` and
// `write_model` (tetratree/io/model_io.h) read and write it as .ttx (exact
// text), .ttb (exact binary) and .ply (doubles: an *approximate* model);
// `verify` (tetratree/verify/verify.h) proves it; deformation, updates and
// queries take and return it.
//
// Vertex numbering: points[0, input_points) are the input's, as given, in the
// input's order; points[input_points + i] is new vertex i, described by
// new_vertices[i].
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tetratree/mesh/mesh.h"
#include "tetratree/numbers/exact.h"
#include "tetratree/remesh/stats.h"
#include "tetratree/tree/tree.h"

namespace tetratree {

// Where a new vertex lies in the input: inside input edge (a, b) (a < b,
// vertex indices) or inside input triangle a (b = 0); `unknown` in models read
// from files that do not record it (a version-1 .ttx, a plain PLY): the
// verifier derives supports from the coordinates anyway.
struct VertexSupport {
  enum Kind : std::uint8_t { edge, face, unknown } kind;
  std::uint32_t a, b;
  bool operator==(const VertexSupport& o) const { return kind == o.kind && a == o.a && b == o.b; }
};

// A new vertex: its support and its definition, the tree primitive through O
// that cuts the support there (all in the *original* tree's frame):
//   edge support: `dir` is the normal n of a tree plane through O; the vertex
//                 is edge (a, b) ∩ {P : n·(P − O) = 0}; where several tree
//                 planes meet there (a tree ray, or O), the least
//                 lexicographically normalised normal among those not
//                 containing the edge (one definition per vertex);
//   face support: `dir` is the direction d of a tree line through O; the
//                 vertex is {O + s·d} ∩ plane(triangle a), or O itself when
//                 that plane holds O (the triangle passes through the apex).
// `dir` is a small exact integer vector, reduced by its gcd.
struct NewVertex {
  VertexSupport support;
  IVec3 dir;
  bool operator==(const NewVertex& o) const { return support == o.support && dir == o.dir; }
};

// A mesh's identity, recorded in model files so that a model can be matched to
// its input at once: the counts and a 64-bit hash (FNV-1a over the vertices'
// double bits and the triangles' indices, in order).
struct Fingerprint {
  std::uint64_t points = 0, triangles = 0, hash = 0;
  bool operator==(const Fingerprint& o) const { return points == o.points && triangles == o.triangles && hash == o.hash; }
  bool operator!=(const Fingerprint& o) const { return !(*this == o); }
};
Fingerprint fingerprint(const Mesh& mesh);
// fingerprint(a), fingerprint(b) in about the time of one.
std::pair<Fingerprint, Fingerprint> fingerprints(const Mesh& a, const Mesh& b);
std::string fingerprint_hex(std::uint64_t hash);  // 16 lower-case hex digits

// A deformed tree (DESIGN §7): the new apex and a new exact vector for every
// ray of the tree, by ray id (the ray's standard vector: a point of the cube
// [-1,1]^3's surface, or of the octahedron |x|+|y|+|z| = 1), sorted by id.
// The model's triangles then hold the *deformed* coordinates; new_vertices
// keep their definitions in the original frame.
struct DeformedTree {
  RVec3 apex;
  std::vector<std::pair<Vec3, RVec3>> rays;  // (ray id, deformed vector), ids sorted
};

struct Model {
  Tree tree = Tree::uniform(RootKind::cube, {0, 0, 0}, 1);
  std::optional<DeformedTree> deformed;  // set once the tree was deformed
  Fingerprint input;                     // of the mesh this model was made from
  std::size_t input_points = 0;          // points[0, input_points) are the input's, as given
  std::vector<NewVertex> new_vertices;   // one per new vertex
  std::vector<Vec3> points;              // double coordinates, every vertex (may be empty: counts only)
  std::vector<RVec3> exact_points;       // rational coordinates (empty until built or read)
  // True when the coordinates are known only as doubles (a model read back
  // from a PLY): exact_points then hold those doubles and prove nothing about
  // the exact model; `verify` checks geometry within a tolerance.
  bool approximate = false;
  std::vector<Tri> triangles;
  std::vector<NodeKey> node;            // leaf of each output triangle
  std::vector<std::uint32_t> source;    // input triangle of each output triangle
  std::vector<std::int32_t> kase;       // Case code (cases.h) of its (source, leaf) pair
  RemeshStats stats;                    // how it was made (remesh only)

  std::size_t vertex_count() const { return input_points + new_vertices.size(); }
};

// The exact position of new vertex i from its definition (original frame).
// Precondition: `input` is the mesh the model was made from.
RVec3 exact_new_vertex(const Model& model, const Mesh& input, std::size_t i);

// Fills model.exact_points from the definitions (input points exactly as
// given, new vertices by exact_new_vertex) unless they are already there.
// Throws UsageError on a deformed or approximate model without exact points.
void build_exact_points(Model& model, const Mesh& input, int threads = 1);

}  // namespace tetratree
