#include "tetratree/deform/deformation.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>

#include "tetratree/error.h"
#include "tetratree/io/text_lines.h"
#include "tetratree/numbers/vec.h"

namespace tetratree {

namespace {

const double kPi = 3.14159265358979323846;

// The continued-fraction convergent of x with denominator at most 2^24 that
// is within 1e-13·max(1, |x|) of it (or the last one before the bound).
Rational approximate(double x) {
  if (!std::isfinite(x)) throw UsageError("a deformation parameter is not finite");
  if (std::fabs(x) > 1e15) return Rational(std::nearbyint(x));
  const double tol = 1e-13 * std::max(1.0, std::fabs(x));
  // Convergents p/q in 64-bit integers: |p| <= 1e15·2^24 < 2^63.
  std::int64_t p0 = 0, q0 = 1, p1 = 1, q1 = 0, bp = static_cast<std::int64_t>(std::floor(x)), bq = 1;
  double r = x;
  for (int it = 0; it < 64; ++it) {
    const double a = std::floor(r);
    if (std::fabs(a) > 1e15) break;
    const auto ai = static_cast<std::int64_t>(a);
    const std::int64_t p2 = ai * p1 + p0, q2 = ai * q1 + q0;
    if (q2 > (1 << 24)) break;
    bp = p2;
    bq = q2;
    if (std::fabs(static_cast<double>(p2) / static_cast<double>(q2) - x) <= tol) break;
    const double frac = r - a;
    if (frac <= 0) break;
    r = 1.0 / frac;
    p0 = p1; q0 = q1; p1 = p2; q1 = q2;
  }
  return Rational(CGAL::Gmpz(static_cast<long>(bp)), CGAL::Gmpz(static_cast<long>(bq)));
}

double norm_d(const RVec3& v) {
  const Vec3 d = to_double(v);
  return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

// Direction cosine of r along k, in double.
double cosine(const RVec3& r, const RVec3& k) {
  const Vec3 a = to_double(r), b = to_double(k);
  const double n = norm_d(r) * norm_d(k);
  if (!(n > 0)) return 0;
  return (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / n;
}

std::vector<std::string> tokens(const std::string& text) {
  std::string t = text;
  for (char& c : t)
    if (c == ',' || c == '\t' || c == '\r') c = ' ';
  std::istringstream s(t);
  std::vector<std::string> out;
  for (std::string w; s >> w;) out.push_back(w);
  return out;
}

Rational number(const std::string& w, const std::string& where) {
  Rational r;
  if (!exact_from_string(w, r)) {
    const std::string l = [&] {
      std::string x = w;
      for (char& c : x) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      return x;
    }();
    if (l.find("inf") != std::string::npos || l.find("nan") != std::string::npos)
      throw UsageError(where + "number '" + w + "' is not finite");
    throw UsageError(where + "bad number '" + w + "' (expected a decimal or p/q)");
  }
  return r;
}

// Every data line of a deformation file as `count` exact numbers:
// f(line number, words, numbers). Throws InputError(path, "line N: ...") for
// another count (`expected` says what is expected), a bad number, or a
// UsageError from f.
void for_each_number_line(
    const std::string& path, std::size_t count, const std::string& expected,
    const std::function<void(std::size_t, const std::vector<std::string>&, const std::vector<Rational>&)>& f) {
  std::ifstream in = open_text_file(path);
  for_each_data_line(in, path, [&](const std::string& line, std::size_t no) {
    const auto w = tokens(line);
    if (w.size() != count) throw UsageError(std::to_string(w.size()) + " numbers (expected " + expected + ")");
    std::vector<Rational> x(count);
    for (std::size_t k = 0; k < count; ++k) x[k] = number(w[k], "");
    f(no, w, x);
  });
}

}  // namespace

RVec3 AffineMap::linear(const RVec3& v) const {
  return {vec::dot(m[0], v), vec::dot(m[1], v), vec::dot(m[2], v)};
}
RVec3 AffineMap::apply(const RVec3& p) const { return vec::add(linear(p), t); }
Rational AffineMap::det() const { return vec::dot(m[0], vec::cross(m[1], m[2])); }

AffineMap compose(const AffineMap& b, const AffineMap& a) {
  AffineMap c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c.m[i][j] = b.m[i][0] * a.m[0][j] + b.m[i][1] * a.m[1][j] + b.m[i][2] * a.m[2][j];
  c.t = b.apply(a.t);
  return c;
}

AffineMap rotation(const RVec3& axis, double degrees, const RVec3& centre, double* used_degrees) {
  if (vec::is_zero(axis)) throw UsageError("rotation axis is zero");
  if (!std::isfinite(degrees)) throw UsageError("rotation angle is not finite");
  AffineMap r;
  const double turns = degrees / 360.0;
  if (turns == std::floor(turns)) {  // a whole number of turns: the identity
    if (used_degrees) *used_degrees = degrees;
    return r;
  }
  // Quaternion (w, x, y, z), w ≈ |k| cot(θ/2): tan(φ/2) = |k|/w.
  const double half = degrees * kPi / 360.0, len = norm_d(axis);
  const double c = std::cos(half), s = std::sin(half);
  const Rational w = std::fabs(c) < 1e-300 ? Rational(0) : approximate(len * c / s);
  const Rational &x = axis[0], &y = axis[1], &z = axis[2];
  const Rational ww = w * w, xx = x * x, yy = y * y, zz = z * z, n = ww + xx + yy + zz;
  const Rational two(2);
  r.m[0] = {(ww + xx - yy - zz) / n, two * (x * y - w * z) / n, two * (x * z + w * y) / n};
  r.m[1] = {two * (x * y + w * z) / n, (ww - xx + yy - zz) / n, two * (y * z - w * x) / n};
  r.m[2] = {two * (x * z - w * y) / n, two * (y * z + w * x) / n, (ww - xx - yy + zz) / n};
  r.t = vec::sub(centre, r.linear(centre));
  if (used_degrees) {
    double phi = 2.0 * std::atan2(len, rational_to_double(w)) * 180.0 / kPi;  // (0, 360)
    const double base = std::floor(turns) * 360.0;                               // keep the asked turn count
    phi += base;
    if (phi - degrees > 180) phi -= 360;
    if (degrees - phi > 180) phi += 360;
    *used_degrees = phi;
  }
  return r;
}

AffineMap scaling(const RVec3& s, const RVec3& centre) {
  AffineMap a;
  for (int i = 0; i < 3; ++i) a.m[i][i] = s[i];
  a.t = vec::sub(centre, a.linear(centre));
  return a;
}

AffineMap translation(const RVec3& t) {
  AffineMap a;
  a.t = t;
  return a;
}

const char* field_name(FieldKind kind) {
  switch (kind) {
    case FieldKind::twist: return "twist";
    case FieldKind::bend: return "bend";
    case FieldKind::taper: return "taper";
    case FieldKind::bulge: return "bulge";
  }
  return "?";
}

RVec3 field_image(const Field& f, const RVec3& r) {
  const RVec3 zero{Rational(0), Rational(0), Rational(0)};
  const double s = cosine(r, f.axis);
  switch (f.kind) {
    case FieldKind::twist: return rotation(f.axis, f.amount * s, zero).linear(r);
    case FieldKind::bend: return rotation(f.axis, f.amount * cosine(r, f.along), zero).linear(r);
    case FieldKind::taper: {
      const Rational k = approximate(1.0 + f.amount * s);
      return {k * r[0], k * r[1], k * r[2]};
    }
    case FieldKind::bulge: {
      const Rational k = approximate(1.0 + f.amount * (1.0 - s * s));
      return {k * r[0], k * r[1], k * r[2]};
    }
  }
  return r;
}

RVec3 parse_exact_vector(const std::string& text, const std::string& what) {
  const auto w = tokens(text);
  if (w.size() != 3) throw UsageError(what + ": bad vector '" + text + "' (expected x,y,z)");
  return {number(w[0], what + ": "), number(w[1], what + ": "), number(w[2], what + ": ")};
}

RVec3 parse_axis(const std::string& text, const std::string& what) {
  if (text == "x" || text == "X") return {Rational(1), Rational(0), Rational(0)};
  if (text == "y" || text == "Y") return {Rational(0), Rational(1), Rational(0)};
  if (text == "z" || text == "Z") return {Rational(0), Rational(0), Rational(1)};
  const RVec3 a = parse_exact_vector(text, what);
  if (vec::is_zero(a)) throw UsageError(what + ": the axis is zero");
  return a;
}

AffineMap read_matrix_file(const std::string& path) {
  AffineMap a;
  std::size_t row = 0;
  for_each_number_line(path, 4, "4: m0 m1 m2 t", [&](std::size_t, const std::vector<std::string>&, const std::vector<Rational>& x) {
    if (row == 3) throw UsageError("more than three rows (expected a 3x4 matrix)");
    a.m[row] = {x[0], x[1], x[2]};
    a.t[row] = x[3];
    ++row;
  });
  if (row < 3) throw InputError(path, std::to_string(row) + " rows (expected a 3x4 matrix)");
  const Rational d = a.det();
  if (d <= 0)
    throw InputError(path, "determinant " + rational_to_string(d) +
                               (d == 0 ? " (the map collapses space)" : " < 0 (a reflection)"));
  return a;
}

std::string exact_decimal(double x) {
  int k = 0;
  while (k < 1100 && std::ldexp(x, k) != std::floor(std::ldexp(x, k))) ++k;
  char buf[1400];
  std::snprintf(buf, sizeof buf, "%.*f", k, x);
  return buf;
}

std::string ray_line(const Vec3& id, const RVec3& v) {
  return exact_decimal(id[0]) + "," + exact_decimal(id[1]) + "," + exact_decimal(id[2]) + " " +
         rational_to_string(v[0]) + "," + rational_to_string(v[1]) + "," + rational_to_string(v[2]);
}

}  // namespace tetratree

// (Declared in deform.h: it checks ids against a tree's rays.)
#include "tetratree/deform/deform.h"

namespace tetratree {

std::vector<std::pair<Vec3, RVec3>> read_ray_file(const std::string& path, const TreeRays& rays) {
  std::vector<std::pair<Vec3, RVec3>> out;
  std::vector<std::size_t> given(rays.ids.size(), 0);  // line that gave each ray
  for_each_number_line(path, 6, "6: the ray id x,y,z then its vector x,y,z",
                       [&](std::size_t no, const std::vector<std::string>& w, const std::vector<Rational>& x) {
    Vec3 id;
    bool dyadic = true;
    for (std::size_t k = 0; k < 3; ++k) {
      id[k] = rational_to_double(x[k]);
      dyadic = dyadic && Rational(id[k]) == x[k];
    }
    const long i = dyadic ? rays.find(id) : -1;
    if (i < 0) throw UsageError("unknown ray id " + w[0] + "," + w[1] + "," + w[2] + " (see tetratree rays)");
    const auto iu = static_cast<std::size_t>(i);
    if (rays.hanging[iu])
      throw UsageError("ray " + ray_line(id, {x[3], x[4], x[5]}).substr(0, ray_line(id, {x[3], x[4], x[5]}).find(' ')) +
                       " hangs on a larger leaf's edge: it is derived, not given");
    if (given[iu]) throw UsageError("ray given twice (first on line " + std::to_string(given[iu]) + ")");
    given[iu] = no;
    const RVec3 v{x[3], x[4], x[5]};
    if (vec::is_zero(v)) throw UsageError("zero vector");
    out.push_back({id, v});
  });
  if (out.empty()) throw InputError(path, "no rays");
  return out;
}

}  // namespace tetratree
