// The verifier: proves properties 1–6 of DESIGN §2 on a model, independently
// of how the model was made. Every geometric predicate comes from CGAL's
// exact kernel (Exact_predicates_exact_constructions_kernel) on the model's
// rational points and on cone planes built from the tree's ray directions;
// nothing is shared with the remesher it checks. One function per property.
//
// Checks (names as reported):
//   structure       indices, sources, leaves of the recorded tree, valid case
//                   codes, input vertices kept as given, the input fingerprint
//   in_cone         (1) every triangle in its leaf's closed cone
//   tiling          (2) the triangles of each input triangle lie in it, keep its
//                   orientation, pair up along interior edges and have one
//                   simple boundary cycle on its edges (so they cover it once)
//   non_degenerate  (3) no zero-area triangle
//   conforming      (4) each new vertex lies inside one input edge or triangle
//                   (its recorded support and definition, when the model has
//                   them), exists once, is used by every triangle around its
//                   support; output edges have the valence of the input edge
//                   they lie on; topology (Euler characteristic, boundary
//                   loops, components, manifoldness) unchanged
//   minimal         (5) each (input triangle, leaf) piece is one polygon of k
//                   boundary vertices cut into k − 2 triangles; every new
//                   vertex is a corner of some piece
//   tie_break       (6) a piece lying in a face plane of its leaf is kept by
//                   the side whose inward normal is lexicographically positive
//   cases           the case code of every (input triangle, leaf) pair,
//                   recomputed from the input triangle and the leaf cone alone
//                   (cases.h taxonomy), equals the one the model carries
//
// Approximate models (model.approximate: doubles only, e.g. read from a PLY):
// the combinatorial facts (structure, edge pairing, valences, topology, piece
// polygons and k − 2, cases, tie-break) are proved exactly as above; the
// geometric ones are checked within the tolerance τ = 2·ulp(M), M the largest
// coordinate magnitude among the model's vertices and the apex (rounding each
// coordinate to nearest moves a point by at most (√3/2)·ulp(M) < τ): a vertex
// may lie up to τ outside its cone, its input triangle's plane or edges, or
// its recorded definition; a triangle thinner than 2τ (|cross|² ≤ 4τ²·L², L
// its longest edge) may be flipped or flat. Such triangles are listed, not
// failed; anything beyond τ fails. The report gives the largest deviation.
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "tetratree/mesh/mesh.h"
#include "tetratree/model/model.h"

namespace tetratree {

struct VerifyCheck {
  std::string name;
  std::size_t failures = 0;
  std::vector<std::string> examples;  // the first few failures, readable
};

struct VerifyReport {
  std::vector<VerifyCheck> checks;
  std::size_t triangles = 0, vertices = 0;
  // Approximate models: the tolerance used, the largest deviation found (a
  // distance beyond a cone face, an input triangle's plane or edge, or a
  // vertex definition), and the triangles that rounding made leave their cone,
  // flat (degenerate) or flipped (within the tolerance; listed, not failed).
  bool approximate = false;
  double tolerance = 0;
  double max_deviation = 0;
  std::vector<std::size_t> rounded_outside, rounded_degenerate, rounded_flipped;
  double seconds = 0;
  bool ok() const;
  std::size_t failures(const std::string& check) const;
  std::string text() const;  // multi-line readable report
};

struct VerifyOptions {
  int threads = 1;                        // worker threads (>= 1)
  std::function<void(double)> progress;   // fraction of the work done, 0..1
};

// Proves `model` against `input`, the mesh it was made from. Uses
// model.exact_points when they are there (approximate models: the doubles,
// read exactly); otherwise builds them from the new vertices' definitions.
// Cost: O(F log F) filtered exact predicates for F output triangles.
VerifyReport verify(const Model& model, const Mesh& input, const VerifyOptions& options = {});

// The case code (cases.h) of the pair (input triangle `triangle`, leaf cone
// `leaf`), from the triangle and the cone alone, with CGAL's exact kernel.
// Precondition: the triangle has positive area and a positive-area piece in
// the leaf (as every pair of a model has).
Case recompute_case(const Mesh& input, std::uint32_t triangle, const Tree& tree, NodeKey leaf);

}  // namespace tetratree
