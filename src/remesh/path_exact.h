// The exact oracle: every sign and every split point in exact rationals
// (CGAL::Gmpq). A new vertex is identified by its support and its exact
// coordinates. Slow and obviously right: the reference the other paths are
// checked against.
#pragma once
#include <CGAL/Interval_nt.h>

#include <functional>

#include "engine.h"
#include "tetratree/numbers/exact.h"

namespace tetratree::detail {

class ExactPath {
 public:
  struct Point {
    RVec3 q;  // P − O exactly
  };
  static constexpr bool kApproximate = false;  // signs may be inconsistent
  static constexpr bool kCutByDefinition = false;  // the oracle makes every cut itself
  using Rounding = NoRounding;
  struct Key {
    Support sup;
    RVec3 q;
    bool operator==(const Key& o) const { return sup == o.sup && q == o.q; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::size_t h = (static_cast<std::size_t>(k.sup.kind) << 60) ^ (static_cast<std::size_t>(k.sup.a) << 30) ^ k.sup.b;
      for (const Rational& x : k.q) h = h * 1000003u ^ std::hash<double>()(CGAL::to_double(x));
      return h;
    }
  };

  ExactPath(const Mesh& mesh, const Vec3& apex) : mesh_(mesh), apex_(to_rational(apex)) {}

  void begin_triangle(std::uint32_t) {}

  bool degenerate(std::uint32_t t) const {
    const Tri& T = mesh_.triangles[t];
    return zero_area(mesh_.points[T[0]], mesh_.points[T[1]], mesh_.points[T[2]]);
  }

  Point input(std::uint32_t i) const {
    const RVec3 p = to_rational(mesh_.points[i]);
    return {{p[0] - apex_[0], p[1] - apex_[1], p[2] - apex_[2]}};
  }

  void enter_root(Point&, const Cone&) const {}
  void descend(Point&, int) const {}

  static Rational value(const Point& x, const Test& t) {
    return Rational(static_cast<double>(t.g[0])) * x.q[0] + Rational(static_cast<double>(t.g[1])) * x.q[1] +
           Rational(static_cast<double>(t.g[2])) * x.q[2];
  }

  int sign(const Point& x, const Test& t) const { return CGAL::sign(value(x, t)); }

  Point cut(const V<ExactPath>& x, const V<ExactPath>& y, int, int, const Test& t, const CutCtx&,
            const Support&, const IVec3&) const {
    const Rational vx = value(x.p, t), vy = value(y.p, t);
    const Rational s = vx / (vx - vy);
    Point r;
    for (int i = 0; i < 3; ++i) r.q[i] = x.p.q[i] + s * (y.p.q[i] - x.p.q[i]);
    return r;
  }

  static Key key(const V<ExactPath>& x) { return {x.sup, x.p.q}; }
  int line_of(const Point& p, const IVec3& g, const CutCtx& ctx, IVec3& ray) { return line_by_signs(*this, p, g, ctx, ray); }

  RVec3 exact_offset(const Point& x) const { return x.q; }
  int exact_sign(const Point& x, const IVec3& g) const {
    Test t;
    t.g = g;
    return sign(x, t);
  }
  std::array<CGAL::Interval_nt<false>, 3> offset_box(const Point& x) const {
    using I = CGAL::Interval_nt<false>;
    return {I(CGAL::to_interval(x.q[0])), I(CGAL::to_interval(x.q[1])), I(CGAL::to_interval(x.q[2]))};
  }
  Vec3 double_point(const Point& x, std::uint64_t&) const {
    return to_double(RVec3{x.q[0] + apex_[0], x.q[1] + apex_[1], x.q[2] + apex_[2]});
  }

  std::uint64_t sign_evaluations() const { return 0; }
  std::uint64_t exact_fallbacks() const { return 0; }

 private:
  const Mesh& mesh_;
  RVec3 apex_;
};

}  // namespace tetratree::detail
