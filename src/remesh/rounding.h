// Correctly rounded output coordinates, filter stage: the coordinate is
// evaluated in x87 extended precision (64-bit significand) with a running
// error bound (each value carries e >= |exact - v|), and its nearest double
// is certain when the whole interval [v - e, v + e] lies strictly between
// the two rounding boundaries around one double. Eleven bits more than a
// double decide nearly every coordinate; exact ties (midpoints) and near
// ties are left to the exact expansions (FilteredPath::round_point).
//
// Error model: the x87 unit rounds to nearest with a 64-bit significand
// (checked at each call: the control word's rounding field, and a sum that
// only 64-bit precision gets right, which also catches emulators such as
// valgrind that compute x87 operations in double; otherwise nothing is
// decided here). One operation on exact operands then errs by at most 2^-64
// of its exact result, hence by at most 2^-64·(1 + 2^-63) of the computed
// one (kDelta). Inputs are doubles (exact). The bounds' own arithmetic
// rounds too: all its terms are non-negative sums, products and quotients
// (relative error 2^-64 each, a few dozen operations), covered by inflating
// the final bound by 2^-40. No overflow or underflow: callers guard
// magnitudes (coordinates in [2^-100, 2^100] or zero, forms <= 2^40), and
// extended precision's exponent range is far wider than a double's.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

namespace tetratree::detail {

struct Approx {
  long double v, e;  // |exact − v| <= e
};

namespace rounding {

constexpr long double kDelta = 0x1.0000000000001p-64L;

inline Approx exact(double x) { return {static_cast<long double>(x), 0.0L}; }
// A coordinate known exactly: a zero is +0.0, as the exact stages round it
// (the input may hold −0.0).
inline double known(double x) { return x == 0 ? 0.0 : x; }
inline Approx add(const Approx& a, const Approx& b) {
  const long double v = a.v + b.v;
  return {v, a.e + b.e + kDelta * std::fabs(v)};
}
inline Approx sub(const Approx& a, const Approx& b) {
  const long double v = a.v - b.v;
  return {v, a.e + b.e + kDelta * std::fabs(v)};
}
inline Approx mul(const Approx& a, const Approx& b) {
  const long double v = a.v * b.v;
  return {v, std::fabs(a.v) * b.e + std::fabs(b.v) * a.e + a.e * b.e + kDelta * std::fabs(v)};
}
// a / b, false when b's error is not small against it (then |B| >= 3|b.v|/4).
// |A/B − a.v/b.v| <= (|a.v/b.v|·b.e + a.e) / (|b.v| − b.e).
inline bool div(const Approx& a, const Approx& b, Approx& out) {
  const long double bb = std::fabs(b.v);
  if (!(b.e * 4 <= bb) || bb == 0) return false;
  const long double v = a.v / b.v;
  out = {v, (std::fabs(v) * (1 + kDelta) * b.e + a.e) / (bb - b.e) + kDelta * std::fabs(v)};
  return true;
}

// Whether extended operations round to nearest with a 64-bit significand.
inline bool extended_precision() {
#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
  static_assert(__LDBL_MANT_DIG__ == 64, "x87 extended precision");
  unsigned short cw;
  __asm__ volatile("fnstcw %0" : "=m"(cw));
  if ((cw & 0x0f00) != 0x0300) return false;  // precision 64 bits, rounding to nearest
  volatile long double one = 1.0L, tiny = 0x1p-63L;
  return (one + tiny) - one == tiny;
#else
  return false;
#endif
}

// The double nearest to the exact value x stands for, when certain. The
// boundaries m = d ± ulp/2 are exact in extended precision, and so are
// x.v − m (Sterbenz: x.v within a factor 2 of m, d normal), so the tests
// are exact comparisons.
inline bool nearest(const Approx& x, double& out) {
  const long double e = x.e * (1 + 0x1p-40L);
  if (!(e < std::fabs(x.v))) return false;  // also NaN
  const double d = static_cast<double>(x.v);
  if (!std::isnormal(d)) return false;
  // d's neighbours, one larger and one smaller in magnitude (d normal: its
  // bits ± 1, no libm call).
  std::uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  const std::uint64_t larger_bits = bits + 1, smaller_bits = bits - 1;
  double larger, smaller;
  std::memcpy(&larger, &larger_bits, sizeof larger);
  std::memcpy(&smaller, &smaller_bits, sizeof smaller);
  if (!std::isfinite(larger)) return false;
  const long double m1 = (static_cast<long double>(d) + larger) * 0.5L, m2 = (static_cast<long double>(d) + smaller) * 0.5L;
  const long double lo = d > 0 ? m2 : m1, hi = d > 0 ? m1 : m2;
  if (!(x.v - lo > e && hi - x.v > e)) return false;
  out = d;
  return true;
}

}  // namespace rounding

// P's coordinates for P on the input edge (pu, pv) and the plane
// f·(P − O) = 0: P_i = pu_i + (pv_i − pu_i)·t, t = fu / f·(pu − pv) with
// fu = f·(pu − O) (the same value as the expansions' (pu_i·fv − pv_i·fu) /
// (fv − fu), better conditioned: t's error is scaled by the edge's length).
// A coordinate known exactly needs no arithmetic: P_k = O_k when f is along
// axis k, P_k = pu_k when the edge keeps coordinate k. False when a
// coordinate is not decided (or x87 is not in extended precision).
template <class IntVec>
bool round_edge_plane(const double* pu, const double* pv, const double* o, const IntVec& f, double* out) {
  using namespace rounding;
  if (!extended_precision()) return false;
  Approx fu{0, 0}, den{0, 0};
  int nonzero = 0, axis = 0;
  for (int j = 0; j < 3; ++j) {
    if (f[j] == 0) continue;
    ++nonzero, axis = j;
    const Approx g = exact(static_cast<double>(f[j]));
    fu = add(fu, mul(g, sub(exact(pu[j]), exact(o[j]))));
    den = add(den, mul(g, sub(exact(pu[j]), exact(pv[j]))));
  }
  Approx t;
  if (!div(fu, den, t)) return false;
  for (int i = 0; i < 3; ++i) {
    if (nonzero == 1 && i == axis) {
      out[i] = known(o[i]);
      continue;
    }
    if (pu[i] == pv[i]) {
      out[i] = known(pu[i]);
      continue;
    }
    if (!nearest(add(exact(pu[i]), mul(sub(exact(pv[i]), exact(pu[i])), t)), out[i])) return false;
  }
  return true;
}

// P's coordinates for P on the line O + s·d and the plane of (a, b, c):
// s = n·(a − O) / n·d with n = (b − a) × (c − a), P_i = O_i + d_i·s
// (P_k = O_k exactly when d_k = 0).
template <class IntVec>
bool round_line_plane(const double* a, const double* b, const double* c, const double* o, const IntVec& d,
                      double* out) {
  using namespace rounding;
  if (!extended_precision()) return false;
  Approx e1[3], e2[3];
  for (int i = 0; i < 3; ++i) e1[i] = sub(exact(b[i]), exact(a[i])), e2[i] = sub(exact(c[i]), exact(a[i]));
  Approx den{0, 0}, m{0, 0};
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const Approx n = sub(mul(e1[j], e2[k]), mul(e1[k], e2[j]));
    if (d[i] != 0) den = add(den, mul(n, exact(static_cast<double>(d[i]))));
    m = add(m, mul(n, sub(exact(a[i]), exact(o[i]))));
  }
  Approx s;
  if (!div(m, den, s)) return false;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) {
      out[i] = known(o[i]);
      continue;
    }
    if (!nearest(add(exact(o[i]), mul(exact(static_cast<double>(d[i])), s)), out[i])) return false;
  }
  return true;
}

}  // namespace tetratree::detail
