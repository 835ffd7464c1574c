#include "tetratree/numbers/ivec.h"

#include <cstdlib>
#include <numeric>

#include "tetratree/error.h"

namespace tetratree {

IVec3 reduce(IVec3 v) {
  std::int64_t g = std::gcd(std::gcd(std::llabs(v[0]), std::llabs(v[1])), std::llabs(v[2]));
  if (g > 1)
    for (auto& x : v) x /= g;
  return v;
}

bool lex_positive(const IVec3& v) {
  for (auto x : v)
    if (x != 0) return x > 0;
  return false;
}

IVec3 canonical_direction(IVec3 v) {
  v = reduce(v);
  return lex_positive(v) ? v : neg(v);
}

IVec3 cross(const IVec3& a, const IVec3& b) {
  IVec3 r;
  const int i1[3] = {1, 2, 0}, i2[3] = {2, 0, 1};
  for (int i = 0; i < 3; ++i) {
    const int128 x = static_cast<int128>(a[i1[i]]) * b[i2[i]] -
                       static_cast<int128>(a[i2[i]]) * b[i1[i]];
    TETRATREE_CHECK(x <= INT64_MAX && x >= -INT64_MAX, "integer cross product overflow");
    r[i] = static_cast<std::int64_t>(x);
  }
  return r;
}

IVec3 add(const IVec3& a, const IVec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
IVec3 sub(const IVec3& a, const IVec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
IVec3 neg(const IVec3& a) { return {-a[0], -a[1], -a[2]}; }

}  // namespace tetratree
