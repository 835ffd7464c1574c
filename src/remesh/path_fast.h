// The fast path: the paper's barycentric method in double (DESIGN §4).
// Cone coordinates follow the parent-to-child recurrence, zero tests use an
// optional relative epsilon, split points are interpolated in double from the
// polygon edge at hand, and a new vertex is the same vertex only if its
// doubles coincide (so the two triangles of an edge may disagree: a crack).
#pragma once
#include <CGAL/Interval_nt.h>

#include <cmath>
#include <cstring>
#include <functional>

#include "engine.h"

namespace tetratree::detail {

class FastPath {
 public:
  struct Point {
    Vec3 q;            // P − O in double
    Coords<double> c;  // cone coordinates in the current cone
    // Planes the point lies on by construction (canonical normals; zero if
    // none): the paper knows a split point's vanishing coordinate without
    // computing it, and so does this path.
    std::array<IVec3, 2> on;
  };
  static constexpr bool kApproximate = true;  // signs may be inconsistent
  static constexpr bool kCutByDefinition = false;  // cuts are computed from the segment's ends
  using Rounding = NoRounding;
  struct Key {
    Support sup;
    Vec3 q;
    bool operator==(const Key& o) const { return sup == o.sup && q == o.q; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::size_t h = std::hash<std::uint64_t>()(static_cast<std::uint64_t>(k.sup.kind) << 62 ^
                                                 static_cast<std::uint64_t>(k.sup.a) << 31 ^ k.sup.b);
      for (double x : k.q) h = h * 1000003u ^ std::hash<double>()(x);
      return h;
    }
  };

  FastPath(const Mesh& mesh, const Vec3& apex, double epsilon)
      : mesh_(mesh), apex_(apex), eps_(epsilon) {}

  void begin_triangle(std::uint32_t) {}

  bool degenerate(std::uint32_t t) const {
    const Tri& T = mesh_.triangles[t];
    const Vec3 &a = mesh_.points[T[0]], &b = mesh_.points[T[1]], &c = mesh_.points[T[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    return n[0] == 0 && n[1] == 0 && n[2] == 0;
  }

  Point input(std::uint32_t i) const {
    const Vec3& p = mesh_.points[i];
    return {{p[0] - apex_[0], p[1] - apex_[1], p[2] - apex_[2]}, {0, 0, 0}, {IVec3{0, 0, 0}, IVec3{0, 0, 0}}};
  }

  void enter_root(Point& x, const Cone& root) const { x.c = cone_coords<double>(root, x.q); }
  void descend(Point& x, int child) const { x.c = child_coords(x.c, child); }

  double value(const Point& x, const Test& t) const {
    if (t.on_coords) return t.l[0] * x.c[0] + t.l[1] * x.c[1] + t.l[2] * x.c[2];
    return static_cast<double>(t.g[0]) * x.q[0] + static_cast<double>(t.g[1]) * x.q[1] +
           static_cast<double>(t.g[2]) * x.q[2];
  }

  int sign(const Point& x, const Test& t) const {
    if (same_line(x.on[0], t.g) || same_line(x.on[1], t.g)) return 0;
    const double v = value(x, t);
    double tol = 0;
    if (eps_ > 0) {
      const double scale = t.on_coords ? std::fabs(x.c[0]) + std::fabs(x.c[1]) + std::fabs(x.c[2])
                                       : std::fabs(x.q[0]) + std::fabs(x.q[1]) + std::fabs(x.q[2]);
      tol = eps_ * scale;
    }
    return v > tol ? 1 : (v < -tol ? -1 : 0);
  }

  Point cut(const V<FastPath>& x, const V<FastPath>& y, int, int, const Test& t, const CutCtx&,
            const Support& sup, const IVec3& along_plane) const {
    const double vx = value(x.p, t), vy = value(y.p, t);
    const double s = vx / (vx - vy);
    Point r;
    r.on[0] = lex_normalized(t.g);  // test forms are reduced
    r.on[1] = sup.kind == Support::face ? lex_normalized(along_plane) : IVec3{0, 0, 0};
    for (int i = 0; i < 3; ++i) {
      r.q[i] = x.p.q[i] + s * (y.p.q[i] - x.p.q[i]);
      r.c[i] = x.p.c[i] + s * (y.p.c[i] - x.p.c[i]);
    }
    return r;
  }

  static Key key(const V<FastPath>& x) { return {x.sup, x.p.q}; }
  int line_of(const Point& p, const IVec3& g, const CutCtx& ctx, IVec3& ray) { return line_by_signs(*this, p, g, ctx, ray); }

  // The exact point of a fast vertex is its output double (position()).
  RVec3 exact_offset(const Point& x) const {
    const Vec3 p = position_nearest(x);
    return {Rational(p[0]) - Rational(apex_[0]), Rational(p[1]) - Rational(apex_[1]),
            Rational(p[2]) - Rational(apex_[2])};
  }
  int exact_sign(const Point& x, const IVec3& g) const {
    const auto s = CGAL::sign(dot(offset_box(x), g));
    if (CGAL::is_certain(s)) return CGAL::get_certain(s);
    const RVec3 q = exact_offset(x);
    return CGAL::sign(Rational(static_cast<double>(g[0])) * q[0] + Rational(static_cast<double>(g[1])) * q[1] +
                      Rational(static_cast<double>(g[2])) * q[2]);
  }
  std::array<CGAL::Interval_nt<false>, 3> offset_box(const Point& x) const {
    using I = CGAL::Interval_nt<false>;
    const Vec3 p = position_nearest(x);
    return {I(p[0]) - I(apex_[0]), I(p[1]) - I(apex_[1]), I(p[2]) - I(apex_[2])};
  }
  Vec3 double_point(const Point& x, std::uint64_t&) const { return position(x); }

  std::uint64_t sign_evaluations() const { return 0; }
  std::uint64_t exact_fallbacks() const { return 0; }

 private:
  Vec3 position(const Point& x) const { return {apex_[0] + x.q[0], apex_[1] + x.q[1], apex_[2] + x.q[2]}; }
  // The same in round-to-nearest whatever the caller's mode (the T-junction
  // pass runs round-upward).
  Vec3 position_nearest(const Point& x) const {
    CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);
    return position(x);
  }
  static CGAL::Interval_nt<false> dot(const std::array<CGAL::Interval_nt<false>, 3>& q, const IVec3& g) {
    using I = CGAL::Interval_nt<false>;
    return I(static_cast<double>(g[0])) * q[0] + I(static_cast<double>(g[1])) * q[1] + I(static_cast<double>(g[2])) * q[2];
  }
  const Mesh& mesh_;
  Vec3 apex_;
  double eps_;
};

}  // namespace tetratree::detail
