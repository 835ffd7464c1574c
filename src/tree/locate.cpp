#include "tetratree/tree/locate.h"

#include <CGAL/Gmpz.h>
#include <CGAL/Interval_nt.h>

#include <cmath>
#include <functional>

#include "tetratree/tree/cone_coords.h"
#include "tetratree/numbers/exact.h"

namespace tetratree {

namespace {

// The one walk behind every query: depth first over the nodes whose closed
// cone holds O + q, child selection by the parent's coordinates (DESIGN §1).
// `sign_of(x, coords)` is the number type's sign (exact, or the fast path's
// tolerance); `skip_root(r)` may rule roots out before any coordinate is
// taken. visit(key, location, is_leaf) is called on entering a node, and
// leave() on leaving it.
template <class NT, class SignOf, class SkipRoot, class Visit, class Leave>
void walk_holding(const Tree& tree, const std::array<NT, 3>& q, SignOf sign_of, SkipRoot skip_root, Visit visit,
                  Leave leave) {
  std::function<void(NodeKey, const Coords<NT>&)> walk = [&](NodeKey key, const Coords<NT>& c) {
    const bool leaf = tree.is_leaf(key);
    visit(key, location_from_signs({sign_of(c[0], c), sign_of(c[1], c), sign_of(c[2], c)}), leaf);
    if (!leaf) {
      const auto s = split_values(c);
      const int s0 = sign_of(s[0], c), s1 = sign_of(s[1], c), s2 = sign_of(s[2], c);
      if (s0 >= 0) walk(child_key(key, 0), child_coords(c, 0));
      if (s1 >= 0) walk(child_key(key, 1), child_coords(c, 1));
      if (s2 >= 0) walk(child_key(key, 2), child_coords(c, 2));
      if (s0 <= 0 && s1 <= 0 && s2 <= 0) walk(child_key(key, 3), child_coords(c, 3));
    }
    leave();
  };
  const auto& roots = root_cones(tree.roots());
  for (std::size_t r = 0; r < roots.size(); ++r) {
    if (skip_root(r)) continue;
    const Coords<NT> c = cone_coords<NT>(roots[r], q);
    if (sign_of(c[0], c) >= 0 && sign_of(c[1], c) >= 0 && sign_of(c[2], c) >= 0) walk(root_key(static_cast<int>(r)), c);
  }
}

RVec3 exact_offset(const Tree& tree, const Vec3& p) {
  const RVec3 pr = to_rational(p), o = to_rational(tree.apex());
  return {pr[0] - o[0], pr[1] - o[1], pr[2] - o[2]};
}

auto exact_sign = [](const auto& x, const auto&) { return CGAL::sign(x); };
auto no_skip = [](std::size_t) { return false; };
auto nothing = []() {};

}  // namespace

std::vector<std::vector<LevelLocation>> locate(const Tree& tree, const Vec3& p) {
  std::vector<std::vector<LevelLocation>> out;
  std::vector<LevelLocation> path;
  walk_holding<Rational>(
      tree, exact_offset(tree, p), exact_sign, no_skip,
      [&](NodeKey key, ConeLocation where, bool leaf) {
        path.push_back({key, where});
        if (leaf) out.push_back(path);
      },
      [&]() { path.pop_back(); });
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
  // Roots are filtered on an interval box of q first: most are certainly out.
  CGAL::Protect_FPU_rounding<true> guard;
  using I = CGAL::Interval_nt<false>;
  const std::array<I, 3> box{I(CGAL::to_interval(q[0])), I(CGAL::to_interval(q[1])), I(CGAL::to_interval(q[2]))};
  const auto& roots = root_cones(tree.roots());
  auto certainly_out = [&](std::size_t r) {
    for (const I& x : cone_coords<I>(roots[r], box))
      if (x.sup() < 0) return true;
    return false;
  };
  std::vector<NodeKey> out;
  walk_holding<CGAL::Gmpz>(
      tree, n, exact_sign, certainly_out,
      [&](NodeKey key, ConeLocation, bool leaf) {
        if (leaf) out.push_back(key);
      },
      nothing);
  return out;
}

std::vector<LeafLocation> leaf_locations(const Tree& tree, const Vec3& p) {
  std::vector<LeafLocation> out;
  walk_holding<Rational>(
      tree, exact_offset(tree, p), exact_sign, no_skip,
      [&](NodeKey key, ConeLocation where, bool leaf) {
        if (leaf) out.push_back({key, where});
      },
      nothing);
  return out;
}

std::vector<LeafLocation> leaf_locations_fast(const Tree& tree, const Vec3& p, double epsilon) {
  const Vec3& o = tree.apex();
  const std::array<double, 3> q{p[0] - o[0], p[1] - o[1], p[2] - o[2]};
  std::vector<LeafLocation> out;
  walk_holding<double>(
      tree, q,
      [epsilon](double x, const Coords<double>& c) {
        const double tol = epsilon * (std::fabs(c[0]) + std::fabs(c[1]) + std::fabs(c[2]));
        return x > tol ? 1 : (x < -tol ? -1 : 0);
      },
      no_skip,
      [&](NodeKey key, ConeLocation where, bool leaf) {
        if (leaf) out.push_back({key, where});
      },
      nothing);
  return out;
}

}  // namespace tetratree
