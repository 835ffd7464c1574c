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
#include "tetratree/numbers/ivec.h"

namespace tetratree {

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

// det(a, b, c) of double directions, computed exactly (throws if inexact).
double exact_det(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace tetratree
