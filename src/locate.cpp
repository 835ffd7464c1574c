#include "tetratree/locate.h"

#include <CGAL/Gmpz.h>
#include <CGAL/Interval_nt.h>

#include <cmath>
#include <functional>

#include "tetratree/cone_coords.h"
#include "tetratree/exact.h"

namespace tetratree {

std::vector<std::vector<LevelLocation>> locate(const Tree& tree, const Vec3& p) {
  const RVec3 pr = to_rational(p), o = to_rational(tree.apex());
  const RVec3 q{pr[0] - o[0], pr[1] - o[1], pr[2] - o[2]};
  std::vector<std::vector<LevelLocation>> out;
  std::vector<LevelLocation> path;
  auto signs = [](const Coords<Rational>& c) {
    return std::array<int, 3>{CGAL::sign(c[0]), CGAL::sign(c[1]), CGAL::sign(c[2])};
  };
  std::function<void(NodeKey, const Coords<Rational>&)> walk = [&](NodeKey key, const Coords<Rational>& c) {
    path.push_back({key, location_from_signs(signs(c))});
    if (tree.is_leaf(key)) {
      out.push_back(path);
    } else {
      const auto s = split_values(c);
      for (int i = 0; i < 3; ++i)
        if (CGAL::sign(s[i]) >= 0) walk(child_key(key, i), child_coords(c, i));
      if (CGAL::sign(s[0]) <= 0 && CGAL::sign(s[1]) <= 0 && CGAL::sign(s[2]) <= 0)
        walk(child_key(key, 3), child_coords(c, 3));
    }
    path.pop_back();
  };
  const auto& roots = root_cones(tree.roots());
  for (std::size_t r = 0; r < roots.size(); ++r) {
    const Coords<Rational> c = cone_coords<Rational>(roots[r], q);
    if (location_from_signs(signs(c)).where != Location::outside) walk(root_key(static_cast<int>(r)), c);
  }
  return out;
}

std::vector<NodeKey> leaves_holding(const Tree& tree, const RVec3& q) {
  // The walk runs on integers: q = N / W with a common denominator W > 0, and
  // cone coordinates are linear, so their signs are those of the integer
  // coordinates of N. Only additions below the roots, and no gcd.
  CGAL::Gmpz w(1);
  for (const Rational& x : q) mpz_lcm(w.mpz(), w.mpz(), mpq_denref(x.mpq()));
  std::array<CGAL::Gmpz, 3> n;
  for (int i = 0; i < 3; ++i) {
    mpz_divexact(n[i].mpz(), w.mpz(), mpq_denref(q[i].mpq()));
    mpz_mul(n[i].mpz(), n[i].mpz(), mpq_numref(q[i].mpq()));
  }
  using Z = CGAL::Gmpz;
  std::vector<NodeKey> out;
  std::function<void(NodeKey, const Coords<Z>&)> walk = [&](NodeKey key, const Coords<Z>& c) {
    if (tree.is_leaf(key)) {
      out.push_back(key);
      return;
    }
    const auto s = split_values(c);
    for (int i = 0; i < 3; ++i)
      if (CGAL::sign(s[i]) >= 0) walk(child_key(key, i), child_coords(c, i));
    if (CGAL::sign(s[0]) <= 0 && CGAL::sign(s[1]) <= 0 && CGAL::sign(s[2]) <= 0) walk(child_key(key, 3), child_coords(c, 3));
  };
  // Roots are filtered on an interval box of q first: most are certainly out.
  CGAL::Protect_FPU_rounding<true> guard;
  using I = CGAL::Interval_nt<false>;
  const std::array<I, 3> box{I(CGAL::to_interval(q[0])), I(CGAL::to_interval(q[1])), I(CGAL::to_interval(q[2]))};
  const auto& roots = root_cones(tree.roots());
  for (std::size_t r = 0; r < roots.size(); ++r) {
    const Coords<I> ci = cone_coords<I>(roots[r], box);
    bool out_for_sure = false;
    for (const I& x : ci) out_for_sure = out_for_sure || x.sup() < 0;
    if (out_for_sure) continue;
    const Coords<Z> c = cone_coords<Z>(roots[r], n);
    if (CGAL::sign(c[0]) >= 0 && CGAL::sign(c[1]) >= 0 && CGAL::sign(c[2]) >= 0) walk(root_key(static_cast<int>(r)), c);
  }
  return out;
}

namespace {

template <class NT, class SignOf>
std::vector<LeafLocation> leaf_walk(const Tree& tree, const std::array<NT, 3>& q, SignOf sign_of) {
  std::vector<LeafLocation> out;
  std::function<void(NodeKey, const Coords<NT>&)> walk = [&](NodeKey key, const Coords<NT>& c) {
    if (tree.is_leaf(key)) {
      out.push_back({key, location_from_signs({sign_of(c[0], c), sign_of(c[1], c), sign_of(c[2], c)})});
      return;
    }
    const auto s = split_values(c);
    const int s0 = sign_of(s[0], c), s1 = sign_of(s[1], c), s2 = sign_of(s[2], c);
    if (s0 >= 0) walk(child_key(key, 0), child_coords(c, 0));
    if (s1 >= 0) walk(child_key(key, 1), child_coords(c, 1));
    if (s2 >= 0) walk(child_key(key, 2), child_coords(c, 2));
    if (s0 <= 0 && s1 <= 0 && s2 <= 0) walk(child_key(key, 3), child_coords(c, 3));
  };
  const auto& roots = root_cones(tree.roots());
  for (std::size_t r = 0; r < roots.size(); ++r) {
    const Coords<NT> c = cone_coords<NT>(roots[r], q);
    if (sign_of(c[0], c) >= 0 && sign_of(c[1], c) >= 0 && sign_of(c[2], c) >= 0) walk(root_key(static_cast<int>(r)), c);
  }
  return out;
}

}  // namespace

std::vector<LeafLocation> leaf_locations(const Tree& tree, const Vec3& p) {
  const RVec3 pr = to_rational(p), o = to_rational(tree.apex());
  const RVec3 q{pr[0] - o[0], pr[1] - o[1], pr[2] - o[2]};
  return leaf_walk<Rational>(tree, q, [](const Rational& x, const Coords<Rational>&) { return CGAL::sign(x); });
}

std::vector<LeafLocation> leaf_locations_fast(const Tree& tree, const Vec3& p, double epsilon) {
  const Vec3& o = tree.apex();
  const std::array<double, 3> q{p[0] - o[0], p[1] - o[1], p[2] - o[2]};
  return leaf_walk<double>(tree, q, [epsilon](double x, const Coords<double>& c) {
    const double tol = epsilon * (std::fabs(c[0]) + std::fabs(c[1]) + std::fabs(c[2]));
    return x > tol ? 1 : (x < -tol ? -1 : 0);
  });
}

}  // namespace tetratree
