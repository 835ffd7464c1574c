// Compact node keys (64-bit; the ones tetratree makes fit in 32 bits).
//
// Layout, from the most significant set bit down: a sentinel 1 bit, the root
// index on 5 bits, then 2 bits per level below the root with the child index
// (0..3, as in cone.h). So a root r has key 32 + r (in 32..63), its child i has
// key (32 + r) * 4 + i, and so on. The depth of a key (root = 1) follows from
// its bit length: depth = (bit_width(key) - 6) / 2 + 1. Keys are unique across
// depths, and depth <= kMaxDepth keeps them under 2^32 (PLY's `uint`).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace tetratree {

using NodeKey = std::uint64_t;

constexpr int kMaxDepth = 14;  // TT depth, root = 1

namespace key_detail {
inline int bit_width(std::uint64_t x) { return x ? 64 - __builtin_clzll(x) : 0; }
[[noreturn]] void throw_invalid(NodeKey key);
}  // namespace key_detail

// (Inline: the remeshing's descent asks for depths and leaves per node.)
inline bool is_valid_key(NodeKey key) {
  const int w = key_detail::bit_width(key);
  return w >= 6 && (w - 6) % 2 == 0 && (w - 6) / 2 + 1 <= kMaxDepth;
}
// 1 for roots; throws UsageError if not a key.
inline int key_depth(NodeKey key) {
  if (!is_valid_key(key)) key_detail::throw_invalid(key);
  return (key_detail::bit_width(key) - 6) / 2 + 1;
}
NodeKey root_key(int root);                 // root in [0, 32)
NodeKey child_key(NodeKey parent, int child);
NodeKey parent_key(NodeKey key);            // precondition: depth(key) > 1
inline int key_root(NodeKey key) { return static_cast<int>((key >> (2 * (key_depth(key) - 1))) - 32); }
// Child indices from the root down (size depth - 1).
std::vector<int> key_path(NodeKey key);
// Human form "r5.0.3.1" (root 5, then children) and back (throws UsageError).
std::string key_to_string(NodeKey key);
NodeKey key_from_string(const std::string& s);

}  // namespace tetratree
