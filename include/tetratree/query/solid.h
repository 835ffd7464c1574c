// Exact point in solid on a closed exact model (DESIGN §7).
//
// For P ≠ O, only the triangles of the leaves holding P are tested (see
// index.h), with interval filters and exact rationals where a filter is
// uncertain:
//  1. P on one of them (closed triangle)             -> on_surface;
//  2. the ray beyond P, {O + t(P − O), t > 1}, meets them only at proper
//     crossings (through triangle interiors)          -> parity of its crossings;
//  3. else the segment O→P does (and O is not on the surface)
//                                                     -> status of O, flipped
//                                                        by its crossing parity;
//  4. else (the line through O and P meets an edge, a vertex, or lies in a
//     triangle's plane, on both sides of P): a general exact ray from P in a
//     fixed sequence of integer directions, each traversing only the leaves it
//     passes, the first direction whose every hit is proper decides by parity.
// The status of O is found once by step 4 (after an exact test of O against
// every triangle). "inside" means an odd number of crossings to infinity
// (nested or self-intersecting closed components follow the same rule).
#pragma once
#include <atomic>
#include <string>
#include <vector>

#include "tetratree/query/index.h"

namespace tetratree {

namespace query_detail {
struct Located;
}

enum class Side { inside, outside, on_surface };
const char* side_name(Side s);

// How queries were decided (counts, for the benchmarks and tests).
// Triangle tests the filter relative to O left open: near_filter, decided by
// the filter on the input doubles near P, or P a corner (undeformed exact
// models); exact_tests, those that went on to exact arithmetic (Mpzf on the
// input doubles, or rationals; other models: after intervals).
struct SolidCounters {
  std::size_t queries = 0, outward = 0, inward = 0, fallback = 0, exact_tests = 0, near_filter = 0;
};

class SolidQuery {
 public:
  // Throws InputError("model", ...) when the model is not closed (an edge
  // with an odd number of triangles), naming its boundary loops.
  explicit SolidQuery(const QueryIndex& index);

  Side apex_side() const { return apex_side_; }
  // Exact side of p. Thread-safe.
  Side side(const Vec3& p) const;
  std::vector<Side> sides(const std::vector<Vec3>& points, int threads = 1) const;
  SolidCounters counters() const;

 private:
  const QueryIndex* index_;
  Side apex_side_ = Side::outside;
  mutable std::atomic<std::size_t> queries_{0}, outward_{0}, inward_{0}, fallback_{0}, exact_{0}, near_{0};
  // pre: P's location, found ahead by sides() (or nothing).
  Side side_protected(const Vec3& p, SolidCounters& n, const query_detail::Located* pre = nullptr) const;
  void add(const SolidCounters& n) const;
};

}  // namespace tetratree
