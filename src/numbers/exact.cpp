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

struct Z {
  mpz_t v;
  Z() { mpz_init(v); }
  ~Z() { mpz_clear(v); }
  Z(const Z&) = delete;
  Z& operator=(const Z&) = delete;
};

void add_form(mpz_t out, const IVec3& n, const Z (&q)[3]) {  // out = n · q
  mpz_set_ui(out, 0);
  for (int i = 0; i < 3; ++i)
    if (n[i] >= 0) mpz_addmul_ui(out, q[i].v, static_cast<unsigned long>(n[i]));
    else mpz_submul_ui(out, q[i].v, static_cast<unsigned long>(-n[i]));
}

// out_i = ((offset ? 0 : O_i · den) + num_i) · 2^e / den, reduced.
void finish(const Z (&num)[3], const Z& den, const Z (&o)[3], bool offset, int e, RVec3& out) {
  Z t;
  for (int i = 0; i < 3; ++i) {
    Rational r;
    mpq_ptr q = r.mpq();
    if (offset) mpz_set(t.v, num[i].v);
    else {
      mpz_mul(t.v, o[i].v, den.v);
      mpz_add(t.v, t.v, num[i].v);
    }
    mpz_set(mpq_numref(q), t.v);
    mpz_set(mpq_denref(q), den.v);
    if (e >= 0) mpz_mul_2exp(mpq_numref(q), mpq_numref(q), static_cast<mp_bitcnt_t>(e));
    else mpz_mul_2exp(mpq_denref(q), mpq_denref(q), static_cast<mp_bitcnt_t>(-e));
    mpq_canonicalize(q);
    out[i] = r;
  }
}

}  // namespace

bool edge_plane_point(const Vec3& a, const Vec3& b, const Vec3& o, const IVec3& n, bool offset, RVec3& out) {
  const Scaled s({&a, &b, &o});
  Z qa[3], qb[3], oi[3], fa, fb, den, num[3];
  for (int i = 0; i < 3; ++i) {
    s.set(oi[i].v, o[i]);
    s.set(qa[i].v, a[i]);
    s.set(qb[i].v, b[i]);
    mpz_sub(qa[i].v, qa[i].v, oi[i].v);
    mpz_sub(qb[i].v, qb[i].v, oi[i].v);
  }
  add_form(fa.v, n, qa);
  add_form(fb.v, n, qb);
  mpz_sub(den.v, fb.v, fa.v);
  if (mpz_sgn(den.v) == 0) return false;
  // P − O = (fb·qa − fa·qb) / (fb − fa)
  for (int i = 0; i < 3; ++i) {
    mpz_mul(num[i].v, qa[i].v, fb.v);
    mpz_submul(num[i].v, qb[i].v, fa.v);
  }
  finish(num, den, oi, offset, s.exponent(), out);
  return true;
}

bool line_plane_point(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& o, const IVec3& d, bool offset,
                      RVec3& out) {
  const Scaled s({&a, &b, &c, &o});
  Z qa[3], u[3], w[3], oi[3], nv[3], na, nd, num[3], t;
  for (int i = 0; i < 3; ++i) {
    s.set(oi[i].v, o[i]);
    s.set(qa[i].v, a[i]);
    s.set(u[i].v, b[i]);
    s.set(w[i].v, c[i]);
    mpz_sub(u[i].v, u[i].v, qa[i].v);  // b − a
    mpz_sub(w[i].v, w[i].v, qa[i].v);  // c − a
    mpz_sub(qa[i].v, qa[i].v, oi[i].v);
  }
  for (int i = 0; i < 3; ++i) {  // n = (b − a) × (c − a)
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    mpz_mul(nv[i].v, u[j].v, w[k].v);
    mpz_submul(nv[i].v, u[k].v, w[j].v);
  }
  mpz_set_ui(na.v, 0);
  for (int i = 0; i < 3; ++i) mpz_addmul(na.v, nv[i].v, qa[i].v);
  if (mpz_sgn(na.v) == 0) {  // the plane holds O
    for (int i = 0; i < 3; ++i) out[i] = offset ? Rational(0) : Rational(o[i]);
    return true;
  }
  add_form(nd.v, d, nv);
  if (mpz_sgn(nd.v) == 0) return false;
  // P − O = (n·qa / n·d) · d
  for (int i = 0; i < 3; ++i) {
    mpz_set_si(t.v, static_cast<long>(d[i]));
    mpz_mul(num[i].v, na.v, t.v);
  }
  finish(num, nd, oi, offset, s.exponent(), out);
  return true;
}

}  // namespace tetratree
