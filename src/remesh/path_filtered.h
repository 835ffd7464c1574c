// The filtered path: exact results at close to fast speed (DESIGN §4).
//
// A new vertex is kept symbolic, as the primitives that define it (STYLE,
// indirect predicates): an input edge ∩ a plane through O, or a line through O
// ∩ the input triangle's plane, or O itself, with a cached box of P − O
// (computed by CGAL::Interval_nt, rounding mode set by the caller, and kept
// as centre and radius: Ball). A sign is first taken on the ball with a
// semi-static error bound on plain doubles (Ball::sign), then, for input
// vertices, on their interval box, then exactly (expansions for input
// vertices, rationals for implicit points) only when that cannot decide
// (counted: exact_fallbacks). Points known to lie on a
// line through O get their signs from integer arithmetic alone.
//
// Vertex identity is combinatorial: (support, plane) for a point on one tree
// plane only, (support, line direction) for a point on a line through O, or
// (support, apex). The zero pattern is taken against every plane active where
// the point is made, which is what makes the key unique (see README, "Vertex
// identity"); the exact oracle, which compares coordinates, checks it in tests.
#pragma once
#include <CGAL/Interval_nt.h>

#include <cmath>
#include <functional>
#include <optional>

#include "engine.h"
#include "expansion.h"
#include "parallel.h"
#include "rounding.h"
#include "uninitialized.h"
#include "tetratree/numbers/exact.h"
#include "tetratree/numbers/vec.h"

namespace tetratree::detail {

// A box around P − O as centre and radius on plain doubles (semi-static
// filter, as Shewchuk's and Geogram's predicates): sign(g·q) for an integer
// form g and any q with |q_i − c_i| <= r_i, without interval arithmetic.
struct Ball {
  Vec3 c, r;

  // From an interval box; valid in any rounding mode (the radius is
  // inflated by (1 + 2^-50) to cover its own rounding).
  static Ball from(const std::array<CGAL::Interval_nt<false>, 3>& box) {
    Ball b;
    for (int i = 0; i < 3; ++i) {
      const double lo = box[i].inf(), hi = box[i].sup();
      b.c[i] = 0.5 * (lo + hi);
      b.r[i] = std::max(hi - b.c[i], b.c[i] - lo) * (1 + 0x1p-50);
    }
    return b;
  }

  // +1 or −1 when certain, 0 when undecided. Error bound (any rounding mode,
  // ε = 2^-52 per operation, no underflow or overflow: guarded): with
  // R = Σ|g_i| r_i and M = Σ|g_i||c_i|, the exact value lies within R of
  // Σ g_i c_i, whose computed value s is within γ_3·M of it (one product and
  // two sums per term, γ_3 = 3ε/(1 − 3ε) < 2^-50). The computed R̃ and M̃
  // are at least (1 − γ_3) times the true ones, so
  //   |s − g·q| <= (R̃ + 2^-50·M̃)/(1 − γ_3)^2 <= (R̃ + 2^-50·M̃)(1 + 2^-48)
  // with room (10ε) for the rounding of the bound's own three operations.
  // Guards: R̃ + M̃ in [2^-900, 2^1000] (products that underflow then err
  // by at most 2^-1074 each, far below the bound's slack); NaN fails them.
  int sign(const IVec3& g) const {
    const double g0 = static_cast<double>(g[0]), g1 = static_cast<double>(g[1]), g2 = static_cast<double>(g[2]);
    const double s = g0 * c[0] + g1 * c[1] + g2 * c[2];
    const double a0 = std::fabs(g0), a1 = std::fabs(g1), a2 = std::fabs(g2);
    const double R = a0 * r[0] + a1 * r[1] + a2 * r[2];
    const double M = a0 * std::fabs(c[0]) + a1 * std::fabs(c[1]) + a2 * std::fabs(c[2]);
    const double size = R + M;
    if (!(size >= 0x1p-900 && size <= 0x1p1000)) return 0;
    const double bound = (R + 0x1p-50 * M) * (1 + 0x1p-48);
    return s > bound ? 1 : (s < -bound ? -1 : 0);
  }
};

class FilteredPath {
 public:
  using I = CGAL::Interval_nt<false>;
  using IBox = std::array<I, 3>;
  enum class Def : std::uint8_t { input, edge_plane, line, apex };
  enum class KeyKind : std::uint8_t { input, plane, line, apex };

  // Plain data, set in full by input() and cut() (no default initialisers:
  // polygons hold arrays of these and must be cheap to create).
  struct Point {
    Def def;
    KeyKind kk;
    std::int8_t ssign;  // line keys: sign of s in P − O = s · kdir
    std::uint32_t u, v;  // input: u; edge_plane: edge (u, v), u < v; line: triangle u
    IVec3 f;             // edge_plane: the plane's form; line: the direction
    IVec3 kdir;          // plane key: canonical normal; line key: canonical direction
    Ball ball;           // encloses P − O
  };
  static constexpr bool kApproximate = false;  // signs may be inconsistent
  // A cut point is its definition (edge ∩ plane, or T ∩ the line of two
  // planes), whatever the segment's ends; the plane's sign shows only in an
  // edge point's form f.
  static constexpr bool kCutByDefinition = true;
  using Rounding = CGAL::Protect_FPU_rounding<true>;
  struct Key {
    Support sup;
    KeyKind kk;
    IVec3 dir;
    bool operator==(const Key& o) const { return sup == o.sup && kk == o.kk && dir == o.dir; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = (static_cast<std::uint64_t>(k.sup.kind) << 62) ^ (static_cast<std::uint64_t>(k.sup.a) << 31) ^
                        k.sup.b ^ (static_cast<std::uint64_t>(k.kk) << 58);
      for (auto x : k.dir) h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(x);
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };

  // The boxes of the input vertices' P − O (and their balls), built once,
  // in parallel, and shared by every thread's path.
  struct Inputs {
    UninitVector<IBox> boxes;
    UninitVector<Ball> balls;
    Inputs(const Mesh& mesh, const Vec3& apex, int threads) : boxes(mesh.points.size()), balls(mesh.points.size()) {
      constexpr std::size_t kBlock = 4096;
      const std::size_t n = mesh.points.size();
      parallel_for(threads, (n + kBlock - 1) / kBlock, [&](std::size_t b) {
        Rounding guard;  // upward, as the interval operations need
        (void)guard;
        for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
          const Vec3& p = mesh.points[i];
          boxes[i] = {I(p[0]) - I(apex[0]), I(p[1]) - I(apex[1]), I(p[2]) - I(apex[2])};
          balls[i] = Ball::from(boxes[i]);
        }
      });
    }
  };

  FilteredPath(const Mesh& mesh, const Vec3& apex, const Inputs& inputs)
      : mesh_(mesh), apex_(apex), apex_q_(to_rational(apex)), boxes_(inputs.boxes), balls_(inputs.balls) {}

  void begin_triangle(std::uint32_t t) {
    tri_ = t;
    const Tri& T = mesh_.triangles[t];
    const IBox &a = boxes_[T[0]], &b = boxes_[T[1]], &c = boxes_[T[2]];
    const IBox u = vec::sub(b, a), w = vec::sub(c, a);
    nT_ = vec::cross(u, w);
    exact_nT_.reset();
    // Orientation of T seen from O: sign of nT · (A − O).
    nA_ = vec::dot(nT_, a);
    const auto o = CGAL::sign(nA_);
    if (CGAL::is_certain(o)) {
      orient_ = CGAL::get_certain(o);
    } else {
      ++fallbacks_;
      orient_ = CGAL::sign(vec::dot(exact_normal(), exact_input(T[0])));
    }
  }

  bool degenerate(std::uint32_t t) {
    const Tri& T = mesh_.triangles[t];
    const IBox n = vec::cross(vec::sub(boxes_[T[1]], boxes_[T[0]]), vec::sub(boxes_[T[2]], boxes_[T[0]]));
    for (const I& x : n) {
      const auto s = CGAL::sign(x);
      if (CGAL::is_certain(s) && CGAL::get_certain(s) != CGAL::ZERO) return false;
    }
    ++fallbacks_;
    return zero_area(mesh_.points[T[0]], mesh_.points[T[1]], mesh_.points[T[2]]);
  }

  Point input(std::uint32_t i) const {
    Point p;
    p.def = Def::input;
    p.kk = KeyKind::input;
    p.ssign = 0;
    p.u = p.v = i;
    p.f = p.kdir = {0, 0, 0};
    p.ball = balls_[i];
    return p;
  }

  void enter_root(Point&, const Cone&) const {}
  void descend(Point&, int) const {}

  int sign(const Point& x, const Test& t) { return sign_form(x, t.g); }

  Point cut(const V<FilteredPath>&, const V<FilteredPath>&, int, int, const Test& t, const CutCtx& ctx,
            const Support& sup, const IVec3& along_plane) {
    Point r;
    r.ssign = 0;
    if (sup.kind == Support::edge) {
      r.def = Def::edge_plane;
      r.u = sup.a;
      r.v = sup.b;
      r.f = t.g;
      r.ball = Ball::from(edge_plane_box(r.u, r.v, r.f));
      r.kk = KeyKind::plane;
      r.kdir = lex_normalized(t.g);  // test forms are reduced
      // Zero pattern against the active planes: on a second plane means on a
      // line through O, on three independent planes means O itself.
      for (int i = 0; i < ctx.n_active; ++i) {
        const IVec3& h = ctx.active[i];
        if (parallel(h, r.kdir) || plane_point_sign(r, h) != 0) continue;
        const IVec3 d = canonical_direction(tetratree::cross(r.kdir, h));
        bool apex = false;
        for (int j = 0; j < ctx.n_active && !apex; ++j)
          if (dot128(ctx.active[j], d) != 0 && sign_form(r, ctx.active[j]) == 0) apex = true;
        if (apex) {
          r.kk = KeyKind::apex;
          r.kdir = {0, 0, 0};
        } else {
          const int s = sign_form(r, d);
          r.kk = KeyKind::line;
          r.kdir = d;
          r.ssign = static_cast<std::int8_t>(s);
        }
        break;
      }
      return r;
    }
    // Inside T: the polygon edge lies on `along_plane`, so the cut point is on
    // the line through O common to both planes, where it meets T's plane.
    r.def = Def::line;
    r.u = r.v = sup.a;
    const IVec3 d = canonical_direction(tetratree::cross(along_plane, t.g));
    r.f = d;
    if (orient_ == 0) {
      r.kk = KeyKind::apex;
      r.kdir = {0, 0, 0};
      r.def = Def::apex;
      r.ball = Ball{{0, 0, 0}, {0, 0, 0}};
      return r;
    }
    const I nd = vec::dot(nT_, d);
    int snd;
    const auto s = CGAL::sign(nd);
    if (CGAL::is_certain(s)) {
      snd = CGAL::get_certain(s);
    } else {
      ++fallbacks_;
      snd = CGAL::sign(vec::dot(exact_normal(), d));
    }
    TETRATREE_CHECK(snd != 0, "cut line parallel to the triangle");
    r.kk = KeyKind::line;
    r.kdir = d;
    r.ssign = static_cast<std::int8_t>(orient_ * snd);
    const I scale = nA_ / nd;
    IBox box;
    for (int i = 0; i < 3; ++i) box[i] = I(static_cast<double>(d[i])) * scale;
    r.ball = Ball::from(box);
    return r;
  }

  // (Engine's cut memo) The point cut() made for −t's plane, as made for t.
  void reuse_cut(Point& p, const Test& t) const {
    if (p.def == Def::edge_plane) p.f = t.g;
  }

  static Key key(const V<FilteredPath>& x) { return {x.sup, x.p.kk, x.p.kdir}; }

  // Engine::edge_definition: the tree line (or O) an edge point lies on, as
  // cut() found it.
  int line_of(const Point& p, const IVec3&, const CutCtx&, IVec3& ray) const {
    if (p.kk == KeyKind::apex) return 2;
    if (p.kk != KeyKind::line) return 0;
    ray = p.ssign >= 0 ? p.kdir : neg(p.kdir);
    return 1;
  }

  int exact_sign(const Point& x, const IVec3& g) { return sign_form(x, g); }

  // The ball as a box (the input vertices' own boxes).
  IBox offset_box(const Point& x) const {
    if (x.def == Def::input) return boxes_[x.u];
    IBox b;
    for (int i = 0; i < 3; ++i)
      b[i] = std::isfinite(x.ball.c[i]) && std::isfinite(x.ball.r[i]) ? I(x.ball.c[i]) + I(-x.ball.r[i], x.ball.r[i])
                                                                      : I::largest();
    return b;
  }

  // P − O exactly, from the definition.
  RVec3 exact_offset(const Point& x) const {
    switch (x.def) {
      case Def::input: return exact_input(x.u);
      case Def::apex: return {Rational(0), Rational(0), Rational(0)};
      case Def::edge_plane: {
        RVec3 r;
        TETRATREE_CHECK(edge_plane_point(mesh_.points[x.u], mesh_.points[x.v], apex_, x.f, true, r),
                        "edge parallel to its cut plane");
        return r;
      }
      case Def::line: {
        const Tri& T = mesh_.triangles[x.u];
        RVec3 r;
        TETRATREE_CHECK(line_plane_point(mesh_.points[T[0]], mesh_.points[T[1]], mesh_.points[T[2]], apex_, x.f, true, r),
                        "cut line parallel to the triangle");
        return r;
      }
    }
    return {};
  }

  // P in double, each coordinate the double nearest to the exact one: from
  // the definition in extended precision with an error bound (rounding.h),
  // else by exact expansions (round_point), or, when that cannot decide, by
  // rounding the exact rational (counted in `fallbacks`).
  Vec3 double_point(const Point& x, std::uint64_t& fallbacks) const {
    CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);
    Vec3 r;
    if (round_point_filtered(x, r) || round_point(x, r)) return r;
    ++fallbacks;
    const RVec3 q = exact_offset(x);
    return to_double(RVec3{q[0] + apex_q_[0], q[1] + apex_q_[1], q[2] + apex_q_[2]});
  }

  std::uint64_t sign_evaluations() const { return evals_; }
  std::uint64_t exact_fallbacks() const { return fallbacks_; }

 private:
  static bool parallel(const IVec3& g, const IVec3& canonical) { return same_line(g, canonical); }
  static int128 dot128(const IVec3& a, const IVec3& b) {
    return static_cast<int128>(a[0]) * b[0] + static_cast<int128>(a[1]) * b[1] +
           static_cast<int128>(a[2]) * b[2];
  }

  // The semi-static stage inline (it decides nearly every sign), the rest
  // out of line (sign_form_slow) so that the split's loops stay small.
  int sign_form(const Point& x, const IVec3& g) {
    ++evals_;
    switch (x.kk) {
      case KeyKind::apex: return 0;
      case KeyKind::line: {
        const int128 d = dot128(g, x.kdir);
        return (d > 0 ? 1 : (d < 0 ? -1 : 0)) * x.ssign;
      }
      case KeyKind::plane:
        if (parallel(g, x.kdir)) return 0;
        break;
      case KeyKind::input: break;
    }
    if (const int s = x.ball.sign(g)) return s;
    return sign_form_slow(x, g);
  }

  // sign_form of a point of KeyKind::plane on a form g not parallel to its
  // plane (the same stages, inline).
  int plane_point_sign(const Point& x, const IVec3& g) {
    ++evals_;
    if (const int s = x.ball.sign(g)) return s;
    return sign_form_slow(x, g);
  }

  // Interval, expansion and exact stages of sign_form.
  __attribute__((noinline, cold)) int sign_form_slow(const Point& x, const IVec3& g) {
    if (x.def == Def::input) {
      // Interval stage (input vertices keep their box): decides the exact
      // zeros of vertices on a plane when p − O is a double.
      const auto s = CGAL::sign(vec::dot(boxes_[x.u], g));
      if (CGAL::is_certain(s)) return CGAL::get_certain(s);
    }
    ++fallbacks_;
    // Input vertices and edge points (often exactly on a plane or a ray:
    // symmetric or gridded meshes) get the exact sign by floating-point
    // expansions, not GMP.
    int sg;
    if (x.def == Def::input && expansion_sign(mesh_.points[x.u], apex_, g, sg)) return sg;
    if (x.def == Def::edge_plane && edge_plane_sign(x, g, sg)) return sg;
    return CGAL::sign(vec::dot(exact_offset(x), g));
  }

  // Exact sign of h·(P − O) for P = edge (u, v) ∩ plane f, by expansions:
  // P − O = (fv·(u − O) − fu·(v − O)) / (fv − fu) with fu = f·(u − O), so
  // the sign is that of (fv·hu − fu·hv)·(fv − fu). Under round_point's
  // magnitude guards (coordinates zero or in [2^-100, 2^100], forms at most
  // 2^40) every component is a multiple of 2^-304 below 2^290: no
  // operation underflows or overflows. False outside them (or at capacity).
  bool edge_plane_sign(const Point& x, const IVec3& h, int& sign) const {
    const Vec3 &pu = mesh_.points[x.u], &pv = mesh_.points[x.v];
    if (!safe(pu) || !safe(pv) || !safe(apex_) || !small(x.f) || !small(h)) return false;
    CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);
    const Expansion fo = form(x.f, apex_), ho = form(h, apex_);
    const Expansion fu = difference(form(x.f, pu), fo), fv = difference(form(x.f, pv), fo);
    const Expansion hu = difference(form(h, pu), ho), hv = difference(form(h, pv), ho);
    const Expansion num = difference(product(fv, hu), product(fu, hv)), den = difference(fv, fu);
    if (!num.ok || !den.ok) return false;
    sign = num.sign() * den.sign();
    return true;
  }

  // Exact sign of g·(p − O) as a sum of exact products (Shewchuk's
  // two-product and grow-expansion, in round-to-nearest). False when a
  // product could overflow or underflow: then the caller uses GMP.
  static bool expansion_sign(const Vec3& p, const Vec3& o, const IVec3& g, int& sign) {
    CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);
    double e[24];
    int n = 0;
    for (int i = 0; i < 3; ++i) {
      const double a = static_cast<double>(g[i]);
      for (const double b : {p[i], -o[i]}) {
        if (a == 0 || b == 0) continue;
        const double hi = a * b;
        if (!(std::fabs(hi) < 0x1p1000 && std::fabs(hi) > 0x1p-900)) return false;
        const double lo = std::fma(a, b, -hi);
        for (const double t : {lo, hi}) {
          double q = t;
          int m = 0;
          for (int j = 0; j < n; ++j) {
            const double sum = q + e[j], bv = sum - q, err = (q - (sum - bv)) + (e[j] - bv);
            q = sum;
            if (err != 0) e[m++] = err;
          }
          if (q != 0) e[m++] = q;
          n = m;
        }
      }
    }
    sign = n == 0 ? 0 : (e[n - 1] > 0 ? 1 : -1);
    return true;
  }

  // Correctly rounded coordinates of P from its definition, as quotients of
  // exact expansions (round_quotient). Magnitude guards make every expansion
  // operation exact: coordinates of the points involved (and of O) zero or
  // in [2^-100, 2^100] (so multiples of 2^-152), form and direction entries
  // at most 2^40. Then, for edge ∩ plane, P_i = (pu_i·fv − pv_i·fu)/(fv − fu)
  // with fu = f·(pu − O): D's components are multiples of 2^-152 below 2^145
  // and |N| < 2^250; for line ∩ plane(ABC), P_i = (O_i·D + d_i·M)/D with
  // n = (B − A)×(C − A), D = n·d, M = n·(A − O): D multiples of 2^-304
  // below 2^250, |N| < 2^350. Both meet round_quotient's precondition.
  // False (caller uses GMP) outside the guards or when undecided.
  bool round_point(const Point& x, Vec3& out) const {
    switch (x.def) {
      case Def::input: out = mesh_.points[x.u]; return true;
      case Def::apex: out = apex_; return true;
      case Def::edge_plane: {
        const Vec3 &pu = mesh_.points[x.u], &pv = mesh_.points[x.v];
        if (!safe(pu) || !safe(pv) || !safe(apex_) || !small(x.f)) return false;
        const Expansion fo = form(x.f, apex_);
        const Expansion fu = difference(form(x.f, pu), fo), fv = difference(form(x.f, pv), fo);
        const Expansion den = difference(fv, fu);
        for (int i = 0; i < 3; ++i)
          if (!round_quotient(difference(scale(fv, pu[i]), scale(fu, pv[i])), den, out[i])) return false;
        return true;
      }
      case Def::line: {
        const Tri& T = mesh_.triangles[x.u];
        const Vec3 &a = mesh_.points[T[0]], &b = mesh_.points[T[1]], &c = mesh_.points[T[2]];
        if (!safe(a) || !safe(b) || !safe(c) || !safe(apex_) || !small(x.f)) return false;
        std::array<Expansion, 3> e1, e2;
        for (int i = 0; i < 3; ++i) e1[i] = difference(b[i], a[i]), e2[i] = difference(c[i], a[i]);
        Expansion den, m;
        for (int i = 0; i < 3; ++i) {
          const int j = (i + 1) % 3, k = (i + 2) % 3;
          const Expansion n = difference(product(e1[j], e2[k]), product(e1[k], e2[j]));
          den = sum(den, scale(n, static_cast<double>(x.f[i])));
          m = sum(m, product(n, difference(a[i], apex_[i])));
        }
        for (int i = 0; i < 3; ++i)
          if (!round_quotient(sum(scale(den, apex_[i]), scale(m, static_cast<double>(x.f[i]))), den, out[i]))
            return false;
        return true;
      }
    }
    return false;
  }
  // The filter stage of round_point, under the same magnitude guards.
  bool round_point_filtered(const Point& x, Vec3& out) const {
    switch (x.def) {
      case Def::edge_plane: {
        const Vec3 &pu = mesh_.points[x.u], &pv = mesh_.points[x.v];
        return safe(pu) && safe(pv) && safe(apex_) && small(x.f) &&
               round_edge_plane(pu.data(), pv.data(), apex_.data(), x.f, out.data());
      }
      case Def::line: {
        const Tri& T = mesh_.triangles[x.u];
        const Vec3 &a = mesh_.points[T[0]], &b = mesh_.points[T[1]], &c = mesh_.points[T[2]];
        return safe(a) && safe(b) && safe(c) && safe(apex_) && small(x.f) &&
               round_line_plane(a.data(), b.data(), c.data(), apex_.data(), x.f, out.data());
      }
      default: return false;
    }
  }
  static bool safe(const Vec3& p) {
    return in_safe_range(p[0], 100, 100) && in_safe_range(p[1], 100, 100) && in_safe_range(p[2], 100, 100);
  }
  static bool small(const IVec3& f) {
    constexpr std::int64_t kMax = std::int64_t(1) << 40;
    return std::abs(f[0]) <= kMax && std::abs(f[1]) <= kMax && std::abs(f[2]) <= kMax;
  }
  // Σ f_i·p_i exactly.
  static Expansion form(const IVec3& f, const Vec3& p) {
    Expansion r;
    for (int i = 0; i < 3; ++i) r = sum(r, scale(Expansion(p[i]), static_cast<double>(f[i])));
    return r;
  }

  IBox edge_plane_box(std::uint32_t u, std::uint32_t v, const IVec3& f) const {
    const IBox &qu = boxes_[u], &qv = boxes_[v];
    const I fu = vec::dot(qu, f), fv = vec::dot(qv, f);
    const I den = fv - fu;
    IBox r;
    for (int i = 0; i < 3; ++i) r[i] = (qu[i] * fv - qv[i] * fu) / den;
    return r;
  }

  RVec3 exact_input(std::uint32_t i) const {
    const Vec3& p = mesh_.points[i];
    return {Rational(p[0]) - apex_q_[0], Rational(p[1]) - apex_q_[1], Rational(p[2]) - apex_q_[2]};
  }
  const RVec3& exact_normal() {
    if (!exact_nT_) {
      const Tri& T = mesh_.triangles[tri_];
      const RVec3 a = exact_input(T[0]);
      exact_nT_ = vec::cross(vec::sub(exact_input(T[1]), a), vec::sub(exact_input(T[2]), a));
    }
    return *exact_nT_;
  }

  const Mesh& mesh_;
  Vec3 apex_;
  RVec3 apex_q_;
  const UninitVector<IBox>& boxes_;
  const UninitVector<Ball>& balls_;
  std::uint32_t tri_ = 0;
  IBox nT_;
  I nA_;  // nT · (A − O), A the first vertex of T
  int orient_ = 0;
  std::optional<RVec3> exact_nT_;
  std::uint64_t evals_ = 0, fallbacks_ = 0;
};

}  // namespace tetratree::detail
