// The exact output of a remeshing: rational coordinates and per-face
// provenance, plus the tree it was made with, in a small text format that the
// verifier reads back. Format (".ttx", one item per line, '#' comments):
//
//   tetratree-exact 1
//   roots cube|octahedron
//   apex X Y Z                  rationals, the apex exactly
//   depth D                     uniform tree, or:
//   leaves N K1 K2 ... KN       adaptive tree: its leaf keys (node_key.h)
//   input_points N              vertices [0, N) are the input's, as given
//   vertices M                  then M lines "X Y Z"
//   triangles F                 then F lines "A B C NODE SOURCE CASE"
//   end
//
// A rational is "P" or "P/Q" in decimal, Q > 0 (lowest terms on write).
#pragma once
#include <string>
#include <vector>

#include "tetratree/numbers/exact.h"
#include "tetratree/remesh/remesh.h"
#include "tetratree/tree/tree.h"

namespace tetratree {

struct ExactModel {
  RootKind roots = RootKind::cube;
  Vec3 apex{0, 0, 0};
  int depth = 0;                // > 0: uniform
  std::vector<NodeKey> leaves;  // adaptive: the leaves
  std::size_t input_points = 0;
  std::vector<RVec3> points;
  std::vector<Tri> triangles;
  std::vector<NodeKey> node;
  std::vector<std::uint32_t> source;
  std::vector<std::int32_t> kase;
  Tree tree() const;  // throws UsageError if the description is inconsistent
};

// Throws UsageError if the result has no exact coordinates; OutputError on I/O.
void write_exact_model(const std::string& path, const Model& result);
// Throws InputError naming the file and the line on any problem.
ExactModel read_exact_model(const std::string& path);

// Header comments recorded in an output PLY so that it describes its tree:
// "tetratree <Tree::describe()>" and, for adaptive trees, "tetratree-leaves K1 K2 ...".
std::vector<std::string> tree_comments(const Tree& tree);
// Rebuilds the tree from those comments (throws InputError if absent or bad).
Tree tree_from_comments(const std::string& file, const std::vector<std::string>& comments);

}  // namespace tetratree
