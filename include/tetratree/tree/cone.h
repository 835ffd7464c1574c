// Tetra-cones: a cone with apex O spanned by three ray directions (a, b, c),
// det(a, b, c) > 0, and its subdivision into four children (DESIGN §1).
//
// Besides its rays a cone stores its three *face forms* A, B, C: integer
// vectors with A·(P−O) = λ α(P), B·(P−O) = λ β(P), C·(P−O) = λ γ(P) for one
// common λ > 0 (so A·a = B·b = C·c): the child recurrence of DESIGN §1 needs
// that common scale. A is the inward normal of the face opposite ray a.
// `plane` holds the same normals each reduced by its own gcd: the canonical
// data for sign tests and vertex keys. All exact small integers.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "tetratree/mesh/mesh.h"

namespace tetratree {

using IVec3 = std::array<std::int64_t, 3>;
// 128-bit integers for exact products of forms (a GCC/Clang extension).
__extension__ typedef __int128 int128;

// The two root families of DESIGN §1.
enum class RootKind { cube, octahedron };

struct Cone {
  std::array<Vec3, 3> ray;    // dyadic directions, exact in double
  std::array<IVec3, 3> form;   // inward face normals, form[i]·ray[j] = 0 for j != i, > 0 for j == i
  std::array<IVec3, 3> plane;  // form[i] / gcd(form[i])
};

// The 24 cube roots (face-major: +x, -x, +y, -y, +z, -z; four per face, in
// order around the face) or the 8 octant roots (octant bits x,y,z: bit set =
// negative). Rays ordered so det(a, b, c) > 0.
const std::vector<Cone>& root_cones(RootKind kind);

// The planes bounding the roots: six (x = ±y, y = ±z, z = ±x) for the cube,
// three coordinate planes for the octahedron. Every face of a root lies in one.
const std::vector<IVec3>& root_planes(RootKind kind);

// Child i (0..3) by the midpoints of the base (DESIGN §1): 0 = (a, m_ab, m_ca),
// 1 = (m_ab, b, m_bc), 2 = (m_ca, m_bc, c), 3 = (m_bc, m_ca, m_ab).
Cone child_cone(const Cone& parent, int i);

// The internal planes splitting a cone into its children, as forms on the
// parent (each reduced): split[0] = A−B−C (child 0 is where it is >= 0),
// split[1] = B−C−A, split[2] = C−A−B; the centre child is where all three
// are <= 0.
std::array<IVec3, 3> split_forms(const Cone& cone);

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
// det(a, b, c) of double directions, computed exactly (throws if inexact).
double exact_det(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace tetratree
