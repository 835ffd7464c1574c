// The case taxonomy of DESIGN §3 for an (input triangle T, leaf cone C) pair.
//
// Counts: n_in = vertices of T strictly inside C, n_rays = rays of C piercing
// T's interior, n_faces = faces of C that T's edges cross. Generic pairs (no
// contact of T with C's boundary other than transversal crossings) get case
// 1..11 from the table below, or three_rays / unlisted. Pairs with a boundary
// contact are *special*: degenerated when a positive-area piece remains (it is
// split and degenerate pieces are removed), rejected when T only touches C.
//
//   n_in | n_rays = 0          | n_rays = 1        | n_rays = 2
//   0    | faces 2 → 7, 3 → 5  | 2 → 1, 3 → 6      | 2 → 2
//   1    | faces 1 → 3, 2 → 11 | 2 → 8             | 2 → 9
//   2    | faces 1 → 4         | 2 → 10            | —
#pragma once
#include <cstdint>
#include <string>

namespace tetratree {

// Integer codes are stable: they are written to output files.
enum class Case : std::int32_t {
  whole = 0,  // T lies whole in C: nothing to split
  c1 = 1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11,
  // Degenerated special cases (a positive-area piece is kept):
  vertex_on_boundary = 12,  // a vertex of T lies on a face or ray of C
  edge_on_ray = 13,         // an edge of T passes through a ray of C
  through_apex = 14,        // T contains the apex O
  coplanar = 15,            // T lies in a face plane of C and C wins the tie-break
  three_rays = 16,          // generic, all three rays pierce T (n_in = 0, n_faces = 0)
  unlisted = 17,            // generic, a count combination outside the table
  // Rejected special cases (nothing is emitted):
  rejected_touch = 20,      // T meets closed C in a point or a segment only
  rejected_coplanar = 21,   // T lies in a face plane of C and loses the tie-break
};

constexpr int kCaseCodeCount = 22;  // codes are in [0, kCaseCodeCount)

struct CaseCounts {
  int n_in = 0, n_rays = 0, n_faces = 0;
};

// Table lookup for a generic pair with n_in < 3: c1..c11, three_rays or unlisted.
Case generic_case(const CaseCounts& counts);

bool is_rejected(Case c);
bool is_special(Case c);  // codes >= 12
const char* case_name(Case c);  // "whole", "1".."11", "vertex_on_boundary", ...
bool is_case_code(int code);

}  // namespace tetratree
