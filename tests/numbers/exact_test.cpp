// The integer kernels of exact.h (edge_plane_point, line_plane_point) against
// the same formulas step by step in Rational, on random doubles of very
// different magnitudes, zeros and subnormals included.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tetratree/numbers/exact.h"
#include "tetratree/numbers/vec.h"

namespace tetratree {
namespace {

RVec3 rdir(const IVec3& d) {
  return {Rational(static_cast<double>(d[0])), Rational(static_cast<double>(d[1])), Rational(static_cast<double>(d[2]))};
}

double random_double(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> kind(0, 9), ex(-60, 60);
  std::uniform_real_distribution<double> u(-1, 1);
  switch (kind(rng)) {
    case 0: return 0.0;
    case 1: return std::ldexp(u(rng), -1060);  // subnormal
    case 2: return std::ldexp(u(rng), 900);
    default: return std::ldexp(u(rng), ex(rng));
  }
}

TEST(ExactKernels, EqualTheRationalFormulas) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> small(-5, 5);
  int edge_cases = 0, line_cases = 0;
  for (int it = 0; it < 3000; ++it) {
    Vec3 a, b, c, o;
    for (Vec3* p : {&a, &b, &c, &o})
      for (double& x : *p) x = random_double(rng);
    const IVec3 n{small(rng), small(rng), small(rng)};
    const RVec3 qo = to_rational(o), qa = vec::sub(to_rational(a), qo), qb = vec::sub(to_rational(b), qo),
                qc = vec::sub(to_rational(c), qo), d = rdir(n);
    for (bool offset : {false, true}) {
      // Edge: P − O = (fb·qa − fa·qb) / (fb − fa).
      const Rational fa = vec::dot(qa, d), fb = vec::dot(qb, d);
      RVec3 got;
      const bool ok = edge_plane_point(a, b, o, n, offset, got);
      ASSERT_EQ(ok, fb != fa);
      if (ok) {
        ++edge_cases;
        for (int i = 0; i < 3; ++i) {
          const Rational want = (qa[i] * fb - qb[i] * fa) / (fb - fa) + (offset ? Rational(0) : qo[i]);
          ASSERT_EQ(got[i], want) << "edge, iteration " << it;
        }
      }
      // Line: P − O = (nT·qa / nT·d) · d, or O when nT·qa = 0.
      const RVec3 nt = vec::cross(vec::sub(qb, qa), vec::sub(qc, qa));
      const Rational na = vec::dot(nt, qa), nd = vec::dot(nt, d);
      const bool lok = line_plane_point(a, b, c, o, n, offset, got);
      ASSERT_EQ(lok, na == 0 || nd != 0);
      if (lok) {
        ++line_cases;
        for (int i = 0; i < 3; ++i) {
          const Rational want = (na == 0 ? Rational(0) : na / nd * d[i]) + (offset ? Rational(0) : qo[i]);
          ASSERT_EQ(got[i], want) << "line, iteration " << it;
        }
      }
    }
  }
  EXPECT_GT(edge_cases, 4000);
  EXPECT_GT(line_cases, 4000);
}

TEST(ExactKernels, PlaneThroughTheApexAndParallelCases) {
  const Vec3 o{0.5, 0.25, -1}, a{1.5, 0.25, -1}, b{0.5, 1.25, -1}, c{0.5, 0.25, 3};
  RVec3 p;
  // Triangle o, a, b holds O: the point is O.
  ASSERT_TRUE(line_plane_point(o, a, b, o, {0, 0, 1}, false, p));
  EXPECT_EQ(p, to_rational(o));
  // Edge a-b parallel to the plane z = const through O: refused.
  EXPECT_FALSE(edge_plane_point(a, b, o, {0, 0, 1}, false, p));
  // An edge at constant x − 0.5 = 1 never meets the plane x = 0.5 through O.
  EXPECT_FALSE(edge_plane_point(a, {1.5, 7, 9}, o, {1, 0, 0}, false, p));
  ASSERT_TRUE(edge_plane_point(a, c, o, {0, 0, 1}, true, p));  // a lies in the plane z = −1 through O
  EXPECT_EQ(p, vec::sub(to_rational(a), to_rational(o)));
}

}  // namespace
}  // namespace tetratree
