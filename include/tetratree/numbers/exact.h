// The exact number type of the oracle and of exact outputs, and conversions.
// Kept in one header so that only the translation units that need GMP see it.
#pragma once
#include <CGAL/Gmpq.h>

#include <array>
#include <string>

#include "tetratree/mesh/mesh.h"
#include "tetratree/numbers/ivec.h"

namespace tetratree {

using Rational = CGAL::Gmpq;
using RVec3 = std::array<Rational, 3>;

inline RVec3 to_rational(const Vec3& v) { return {Rational(v[0]), Rational(v[1]), Rational(v[2])}; }
// "p/q" in lowest terms, or "p" for integers.
std::string rational_to_string(const Rational& r);
// Parses "p/q", "p" (decimal integers, optional sign). Returns false on error.
bool rational_from_string(const std::string& s, Rational& out);
// Parses an exact number as a user writes it: "p/q", or a decimal with an
// optional exponent ("0.1" is 1/10, "-2.5e-3" is -1/400). Returns false on
// anything else (including "inf" and "nan").
bool exact_from_string(const std::string& s, Rational& out);
// Nearest double (round to nearest, ties to even).
double rational_to_double(const Rational& r);
// Whether triangle abc has zero area, decided exactly.
bool zero_area(const Vec3& a, const Vec3& b, const Vec3& c);
// The exact points that define new vertices (model.h NewVertex), computed on
// integers (the doubles over their least common power of two) with one
// reduction per coordinate, several times faster than step by step in
// Rational; the integers are kept per thread, so that a point allocates only
// its result. `offset`: P − O instead of P.
//   edge_plane_point: segment ab ∩ {n·(P − o) = 0}; false if ab is parallel
//                     to the plane (n·(b − a) = 0).
//   line_plane_point: the line {o + s·d} ∩ plane(abc); o itself when that
//                     plane holds o; false if d is parallel to the plane.
bool edge_plane_point(const Vec3& a, const Vec3& b, const Vec3& o, const IVec3& n, bool offset, RVec3& out);
bool line_plane_point(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& o, const IVec3& d, bool offset,
                      RVec3& out);
inline Vec3 to_double(const RVec3& v) {
  return {rational_to_double(v[0]), rational_to_double(v[1]), rational_to_double(v[2])};
}

}  // namespace tetratree
