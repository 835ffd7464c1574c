#include "tetratree/numbers/exact.h"

#include <gmp.h>
#include <mpfr.h>

#include <cctype>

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

}  // namespace tetratree
