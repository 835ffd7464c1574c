// The deformations a user gives (DESIGN §7): affine maps, new vectors for
// chosen rays, and fields evaluated on the rays. Everything is exact: numbers
// read from text are rationals (`0.1` is 1/10, `p/q` accepted), rotations are
// exactly orthogonal rational matrices, and a field's value at a ray is
// rationalised before it is applied.
//
// A deformation acts on a tree's current state (its apex and ray vectors, the
// standard ones or those of an earlier deformation), so deformations compose.
#pragma once
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "tetratree/numbers/exact.h"

namespace tetratree {

// x ↦ m·x + t (m by rows), exact.
struct AffineMap {
  std::array<RVec3, 3> m{RVec3{Rational(1), Rational(0), Rational(0)}, RVec3{Rational(0), Rational(1), Rational(0)},
                         RVec3{Rational(0), Rational(0), Rational(1)}};
  RVec3 t{Rational(0), Rational(0), Rational(0)};
  RVec3 linear(const RVec3& v) const;  // m·v
  RVec3 apply(const RVec3& p) const;   // m·p + t
  Rational det() const;
};
// b ∘ a (first a, then b).
AffineMap compose(const AffineMap& b, const AffineMap& a);

// A rotation about the axis (ax, ay, az) through `centre`, exactly orthogonal:
// the quaternion (w, ax, ay, az) with w a small rational close to
// |axis|·cot(θ/2), so the axis is exact and the angle is within ~1e-9 degrees
// of the one asked; `used_degrees` receives the angle actually used.
// Throws UsageError on a zero axis.
AffineMap rotation(const RVec3& axis, double degrees, const RVec3& centre, double* used_degrees = nullptr);
// Scale by (sx, sy, sz) about `centre`; translation by t.
AffineMap scaling(const RVec3& s, const RVec3& centre);
AffineMap translation(const RVec3& t);

// A field evaluated on each free ray r (current vector; its direction
// cosine s = r·k/(|r||k|) along the unit axis k, in double, then rationalised):
//   twist   r rotated about `axis` by amount·s degrees;
//   bend    r rotated about `axis` by amount·(r·along)/(|r||along|) degrees;
//   taper   r scaled by 1 + amount·s;
//   bulge   r scaled by 1 + amount·(1 − s²) (swells the waist around the axis).
enum class FieldKind { twist, bend, taper, bulge };
struct Field {
  FieldKind kind = FieldKind::twist;
  RVec3 axis{Rational(0), Rational(0), Rational(1)};
  RVec3 along{Rational(1), Rational(0), Rational(0)};  // bend only
  double amount = 0;
};
const char* field_name(FieldKind kind);
// The field's new vector for a ray whose current vector is r.
RVec3 field_image(const Field& field, const RVec3& r);

struct Deformation {
  enum class Kind { affine, rays, field } kind = Kind::affine;
  AffineMap affine;                          // kind affine: every point P ↦ affine(P)
  std::vector<std::pair<Vec3, RVec3>> rays;  // kind rays: (ray id, new vector) for chosen free rays
  Field field;                               // kind field
  std::string name;                          // what it is, for messages and reports
};

// Parsing exact numbers and the deformation files. Every reader throws
// InputError(file, "line N: problem").
//   vector "x,y,z" (commas and/or blanks) of exact numbers;
//   axis   "x", "y", "z" or a vector.
RVec3 parse_exact_vector(const std::string& text, const std::string& what);
RVec3 parse_axis(const std::string& text, const std::string& what);
// A 3×4 matrix file: three lines "m0 m1 m2 t" (commas or blanks; '#' comments).
AffineMap read_matrix_file(const std::string& path);
// One line of a ray file (see read_ray_file in deform.h): the id, then the
// vector, as `tetratree rays` writes them.
std::string ray_line(const Vec3& id, const RVec3& vector);
// The exact decimal form of a double (e.g. "0.5", "-1.25"; dyadic, so finite).
std::string exact_decimal(double x);

}  // namespace tetratree
