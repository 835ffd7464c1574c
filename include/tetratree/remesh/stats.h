// How a model was made: counts, case distribution, filter statistics and
// timings of one remesh run.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "tetratree/cases/cases.h"

namespace tetratree {

enum class Arithmetic { fast, filtered, exact };
const char* arithmetic_name(Arithmetic a);
Arithmetic arithmetic_from_name(const std::string& name);  // throws UsageError

struct RemeshStats {
  std::size_t input_triangles = 0, input_points = 0;
  std::size_t final_triangles = 0, final_points = 0;
  std::size_t degenerate_input_triangles = 0;  // zero area: dropped and counted
  std::uint64_t nodes = 0, leaves = 0;
  int depth = 0;                                // deepest leaf
  std::size_t pieces = 0;                       // (triangle, leaf) pieces emitted
  // Triangles whose descent started below the roots, at the deepest node
  // holding their three located vertices (RemeshOptions::locate_vertices;
  // counted by the split, not by the adaptive one-descent construction).
  std::size_t located_triangles = 0;
  std::array<std::uint64_t, kCaseCodeCount> cases{};  // pairs per case code
  // Filter statistics (filtered path): sign evaluations and exact fallbacks.
  std::uint64_t sign_evaluations = 0, exact_fallbacks = 0;
  // Output doubles rounded from exact rationals because the expansion
  // rounding could not decide (or was out of its range); the others were
  // rounded from the definitions without GMP.
  std::uint64_t coordinate_fallbacks = 0;
  // Phase timings (Driver::run): tree, split, number (vertex numbering and
  // piece renumbering), t_junctions (adaptive trees), triangulate,
  // coordinates (output doubles, exact points when asked or needed);
  // assemble = number + t_junctions + triangulate.
  double seconds_tree = 0, seconds_split = 0, seconds_number = 0, seconds_t_junctions = 0, seconds_triangulate = 0;
  double seconds_assemble = 0, seconds_coordinates = 0, seconds_total = 0;
  Arithmetic arithmetic = Arithmetic::filtered;
  int threads = 1;
};

}  // namespace tetratree
