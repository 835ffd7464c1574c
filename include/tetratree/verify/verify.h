// The verifier: proves properties 1–6 of DESIGN §2 on a model with exact
// arithmetic, independently of how the model was made (it re-derives every
// fact from the coordinates, the input mesh and the tree).
//
// Checks (names as reported):
//   structure       indices, sources, leaves of the recorded tree, case codes,
//                   input vertices kept as given
//   in_cone         (1) every triangle in its leaf's closed cone
//   tiling          (2) the triangles of each input triangle lie in it, keep its
//                   orientation, pair up along interior edges and sum to its area
//   non_degenerate  (3) no zero-area triangle
//   conforming      (4) each new vertex lies inside one input edge or triangle,
//                   exists once, is used by every triangle around its support;
//                   output edges have the valence of the input edge they lie
//                   on; topology (Euler characteristic, boundary loops,
//                   components, non-manifold edges) unchanged
//   minimal         (5) each (input triangle, leaf) piece is one polygon of k
//                   boundary vertices cut into k − 2 triangles; every new
//                   vertex is a corner of some piece
//   tie_break       (6) a piece lying in a face plane of its leaf is kept by
//                   the side whose inward normal is lexicographically positive
// Cost: O(F log F) exact rational operations for F output triangles.
#pragma once
#include <string>
#include <vector>

#include "tetratree/numbers/exact.h"
#include "tetratree/mesh/mesh.h"
#include "tetratree/tree/tree.h"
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
  // For double models: vertices of triangles outside their leaf's cone after
  // rounding, and the largest distance from the violated face plane.
  bool from_doubles = false;
  std::size_t rounded_outside_triangles = 0;
  double max_outside_distance = 0;
  bool ok() const;
  std::size_t failures(const std::string& check) const;
  std::string text() const;  // multi-line readable report
};

// A model to verify: coordinates (exact), triangles and provenance.
struct ModelView {
  const std::vector<RVec3>* points;
  const std::vector<Tri>* triangles;
  const std::vector<NodeKey>* node;
  const std::vector<std::uint32_t>* source;
  const std::vector<std::int32_t>* kase;  // may be null
};

// The verifier on a Model (exact points built from its definitions if absent).
VerifyReport verify(const Model& model, const Mesh& input);

VerifyReport verify_model(const ModelView& model, const Tree& tree, const Mesh& input, bool from_doubles = false);

}  // namespace tetratree
