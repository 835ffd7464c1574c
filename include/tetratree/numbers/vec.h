// Three-vector arithmetic written once for every number type (double,
// CGAL::Interval_nt, exact rationals) and for integer forms (IVec3).
#pragma once
#include <array>

#include "tetratree/numbers/ivec.h"

namespace tetratree::vec {

template <class NT>
std::array<NT, 3> sub(const std::array<NT, 3>& a, const std::array<NT, 3>& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
template <class NT>
std::array<NT, 3> add(const std::array<NT, 3>& a, const std::array<NT, 3>& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
template <class NT>
std::array<NT, 3> cross(const std::array<NT, 3>& a, const std::array<NT, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class NT>
NT dot(const std::array<NT, 3>& a, const std::array<NT, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
// a · g for an integer form g (exact in NT: forms are small integers).
template <class NT>
NT dot(const std::array<NT, 3>& a, const IVec3& g) {
  return a[0] * NT(static_cast<double>(g[0])) + a[1] * NT(static_cast<double>(g[1])) +
         a[2] * NT(static_cast<double>(g[2]));
}
template <class NT>
bool is_zero(const std::array<NT, 3>& v) {
  return v[0] == 0 && v[1] == 0 && v[2] == 0;
}

}  // namespace tetratree::vec
