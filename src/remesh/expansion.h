// Floating-point expansions (Shewchuk, "Adaptive precision floating-point
// arithmetic and fast robust geometric predicates", 1997): a value held
// exactly as a sum of non-overlapping doubles, increasing in magnitude, no
// zero components. Used by the filtered path for exact signs of input
// vertices and for correctly rounded output coordinates without GMP.
//
// Exactness needs round-to-nearest (callers set it) and no overflow or
// underflow; callers guard magnitudes (see `in_safe_range`). Capacity is
// fixed (no allocation): an operation that would exceed it clears `ok`, and
// the caller then falls back to exact rationals.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace tetratree::detail {

struct Expansion {
  static constexpr int kCapacity = 48;
  double c[kCapacity];
  int n = 0;
  bool ok = true;

  Expansion() {}
  explicit Expansion(double x) {
    if (x != 0) c[n++] = x;
  }
  // Copies move only the n components in use.
  Expansion(const Expansion& o) : n(o.n), ok(o.ok) { std::memcpy(c, o.c, sizeof(double) * static_cast<std::size_t>(n)); }
  Expansion& operator=(const Expansion& o) {
    n = o.n;
    ok = o.ok;
    std::memcpy(c, o.c, sizeof(double) * static_cast<std::size_t>(n));
    return *this;
  }
  void push(double x) {
    if (x == 0) return;
    if (n == kCapacity) {
      ok = false;
      return;
    }
    c[n++] = x;
  }
  int sign() const { return n == 0 ? 0 : (c[n - 1] > 0 ? 1 : -1); }
  // An approximation of the value (the components' sum, largest last).
  double estimate() const {
    double s = 0;
    for (int i = 0; i < n; ++i) s += c[i];
    return s;
  }
};

// a + b = s + e exactly (Knuth's two-sum).
inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bv = s - a, av = s - bv;
  e = (a - av) + (b - bv);
}

// a * b = p + e exactly (needs an exact fused multiply-add).
inline void two_product(double a, double b, double& p, double& e) {
  p = a * b;
  e = std::fma(a, b, -p);
}

// The same value in as few components as Shewchuk's compress gives
// (usually two or three: keeps the fixed capacity ample).
inline void compress(Expansion& e) {
  if (e.n < 2) return;
  double* h = e.c;
  int bottom = e.n - 1;
  double Q = e.c[bottom];
  for (int i = e.n - 2; i >= 0; --i) {
    const double now = e.c[i];
    const double Qnew = Q + now, q = now - (Qnew - Q);  // fast two-sum, |Q| >= |now|
    if (q != 0) {
      h[bottom--] = Qnew;
      Q = q;
    } else {
      Q = Qnew;
    }
  }
  int top = 0;
  for (int i = bottom + 1; i < e.n; ++i) {
    const double now = h[i];
    const double Qnew = now + Q, q = Q - (Qnew - now);
    if (q != 0) h[top++] = q;
    Q = Qnew;
  }
  h[top] = Q;
  e.n = (top == 0 && Q == 0) ? 0 : top + 1;
}

// h += b: Shewchuk's grow-expansion (with zero elimination) for each
// component of b, in place (grow writes at or below the index it reads),
// then compress.
inline void add(Expansion& h, const Expansion& b) {
  h.ok = h.ok && b.ok;
  for (int i = 0; i < b.n; ++i) {
    double q = b.c[i];
    int m = 0;
    for (int j = 0; j < h.n; ++j) {
      double s, err;
      two_sum(q, h.c[j], s, err);
      q = s;
      if (err != 0) h.c[m++] = err;
    }
    h.n = m;
    h.push(q);
  }
  compress(h);
}

inline Expansion sum(const Expansion& a, const Expansion& b) {
  Expansion h = a;
  add(h, b);
  return h;
}

inline Expansion negate(Expansion e) {
  for (int i = 0; i < e.n; ++i) e.c[i] = -e.c[i];
  return e;
}

inline Expansion difference(const Expansion& a, const Expansion& b) { return sum(a, negate(b)); }

// e * b (Shewchuk's scale-expansion with zero elimination).
inline Expansion scale(const Expansion& e, double b) {
  Expansion h;
  h.ok = e.ok;
  if (e.n == 0 || b == 0) return h;
  double q, hh;
  two_product(e.c[0], b, q, hh);
  h.push(hh);
  for (int i = 1; i < e.n; ++i) {
    double p1, p0, s, t;
    two_product(e.c[i], b, p1, p0);
    two_sum(q, p0, s, t);
    h.push(t);
    two_sum(p1, s, q, t);
    h.push(t);
  }
  h.push(q);
  return h;
}

// e * b for b a power of two (exact component by component, barring underflow).
inline Expansion scale_pow2(Expansion e, double b) {
  for (int i = 0; i < e.n; ++i) e.c[i] *= b;
  return e;
}

inline Expansion product(const Expansion& a, const Expansion& b) {
  Expansion h;
  h.ok = a.ok && b.ok;
  for (int i = 0; i < b.n; ++i) add(h, scale(a, b.c[i]));
  return h;
}

// a − b for doubles, exactly.
inline Expansion difference(double a, double b) {
  double s, e;
  two_sum(a, -b, s, e);
  Expansion h;
  h.push(e);
  h.push(s);
  return h;
}

// Whether x is zero or of a magnitude in [2^-lo, 2^hi].
inline bool in_safe_range(double x, int lo, int hi) {
  if (x == 0) return true;
  const double a = std::fabs(x);
  return a >= std::ldexp(1.0, -lo) && a <= std::ldexp(1.0, hi);
}

// Whether x's significand is even (its last bit is 0).
inline bool even(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return (bits & 1) == 0;
}

// The double nearest to N / D (ties to even), for exact expansions N and D
// (D ≠ 0), decided exactly: a candidate d from a corrected quotient, then
// the exact signs of N − m·D for the two rounding boundaries m = d ± ulp/2.
// False when undecided here (a candidate off by more than its cell,
// d outside [2^-700, 2^700], or capacity): the caller then rounds the exact
// rational. Precondition (exactness of every product below, d and the half
// gaps being at least 2^-753): every component of D is a multiple of 2^-320,
// |D| < 2^300 and |N| < 2^900.
inline bool round_quotient(const Expansion& N, const Expansion& D, double& out) {
  if (!N.ok || !D.ok || D.n == 0) return false;
  if (N.n == 0) {
    out = 0.0;
    return true;
  }
  const double dd = D.estimate();
  const double q0 = N.estimate() / dd;
  if (!in_safe_range(q0, 700, 700) || q0 == 0) return false;
  Expansion r = difference(N, scale(D, q0));  // exact: N − q0·D
  const double d = q0 + r.estimate() / dd;
  if (!in_safe_range(d, 700, 700) || d == 0) return false;
  if (d != q0) r = difference(N, scale(D, d));  // D·(x − d)
  // x rounds to d iff x − d lies strictly inside (−h_lo, h_hi), the half
  // gaps to d's neighbours (powers of two: exact component-wise products).
  const double h_hi = (std::nextafter(d, INFINITY) - d) * 0.5, h_lo = (d - std::nextafter(d, -INFINITY)) * 0.5;
  const int sd = D.sign();
  const int above = difference(r, scale_pow2(D, h_hi)).sign() * sd;  // sign of x − (d + h_hi)
  const int below = sum(r, scale_pow2(D, h_lo)).sign() * sd;         // sign of x − (d − h_lo)
  if (!r.ok || above > 0 || below < 0) return false;
  // On a boundary (a tie, common: midpoints of edges): ties to even.
  if (above == 0) out = even(d) ? d : std::nextafter(d, INFINITY);
  else if (below == 0) out = even(d) ? d : std::nextafter(d, -INFINITY);
  else out = d;
  return true;
}

}  // namespace tetratree::detail
