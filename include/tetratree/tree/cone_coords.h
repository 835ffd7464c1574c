// Cone coordinates written once for every number type (double for the fast
// path, CGAL::Interval_nt for the filter, exact rationals for the oracle).
//
// Coordinates are kept unnormalised: (α, β, γ) are positive multiples of the
// true barycentric cone coordinates, which is all signs need. Child
// coordinates come from the parent's by the linear maps of DESIGN §1 (no new
// determinant per level): child 0 = (α−β−γ, 2β, 2γ), child 1 = (2α, β−γ−α, 2γ),
// child 2 = (2α, 2β, γ−α−β), centre = (β+γ−α, γ+α−β, α+β−γ).
#pragma once
#include <array>

#include "tetratree/tree/cone.h"

namespace tetratree {

template <class NT>
using Coords = std::array<NT, 3>;

// Coordinates of q = P − O in a cone: (A·q, B·q, C·q).
template <class NT>
Coords<NT> cone_coords(const Cone& cone, const std::array<NT, 3>& q) {
  Coords<NT> c;
  for (int i = 0; i < 3; ++i) {
    const IVec3& f = cone.form[i];
    c[i] = NT(static_cast<double>(f[0])) * q[0] + NT(static_cast<double>(f[1])) * q[1] +
           NT(static_cast<double>(f[2])) * q[2];
  }
  return c;
}

// The three split values: child 0 holds P iff s[0] >= 0, child 1 iff s[1] >= 0,
// child 2 iff s[2] >= 0, the centre child iff all three are <= 0.
template <class NT>
std::array<NT, 3> split_values(const Coords<NT>& c) {
  return {c[0] - c[1] - c[2], c[1] - c[2] - c[0], c[2] - c[0] - c[1]};
}

template <class NT>
Coords<NT> child_coords(const Coords<NT>& c, int child) {
  const NT &a = c[0], &b = c[1], &g = c[2];
  switch (child) {
    case 0: return {a - b - g, b + b, g + g};
    case 1: return {a + a, b - g - a, g + g};
    case 2: return {a + a, b + b, g - a - b};
    default: return {b + g - a, g + a - b, a + b - g};
  }
}

}  // namespace tetratree
