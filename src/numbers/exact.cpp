#include "tetratree/numbers/exact.h"

#include <gmp.h>
#include <mpfr.h>

#include <cctype>
#include <cmath>
#include <initializer_list>

#include "tetratree/numbers/vec.h"

namespace tetratree {

std::string rational_to_string(const Rational& r) {
  char* s = mpq_get_str(nullptr, 10, r.mpq());
  std::string out(s);
  void (*freefunc)(void*, size_t);
  mp_get_memory_functions(nullptr, nullptr, &freefunc);
  freefunc(s, out.size() + 1);
  return out;
}

bool rational_from_string(const std::string& s, Rational& out) {
  if (s.empty() || s.size() > 100000) return false;
  std::size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0;
  bool digits = false, slash = false, den_digits = false;
  for (; i < s.size(); ++i) {
    if (std::isdigit(static_cast<unsigned char>(s[i]))) {
      (slash ? den_digits : digits) = true;
    } else if (s[i] == '/' && !slash && digits) {
      slash = true;
    } else {
      return false;
    }
  }
  if (!digits || (slash && !den_digits)) return false;
  mpq_t q;
  mpq_init(q);
  const std::string t = (s[0] == '+') ? s.substr(1) : s;
  if (mpq_set_str(q, t.c_str(), 10) != 0 || mpz_sgn(mpq_denref(q)) == 0) {
    mpq_clear(q);
    return false;
  }
  mpq_canonicalize(q);
  out = Rational(q);
  mpq_clear(q);
  return true;
}

bool exact_from_string(const std::string& s, Rational& out) {
  if (s.find('/') != std::string::npos) return rational_from_string(s, out);
  if (s.empty() || s.size() > 10000) return false;
  std::size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0;
  const bool negative = s[0] == '-';
  std::string digits;
  long exponent = 0;
  bool point = false, any = false;
  for (; i < s.size() && s[i] != 'e' && s[i] != 'E'; ++i) {
    if (std::isdigit(static_cast<unsigned char>(s[i]))) {
      digits += s[i];
      any = true;
      if (point) --exponent;
    } else if (s[i] == '.' && !point) {
      point = true;
    } else {
      return false;
    }
  }
  if (!any) return false;
  if (i < s.size()) {  // exponent
    const std::string e = s.substr(i + 1);
    std::size_t j = (!e.empty() && (e[0] == '-' || e[0] == '+')) ? 1 : 0;
    if (j >= e.size() || e.size() - j > 6) return false;
    for (std::size_t k = j; k < e.size(); ++k)
      if (!std::isdigit(static_cast<unsigned char>(e[k]))) return false;
    exponent += std::stol(e);
  }
  if (exponent > 4000 || exponent < -4000) return false;
  mpz_t num, pow10;
  mpz_init_set_str(num, digits.c_str(), 10);
  mpz_init(pow10);
  mpz_ui_pow_ui(pow10, 10, static_cast<unsigned long>(exponent < 0 ? -exponent : exponent));
  mpq_t q;
  mpq_init(q);
  if (exponent >= 0) {
    mpz_mul(num, num, pow10);
    mpq_set_z(q, num);
  } else {
    mpq_set_num(q, num);
    mpq_set_den(q, pow10);
    mpq_canonicalize(q);
  }
  if (negative) mpq_neg(q, q);
  out = Rational(q);
  mpq_clear(q);
  mpz_clear(num);
  mpz_clear(pow10);
  return true;
}

bool zero_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  const RVec3 ra = to_rational(a);
  return vec::is_zero(vec::cross(vec::sub(to_rational(b), ra), vec::sub(to_rational(c), ra)));
}

double rational_to_double(const Rational& r) {
  // mpq_get_d truncates; MPFR rounds to nearest.
  mpfr_t x;
  mpfr_init2(x, 53);
  mpfr_set_q(x, r.mpq(), MPFR_RNDN);
  const double d = mpfr_get_d(x, MPFR_RNDN);
  mpfr_clear(x);
  return d;
}


namespace {

// Doubles as integers over one power of two: x = X · 2^e for every x given.
class Scaled {
 public:
  explicit Scaled(std::initializer_list<const Vec3*> points) {
    e_ = 0;
    bool any = false;
    for (const Vec3* p : points)
      for (double x : *p)
        if (x != 0) {
          int k;
          std::frexp(x, &k);
          if (!any || k - 53 < e_) e_ = k - 53;
          any = true;
        }
  }
  // X for x (exact: x = m · 2^(k−53) with m a 53-bit integer, k − 53 >= e).
  void set(mpz_t out, double x) const {
    if (x == 0) {
      mpz_set_ui(out, 0);
      return;
    }
    int k;
    const double f = std::frexp(x, &k);
    mpz_set_d(out, std::ldexp(f, 53));
    mpz_mul_2exp(out, out, static_cast<mp_bitcnt_t>(k - 53 - e_));
  }
  int exponent() const { return e_; }

 private:
  int e_;
};

// GMP integers kept per thread, so that a point costs no allocation but its
// result's (the few limbs they need stay allocated from one call to the next).
struct Scratch {
  mpz_t a[3], b[3], o[3], u[3], w[3], n[3], num[3], fa, fb, fo, den;
  Scratch() {
    each([](mpz_ptr z) { mpz_init2(z, 256); });
  }
  ~Scratch() {
    each([](mpz_ptr z) { mpz_clear(z); });
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;

 private:
  template <class F>
  void each(F f) {
    for (mpz_t* v : {a, b, o, u, w, n, num})
      for (int i = 0; i < 3; ++i) f(v[i]);
    for (mpz_ptr z : {fa, fb, fo, den}) f(z);
  }
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

void form(mpz_t out, const IVec3& n, const mpz_t (&q)[3]) {  // out = n · q
  mpz_set_ui(out, 0);
  for (int i = 0; i < 3; ++i)
    if (n[i] >= 0) mpz_addmul_ui(out, q[i], static_cast<unsigned long>(n[i]));
    else mpz_submul_ui(out, q[i], static_cast<unsigned long>(-n[i]));
}

// out_i = num_i · 2^e / den, reduced, built in place in fresh rationals.
void finish(const mpz_t (&num)[3], const mpz_t den, int e, RVec3& out) {
  RVec3 r;  // fresh, unshared: written through mpq()
  for (int i = 0; i < 3; ++i) {
    mpq_ptr q = r[i].mpq();
    if (e >= 0) {
      mpz_mul_2exp(mpq_numref(q), num[i], static_cast<mp_bitcnt_t>(e));
      mpz_set(mpq_denref(q), den);
    } else {
      mpz_set(mpq_numref(q), num[i]);
      mpz_mul_2exp(mpq_denref(q), den, static_cast<mp_bitcnt_t>(-e));
    }
    mpq_canonicalize(q);
  }
  out = std::move(r);
}

}  // namespace

bool edge_plane_point(const Vec3& a, const Vec3& b, const Vec3& o, const IVec3& n, bool offset, RVec3& out) {
  const Scaled s({&a, &b, &o});
  Scratch& z = scratch();
  for (int i = 0; i < 3; ++i) {
    s.set(z.o[i], o[i]);
    s.set(z.a[i], a[i]);
    s.set(z.b[i], b[i]);
    if (offset) {  // then a and b are taken from o
      mpz_sub(z.a[i], z.a[i], z.o[i]);
      mpz_sub(z.b[i], z.b[i], z.o[i]);
    }
  }
  // fa = n·(a − o), fb = n·(b − o)
  form(z.fa, n, z.a);
  form(z.fb, n, z.b);
  if (!offset) {
    form(z.fo, n, z.o);
    mpz_sub(z.fa, z.fa, z.fo);
    mpz_sub(z.fb, z.fb, z.fo);
  }
  mpz_sub(z.den, z.fb, z.fa);
  if (mpz_sgn(z.den) == 0) return false;
  // P = (fb·a − fa·b) / (fb − fa), with or without o taken from a and b.
  for (int i = 0; i < 3; ++i) {
    mpz_mul(z.num[i], z.a[i], z.fb);
    mpz_submul(z.num[i], z.b[i], z.fa);
  }
  finish(z.num, z.den, s.exponent(), out);
  return true;
}

bool line_plane_point(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& o, const IVec3& d, bool offset,
                      RVec3& out) {
  const Scaled s({&a, &b, &c, &o});
  Scratch& z = scratch();
  for (int i = 0; i < 3; ++i) {
    s.set(z.o[i], o[i]);
    s.set(z.a[i], a[i]);
    s.set(z.u[i], b[i]);
    s.set(z.w[i], c[i]);
    mpz_sub(z.u[i], z.u[i], z.a[i]);  // b − a
    mpz_sub(z.w[i], z.w[i], z.a[i]);  // c − a
    mpz_sub(z.a[i], z.a[i], z.o[i]);  // a − o
  }
  for (int i = 0; i < 3; ++i) {  // n = (b − a) × (c − a)
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    mpz_mul(z.n[i], z.u[j], z.w[k]);
    mpz_submul(z.n[i], z.u[k], z.w[j]);
  }
  mpz_set_ui(z.fa, 0);
  for (int i = 0; i < 3; ++i) mpz_addmul(z.fa, z.n[i], z.a[i]);
  if (mpz_sgn(z.fa) == 0) {  // the plane holds O
    for (int i = 0; i < 3; ++i) out[i] = offset ? Rational(0) : Rational(o[i]);
    return true;
  }
  form(z.den, d, z.n);
  if (mpz_sgn(z.den) == 0) return false;
  // P − O = (n·(a − o) / n·d) · d; P = (o·(n·d) + n·(a − o)·d) / n·d
  for (int i = 0; i < 3; ++i) {
    mpz_mul_si(z.num[i], z.fa, static_cast<long>(d[i]));
    if (!offset) mpz_addmul(z.num[i], z.o[i], z.den);
  }
  finish(z.num, z.den, s.exponent(), out);
  return true;
}

}  // namespace tetratree
