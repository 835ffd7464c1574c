// Small exact integer vectors: the tree's ray directions scaled to integers,
// its face forms and planes, and the definitions of new vertices. Every
// operation is exact; cross() checks for overflow.
#pragma once
#include <array>
#include <cstdint>

namespace tetratree {

using IVec3 = std::array<std::int64_t, 3>;
// 128-bit integers for exact products of forms (a GCC/Clang extension).
__extension__ typedef __int128 int128;

// Integer helpers (exact; int64 is enough for depths <= kMaxDepth).
IVec3 reduce(IVec3 v);                      // divide by gcd of |components| (0 stays 0)
IVec3 canonical_direction(IVec3 v);         // reduce, then make first non-zero > 0
bool lex_positive(const IVec3& v);          // first non-zero component > 0
// u == v or u == −v, componentwise (cheaper than two std::array compares).
inline bool same_line(const IVec3& u, const IVec3& v) {
  return (u[0] == v[0] && u[1] == v[1] && u[2] == v[2]) || (u[0] == -v[0] && u[1] == -v[1] && u[2] == -v[2]);
}
// The sign-normalised (lexicographically positive) one of ±v, no gcd: the
// canonical form of an already reduced vector (sign tests' forms are).
inline IVec3 lex_normalized(const IVec3& v) {
  for (auto x : v)
    if (x != 0) return x > 0 ? v : IVec3{-v[0], -v[1], -v[2]};
  return v;
}
IVec3 cross(const IVec3& a, const IVec3& b);  // throws InternalError on overflow
IVec3 add(const IVec3& a, const IVec3& b);
IVec3 sub(const IVec3& a, const IVec3& b);
IVec3 neg(const IVec3& a);
}  // namespace tetratree
