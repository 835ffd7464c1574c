// Cross-checking the fast path against exact arithmetic (DESIGN §4): the same
// input through both, and every disagreement reported.
#pragma once
#include <array>
#include <string>

#include "tetratree/tree/location.h"
#include "tetratree/remesh/remesh.h"
#include "tetratree/verify/verify.h"

namespace tetratree {

struct CrossCheckReport {
  // The reference is an independent classification on CGAL's exact kernel
  // (verify.h: oracle_locations, oracle_pairs), not the engine's exact path.
  // Point location of the input vertices, by their exact class at the leaves
  // (inside, on_face, on_ray, apex; a vertex is classed by its most special
  // location): how many there are and how many the fast path gets wrong (a
  // different set of leaves or a different location in one of them).
  std::array<std::size_t, 4> points{}, point_disagreements{};
  // (input triangle, leaf) pairs: the reference's count; present in both with
  // different case codes, present only in the reference, only in the fast model.
  std::size_t pairs = 0, case_disagreements = 0, missing_in_fast = 0, extra_in_fast = 0;
  // Pairs of the exact (filtered) model missing, extra or with another case
  // than the reference's: must be 0.
  std::size_t exact_pair_disagreements = 0;
  // Input triangles whose number of pieces differs.
  std::size_t piece_count_disagreements = 0;
  std::size_t exact_triangles = 0, exact_points = 0, fast_triangles = 0, fast_points = 0;
  VerifyReport fast_verify;   // the fast output, read exactly
  VerifyReport exact_verify;  // the filtered (exact) output: must hold
  RemeshStats exact_stats, fast_stats;
  std::size_t total_point_disagreements() const;
  std::string text() const;
};

// Runs options' tree with the fast path (options.epsilon) and the filtered
// path (exact results), compares the fast one with the exact-kernel
// reference, and verifies both outputs.
CrossCheckReport cross_check(const Mesh& mesh, const RemeshOptions& options);

// Class index of a location for the report: 0 inside, 1 face, 2 ray, 3 apex.
int location_class(Location l);
extern const char* const kLocationClassNames[4];

}  // namespace tetratree
