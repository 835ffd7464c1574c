#include "tetratree/deform/deform.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <thread>
#include <unordered_map>

#include <CGAL/Interval_nt.h>
#include <mpfr.h>

#include "tetratree/error.h"
#include "tetratree/numbers/vec.h"
#include "tetratree/tree/locate.h"

namespace tetratree {

namespace {

RVec3 rational_ivec(const IVec3& v) {
  return {Rational(static_cast<double>(v[0])), Rational(static_cast<double>(v[1])), Rational(static_cast<double>(v[2]))};
}
Rational det3(const RVec3& a, const RVec3& b, const RVec3& c) { return vec::dot(a, vec::cross(b, c)); }
RVec3 scaled(const RVec3& v, const Rational& k) { return {v[0] * k, v[1] * k, v[2] * k}; }

template <class F>
void parallel_for(std::size_t n, int threads, F f) {
  const std::size_t nt = static_cast<std::size_t>(std::max(1, threads));
  if (nt == 1 || n < 4096) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < nt; ++w)
    pool.emplace_back([&, w]() {
      for (std::size_t i = w * n / nt, e = (w + 1) * n / nt; i < e; ++i) f(i);
    });
  for (auto& t : pool) t.join();
}

// m·v with m = N / den (N integer) and v = Z / L (Z integer, L the lcm of
// its denominators): the numerators are integer dot products, and each
// coordinate is reduced once (the same value as m.linear(v), much cheaper).
class IntegerMatrix {
 public:
  explicit IntegerMatrix(const AffineMap& a) {
    mpz_set_ui(den_.mpz(), 1);
    for (const RVec3& row : a.m)
      for (const Rational& x : row) mpz_lcm(den_.mpz(), den_.mpz(), mpq_denref(x.mpq()));
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j) {
        const Rational& x = a.m[i][j];
        mpz_divexact(n_[i][j].mpz(), den_.mpz(), mpq_denref(x.mpq()));
        mpz_mul(n_[i][j].mpz(), n_[i][j].mpz(), mpq_numref(x.mpq()));
      }
  }
  RVec3 linear(const RVec3& v) const {
    CGAL::Gmpz l(1), t;
    std::array<CGAL::Gmpz, 3> z;
    for (const Rational& x : v) mpz_lcm(l.mpz(), l.mpz(), mpq_denref(x.mpq()));
    for (std::size_t j = 0; j < 3; ++j) {
      mpz_divexact(z[j].mpz(), l.mpz(), mpq_denref(v[j].mpq()));
      mpz_mul(z[j].mpz(), z[j].mpz(), mpq_numref(v[j].mpq()));
    }
    mpz_mul(l.mpz(), l.mpz(), den_.mpz());
    RVec3 out;
    for (std::size_t i = 0; i < 3; ++i) {
      mpz_set_ui(t.mpz(), 0);
      for (std::size_t j = 0; j < 3; ++j) mpz_addmul(t.mpz(), n_[i][j].mpz(), z[j].mpz());
      mpq_t q;
      mpq_init(q);
      mpq_set_num(q, t.mpz());
      mpq_set_den(q, l.mpz());
      mpq_canonicalize(q);
      out[i] = Rational(q);
      mpq_clear(q);
    }
    return out;
  }

 private:
  std::array<std::array<CGAL::Gmpz, 3>, 3> n_;
  CGAL::Gmpz den_;
};

std::string ray_name(const Vec3& id) { return exact_decimal(id[0]) + "," + exact_decimal(id[1]) + "," + exact_decimal(id[2]); }

// --- double-double arithmetic for the correctly rounded double output ------
struct DD {
  double hi, lo;
};
inline DD quick_two_sum(double a, double b) {
  const double s = a + b;
  return {s, b - (s - a)};
}
inline DD two_sum(double a, double b) {
  const double s = a + b, bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}
inline DD dd_add(DD a, DD b) {
  DD s = two_sum(a.hi, b.hi);
  const DD t = two_sum(a.lo, b.lo);
  s.lo += t.hi;
  s = quick_two_sum(s.hi, s.lo);
  s.lo += t.lo;
  return quick_two_sum(s.hi, s.lo);
}
// Dekker's product (exact without fused multiply-add; no overflow assumed).
inline DD two_prod(double a, double b) {
  const double p = a * b, split = 134217729.0;  // 2^27 + 1
  const double ta = split * a, ah = ta - (ta - a), al = a - ah;
  const double tb = split * b, bh = tb - (tb - b), bl = b - bh;
  return {p, ((ah * bh - p) + ah * bl + al * bh) + al * bl};
}
inline DD dd_mul(DD a, DD b) {
  DD p = two_prod(a.hi, b.hi);
  p.lo += a.hi * b.lo + a.lo * b.hi;
  return quick_two_sum(p.hi, p.lo);
}
inline DD dd_div(DD a, double b) {
  const double q1 = a.hi / b;
  const DD p = two_prod(q1, b);
  DD s = two_sum(a.hi, -p.hi);
  s.lo -= p.lo;
  s.lo += a.lo;
  return quick_two_sum(q1, (s.hi + s.lo) / b);
}
// x to 128 bits, then hi = round(x), lo = round(x − hi): |x − (hi + lo)| <= 2^-105 |x|.
DD to_dd(const Rational& x) {
  struct Scratch {
    mpfr_t v;
    Scratch() { mpfr_init2(v, 128); }
    ~Scratch() { mpfr_clear(v); }
  };
  static thread_local Scratch s;
  mpfr_set_q(s.v, x.mpq(), MPFR_RNDN);
  const double hi = mpfr_get_d(s.v, MPFR_RNDN);
  mpfr_sub_d(s.v, s.v, hi, MPFR_RNDN);
  return {hi, mpfr_get_d(s.v, MPFR_RNDN)};
}
// Whether every real in [y − e, y + e] rounds to y.hi (round to nearest):
// y.lo ± e stays strictly inside the half-gaps to y.hi's two neighbours.
inline bool rounds_to_hi(DD y, double e) {
  const double d = y.hi;
  if (!std::isfinite(d) || d == 0) return false;
  std::uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  double away, toward;  // neighbours of d away from and toward zero
  std::uint64_t b1 = bits + 1, b0 = bits - 1;
  std::memcpy(&away, &b1, sizeof away);
  std::memcpy(&toward, &b0, sizeof toward);
  const double gap_away = std::fabs(away - d) * 0.5, gap_toward = std::fabs(d - toward) * 0.5;
  const double up = d > 0 ? gap_away : gap_toward, down = d > 0 ? gap_toward : gap_away;
  const double e2 = e * 1.0001;
  return y.lo + e2 < up && y.lo - e2 > -down;
}

}  // namespace

// --- the rays of a tree ------------------------------------------------------

long TreeRays::find(const Vec3& id) const {
  const auto it = std::lower_bound(ids.begin(), ids.end(), id);
  return (it != ids.end() && *it == id) ? static_cast<long>(it - ids.begin()) : -1;
}

long TreeRays::leaf_index(NodeKey leaf) const {
  const auto it = std::lower_bound(leaf_order.begin(), leaf_order.end(), std::make_pair(leaf, std::uint32_t(0)));
  return (it != leaf_order.end() && it->first == leaf) ? static_cast<long>(it->second) : -1;
}

TreeRays tree_rays(const Tree& tree) {
  TreeRays t;
  t.leaves = tree.leaves();
  t.cones.reserve(t.leaves.size());
  for (NodeKey k : t.leaves) t.cones.push_back(tree.cone(k));
  for (std::uint32_t i = 0; i < t.leaves.size(); ++i) t.leaf_order.push_back({t.leaves[i], i});
  std::sort(t.leaf_order.begin(), t.leaf_order.end());
  for (const Cone& c : t.cones)
    for (const Vec3& r : c.ray) t.ids.push_back(r);
  std::sort(t.ids.begin(), t.ids.end());
  t.ids.erase(std::unique(t.ids.begin(), t.ids.end()), t.ids.end());
  const std::size_t n = t.ids.size();
  t.hanging.assign(n, false);
  t.from.assign(n, {0, 0});
  for (const Cone& c : t.cones)
    t.leaf_rays.push_back({static_cast<std::uint32_t>(t.find(c.ray[0])), static_cast<std::uint32_t>(t.find(c.ray[1])),
                           static_cast<std::uint32_t>(t.find(c.ray[2]))});

  // Stars: a corner a of leaf (a, b, c) sees the wedge (b, c) (det > 0); a
  // ray strictly inside the leaf's edge p→q (third corner s) sees (q, s) and
  // (s, p). Larger leaves first, so a hanging ray is derived from the largest
  // edge holding it.
  std::vector<std::array<std::uint32_t, 3>> wedges;  // (ray, u, v)
  std::vector<std::size_t> order(t.leaves.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key_depth(t.leaves[a]) < key_depth(t.leaves[b]); });
  for (std::size_t li : order) {
    const auto& r = t.leaf_rays[li];
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t p = r[static_cast<std::size_t>(i)], q = r[static_cast<std::size_t>((i + 1) % 3)],
                          s = r[static_cast<std::size_t>((i + 2) % 3)];
      wedges.push_back({p, q, s});
      std::function<void(std::uint32_t, std::uint32_t)> split = [&](std::uint32_t a, std::uint32_t b) {
        const Vec3 mid{0.5 * (t.ids[a][0] + t.ids[b][0]), 0.5 * (t.ids[a][1] + t.ids[b][1]),
                       0.5 * (t.ids[a][2] + t.ids[b][2])};
        const long m = t.find(mid);
        if (m < 0) return;
        const auto mu = static_cast<std::uint32_t>(m);
        if (!t.hanging[mu]) {
          t.hanging[mu] = true;
          t.from[mu] = {a, b};
        }
        wedges.push_back({mu, q, s});
        wedges.push_back({mu, s, p});
        split(a, mu);
        split(mu, b);
      };
      split(p, q);
    }
  }
  std::sort(wedges.begin(), wedges.end());
  t.wedge_start.assign(n + 1, 0);
  for (const auto& w : wedges) ++t.wedge_start[w[0] + 1];
  for (std::size_t i = 0; i < n; ++i) t.wedge_start[i + 1] += t.wedge_start[i];
  for (const auto& w : wedges) t.wedges.push_back({w[1], w[2]});
  return t;
}

RayState current_state(const Model& model, const TreeRays& rays) {
  RayState s;
  if (!model.deformed) {
    s.apex = to_rational(model.tree.apex());
    for (const Vec3& id : rays.ids) s.rays.push_back(to_rational(id));
    return s;
  }
  const DeformedTree& d = *model.deformed;
  if (d.rays.size() != rays.ids.size())
    throw InputError("model", "its deformed tree has " + std::to_string(d.rays.size()) + " rays, its tree " +
                                  std::to_string(rays.ids.size()));
  s.apex = d.apex;
  for (std::size_t i = 0; i < rays.ids.size(); ++i) {
    if (d.rays[i].first != rays.ids[i])
      throw InputError("model", "its deformed tree has ray " + ray_name(d.rays[i].first) + " where the tree has ray " +
                                    ray_name(rays.ids[i]));
    s.rays.push_back(d.rays[i].second);
  }
  return s;
}

DeformedTree to_deformed_tree(const TreeRays& rays, const RayState& state) {
  DeformedTree d;
  d.apex = state.apex;
  d.rays.reserve(rays.ids.size());
  for (std::size_t i = 0; i < rays.ids.size(); ++i) d.rays.push_back({rays.ids[i], state.rays[i]});
  return d;
}

// --- validity ----------------------------------------------------------------

namespace {

// Signs of determinants of ray triples, filtered: in double on the rounded
// vectors first, with an error bound far above the rounding of the inputs and
// of the six products (about 12 ulps of their absolute sum), exactly when the
// bound cannot decide.
class RaySigns {
 public:
  using ZVec = std::array<CGAL::Gmpz, 3>;
  explicit RaySigns(const RayState& s) : s_(s), d_(s.rays.size()), z_(s.rays.size()), have_z_(s.rays.size(), 0) {
    for (std::size_t i = 0; i < d_.size(); ++i) d_[i] = to_double(s.rays[i]);
  }
  int det(std::size_t a, std::size_t b, std::size_t c) const {
    const Vec3 &x = d_[a], &y = d_[b], &z = d_[c];
    const double v = x[0] * (y[1] * z[2] - y[2] * z[1]) + x[1] * (y[2] * z[0] - y[0] * z[2]) +
                     x[2] * (y[0] * z[1] - y[1] * z[0]);
    const double m = std::fabs(x[0]) * (std::fabs(y[1] * z[2]) + std::fabs(y[2] * z[1])) +
                     std::fabs(x[1]) * (std::fabs(y[2] * z[0]) + std::fabs(y[0] * z[2])) +
                     std::fabs(x[2]) * (std::fabs(y[0] * z[1]) + std::fabs(y[1] * z[0]));
    const double bound = 1e-14 * m + 1e-300;
    if (v > bound) return 1;
    if (v < -bound) return -1;
    return CGAL::sign(vec::dot(zvec(a), vec::cross(zvec(b), zvec(c))));
  }
  // Whether u and w point to the same side in the plane normal to r (exact;
  // only asked when det(r, u, w) = 0).
  bool same_side(std::size_t r, std::size_t u, std::size_t w) const {
    const ZVec &rr = zvec(r), &uu = zvec(u), &ww = zvec(w);
    return vec::dot(uu, ww) * vec::dot(rr, rr) - vec::dot(uu, rr) * vec::dot(rr, ww) > 0;
  }

 private:
  // The ray scaled by the lcm of its denominators: an integer vector with the
  // same direction (signs of determinants and of same_side are unchanged).
  const ZVec& zvec(std::size_t i) const {
    if (!have_z_[i]) {
      CGAL::Gmpz l(1);
      for (const Rational& x : s_.rays[i]) mpz_lcm(l.mpz(), l.mpz(), mpq_denref(x.mpq()));
      for (std::size_t j = 0; j < 3; ++j) {
        mpz_divexact(z_[i][j].mpz(), l.mpz(), mpq_denref(s_.rays[i][j].mpq()));
        mpz_mul(z_[i][j].mpz(), z_[i][j].mpz(), mpq_numref(s_.rays[i][j].mpq()));
      }
      have_z_[i] = 1;
    }
    return z_[i];
  }
  const RayState& s_;
  std::vector<Vec3> d_;
  mutable std::vector<ZVec> z_;
  mutable std::vector<char> have_z_;
};

}  // namespace

void check_valid(const TreeRays& rays, const RayState& s) {
  const RaySigns sign(s);
  for (std::size_t i = 0; i < rays.leaves.size(); ++i) {
    const auto& r = rays.leaf_rays[i];
    if (sign.det(r[0], r[1], r[2]) > 0) continue;
    const Rational d = det3(s.rays[r[0]], s.rays[r[1]], s.rays[r[2]]);
    throw InputError("deformation", "leaf " + key_to_string(rays.leaves[i]) + ": det(a', b', c') = " +
                                        rational_to_string(d) +
                                        (d == 0 ? " (the leaf collapses)" : " < 0 (the leaf is reflected)"));
  }
  // Winding: with every wedge (u, v) positive (det(r, u, v) > 0, from the
  // leaves' determinants), count the wedges whose half-open angle [u, v)
  // around r holds the direction w = the first wedge's u: the star turns that
  // many times around r.
  for (std::size_t ri = 0; ri < rays.ids.size(); ++ri) {
    const auto b = rays.wedge_start[ri], e = rays.wedge_start[ri + 1];
    if (b == e) continue;
    const std::size_t wi = rays.wedges[b][0];
    int turns = 0;
    for (auto k = b; k < e; ++k) {
      const std::size_t ui = rays.wedges[k][0], vi = rays.wedges[k][1];
      if (ui == wi) {  // [w, v) holds w
        ++turns;
        continue;
      }
      const int uw = sign.det(ri, ui, wi);
      bool in = false;
      if (uw > 0) {
        in = sign.det(ri, wi, vi) > 0;
      } else if (uw == 0) {  // w on u's line: inside iff on u's side of r
        in = sign.same_side(ri, ui, wi);
      }
      turns += in;
    }
    if (turns != 1)
      throw InputError("deformation", "ray " + ray_name(rays.ids[ri]) + ": its " + std::to_string(e - b) +
                                          " leaves turn " + std::to_string(turns) +
                                          " times around it (the deformation folds)");
  }
}

RayState apply(const Deformation& d, const TreeRays& rays, const RayState& state) {
  RayState s = state;
  switch (d.kind) {
    case Deformation::Kind::affine:
      if (d.affine.det() <= 0)
        throw InputError("deformation", d.name + ": determinant " + rational_to_string(d.affine.det()) +
                                            " <= 0 (a reflection or a collapse)");
      s.apex = d.affine.apply(state.apex);
      {
        const IntegerMatrix m(d.affine);
        for (std::size_t i = 0; i < s.rays.size(); ++i) s.rays[i] = m.linear(state.rays[i]);
      }
      break;
    case Deformation::Kind::rays:
      for (const auto& [id, v] : d.rays) {
        const long i = rays.find(id);
        if (i < 0) throw InputError("deformation", "unknown ray id " + ray_name(id));
        if (rays.hanging[static_cast<std::size_t>(i)])
          throw InputError("deformation", "ray " + ray_name(id) + " hangs on a larger leaf's edge: it is derived, not given");
        if (vec::is_zero(v)) throw InputError("deformation", "ray " + ray_name(id) + ": zero vector");
        s.rays[static_cast<std::size_t>(i)] = v;
      }
      break;
    case Deformation::Kind::field:
      for (std::size_t i = 0; i < s.rays.size(); ++i)
        if (!rays.hanging[i]) s.rays[i] = field_image(d.field, state.rays[i]);
      break;
  }
  // Hanging rays: linear along the edge they hang on (memoised recursion).
  std::vector<char> done(s.rays.size(), 0);
  std::function<void(std::size_t)> derive = [&](std::size_t i) {
    if (!rays.hanging[i] || done[i]) return;
    derive(rays.from[i][0]);
    derive(rays.from[i][1]);
    const Rational half(1, 2);
    s.rays[i] = scaled(vec::add(s.rays[rays.from[i][0]], s.rays[rays.from[i][1]]), half);
    done[i] = 1;
  };
  for (std::size_t i = 0; i < s.rays.size(); ++i) derive(i);
  check_valid(rays, s);
  return s;
}

// --- inverse maps ------------------------------------------------------------

namespace {

// The inverse map of every leaf of a state: x = P − O' has cone coordinates
// (x·n0, x·n1, x·n2)/D in the deformed leaf (n0 = b'×c', ...).
struct InverseFrames {
  std::vector<std::array<RVec3, 3>> n;
  std::vector<Rational> det;
  InverseFrames(const TreeRays& rays, const RayState& s) {
    n.resize(rays.leaves.size());
    det.resize(rays.leaves.size());
    for (std::size_t i = 0; i < rays.leaves.size(); ++i) {
      const auto& r = rays.leaf_rays[i];
      const RVec3 &a = s.rays[r[0]], &b = s.rays[r[1]], &c = s.rays[r[2]];
      n[i] = {vec::cross(b, c), vec::cross(c, a), vec::cross(a, b)};
      det[i] = vec::dot(a, n[i][0]);
    }
  }
  // Cone coordinates (unnormalised: times D) of x in leaf i.
  RVec3 coords(std::size_t i, const RVec3& x) const {
    return {vec::dot(x, n[i][0]), vec::dot(x, n[i][1]), vec::dot(x, n[i][2])};
  }
};

// The original point of x (= P' − O') seen in leaf i: O + Σ coord_k/D · id_k.
RVec3 original_point(const TreeRays& rays, const InverseFrames& f, std::size_t i, const RVec3& x, const RVec3& o) {
  const RVec3 c = f.coords(i, x);
  RVec3 p = o;
  for (int k = 0; k < 3; ++k) {
    const Rational ck = c[static_cast<std::size_t>(k)] / f.det[i];
    const Vec3& id = rays.ids[rays.leaf_rays[i][static_cast<std::size_t>(k)]];
    for (int j = 0; j < 3; ++j) p[static_cast<std::size_t>(j)] += ck * Rational(id[static_cast<std::size_t>(j)]);
  }
  return p;
}

// The leaf of each vertex: that of the first triangle using it; a vertex no
// triangle uses gets the first leaf holding its original point (`locate`).
std::vector<std::uint32_t> vertex_leaves(const Model& m, const TreeRays& rays,
                                         const std::function<std::uint32_t(std::size_t)>& unused) {
  const std::uint32_t none = ~0u;
  std::vector<std::uint32_t> out(m.vertex_count(), none);
  std::unordered_map<NodeKey, std::uint32_t> index;
  for (std::uint32_t i = 0; i < rays.leaves.size(); ++i) index[rays.leaves[i]] = i;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto it = index.find(m.node[t]);
    if (it == index.end()) throw InputError("model", "triangle " + std::to_string(t) + ": node is not a leaf of its tree");
    for (std::uint32_t v : m.triangles[t])
      if (out.at(v) == none) out[v] = it->second;
  }
  for (std::size_t v = 0; v < out.size(); ++v)
    if (out[v] == none) out[v] = unused(v);
  return out;
}

// locate_deformed on a state already gathered (rays, their state, its frames).
std::vector<std::vector<DeformedLocation>> locate_in(const Model& model, const TreeRays& rays, const RayState& s,
                                                     const InverseFrames& f, const std::vector<RVec3>& points);

}  // namespace

std::vector<RVec3> pull_back(const Model& model, const TreeRays& rays) {
  if (!model.deformed) {
    if (model.exact_points.size() != model.vertex_count()) throw UsageError("the model has no exact points");
    return model.exact_points;
  }
  if (model.exact_points.size() != model.vertex_count())
    throw UsageError("a deformed model without exact points cannot be pulled back");
  const RayState s = current_state(model, rays);
  const InverseFrames f(rays, s);
  const RVec3 o = to_rational(model.tree.apex());
  std::vector<RVec3> pts(model.exact_points.size());
  auto unused = [&](std::size_t v) -> std::uint32_t {
    const auto loc = locate_in(model, rays, s, f, {model.exact_points[v]});
    if (loc[0].empty()) throw InputError("model", "vertex " + std::to_string(v) + " lies in no deformed leaf");
    return static_cast<std::uint32_t>(rays.leaf_index(loc[0][0].leaf));
  };
  const auto leaf = vertex_leaves(model, rays, unused);
  for (std::size_t v = 0; v < pts.size(); ++v)
    pts[v] = original_point(rays, f, leaf[v], vec::sub(model.exact_points[v], s.apex), o);
  return pts;
}

// --- the deformer ------------------------------------------------------------

Deformer::Deformer(const Model& model, const Mesh& input) : model_(model), rays_(tree_rays(model.tree)) {
  const Fingerprint none;
  if (model.input != none && model.input != fingerprint(input))
    throw InputError("model", "made from a different mesh (fingerprint " + fingerprint_hex(model.input.hash) + ", the input's " +
                                  fingerprint_hex(fingerprint(input).hash) + ")");
  if (model.input_points != input.points.size())
    throw InputError("model", "made from a mesh with " + std::to_string(model.input_points) + " points, the input has " +
                                  std::to_string(input.points.size()));
  state_ = current_state(model, rays_);
  original_ = &model.exact_points;
  if (model.deformed) {
    own_ = pull_back(model, rays_);
    original_ = &own_;
  } else if (model.exact_points.size() != model.vertex_count()) {
    own_.reserve(model.vertex_count());
    for (std::size_t i = 0; i < model.input_points; ++i) own_.push_back(to_rational(input.points[i]));
    for (std::size_t i = 0; i < model.new_vertices.size(); ++i) own_.push_back(exact_new_vertex(model, input, i));
    original_ = &own_;
  }
  const std::vector<RVec3>& original = *original_;
  const Vec3 o = model.tree.apex();
  auto unused = [&](std::size_t v) -> std::uint32_t {
    const auto holders = leaves_holding(model.tree, vec::sub(original[v], to_rational(o)));
    TETRATREE_CHECK(!holders.empty(), "a point in no leaf");
    return static_cast<std::uint32_t>(rays_.leaf_index(holders[0]));
  };
  vertex_leaf_ = vertex_leaves(model, rays_, unused);
  // λ_k = form_k · ray_k per leaf: small integers, exact in double (checked).
  std::vector<Vec3> lambda(rays_.cones.size());
  for (std::size_t l = 0; l < rays_.cones.size(); ++l)
    for (std::size_t k = 0; k < 3; ++k) {
      const Rational x = vec::dot(to_rational(rays_.cones[l].ray[k]), rational_ivec(rays_.cones[l].form[k]));
      lambda[l][k] = rational_to_double(x);
      TETRATREE_CHECK(Rational(lambda[l][k]) == x && x > 0, "a cone's scale is not a small positive integer");
    }
  dd_.resize(original.size());
  for (std::size_t v = 0; v < original.size(); ++v) {
    const std::size_t l = vertex_leaf_[v];
    const Cone& c = rays_.cones[l];
    // q = P − O in double-double: P exact in double for input points, else
    // rounded from 128 bits; |error| <= 2^-104 (|P| + |O|) per coordinate.
    std::array<DD, 3> q;
    Vec3 mag;
    for (std::size_t j = 0; j < 3; ++j) {
      const DD p = v < model.input_points ? DD{input.points[v][j], 0} : to_dd(original[v][j]);
      q[j] = dd_add(p, DD{-o[j], 0});
      mag[j] = std::fabs(p.hi) + std::fabs(o[j]);
    }
    for (std::size_t k = 0; k < 3; ++k) {
      DD sum{0, 0};
      double m = 0;
      for (std::size_t j = 0; j < 3; ++j) {
        const auto f = static_cast<double>(c.form[k][j]);
        sum = dd_add(sum, dd_mul(DD{f, 0}, q[j]));
        m += std::fabs(f) * mag[j];
      }
      const DD x = dd_div(sum, lambda[l][k]);
      dd_[v][2 * k] = x.hi;
      dd_[v][2 * k + 1] = x.lo;
      dd_[v][6 + k] = m / lambda[l][k] * (1 + 0x1p-40);
    }
  }
}

RVec3 Deformer::exact_coords(std::size_t v) const {
  const Cone& c = rays_.cones[vertex_leaf_[v]];
  const RVec3 q = vec::sub((*original_)[v], to_rational(model_.tree.apex()));
  RVec3 out;
  for (std::size_t k = 0; k < 3; ++k) {
    const RVec3 f = rational_ivec(c.form[k]);
    out[k] = vec::dot(q, f) / vec::dot(to_rational(c.ray[k]), f);
  }
  return out;
}

RVec3 Deformer::exact_image(const RayState& t, std::size_t v) const {
  const auto& r = rays_.leaf_rays[vertex_leaf_[v]];
  const RVec3 c = exact_coords(v);
  RVec3 p = t.apex;
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t j = 0; j < 3; ++j) p[j] += c[k] * t.rays[r[k]][j];
  return p;
}

std::vector<RVec3> Deformer::exact_points(const RayState& t, int threads) const {
  std::vector<RVec3> out(dd_.size());
  parallel_for(out.size(), threads, [&](std::size_t v) { out[v] = exact_image(t, v); });
  return out;
}

std::vector<Vec3> Deformer::double_points(const RayState& t, std::size_t* exact_fallbacks, int threads) const {
  // Double-double images of the apex and rays, once per deformation.
  std::vector<std::array<DD, 3>> ray(t.rays.size());
  parallel_for(ray.size(), threads, [&](std::size_t i) {
    for (std::size_t j = 0; j < 3; ++j) ray[i][j] = to_dd(t.rays[i][j]);
  });
  std::array<DD, 3> apex;
  for (std::size_t j = 0; j < 3; ++j) apex[j] = to_dd(t.apex[j]);
  std::vector<Vec3> out(dd_.size());
  std::vector<char> redo(dd_.size(), 0);
  parallel_for(out.size(), threads, [&](std::size_t v) {
    const auto& r = rays_.leaf_rays[vertex_leaf_[v]];
    const auto& c = dd_[v];
    for (std::size_t j = 0; j < 3; ++j) {
      DD y = apex[j];
      double mag = std::fabs(apex[j].hi);
      for (std::size_t k = 0; k < 3; ++k) {
        const DD& rk = ray[r[k]][j];
        y = dd_add(y, dd_mul(DD{c[2 * k], c[2 * k + 1]}, rk));
        mag += c[6 + k] * std::fabs(rk.hi);
      }
      // The coordinates err by <= 2^-100 of their magnitude bounds, the rays
      // and apex by 2^-104, each dd operation by a few 2^-106 of the
      // magnitudes summed: 2^-96 leaves a wide margin (1e-300: underflow).
      const double e = std::ldexp(mag, -96) + 1e-300;
      if (rounds_to_hi(y, e)) out[v][j] = y.hi;
      else redo[v] = 1;
    }
  });
  std::size_t n_redo = 0;
  for (std::size_t v = 0; v < out.size(); ++v)
    if (redo[v]) {
      out[v] = to_double(exact_image(t, v));
      ++n_redo;
    }
  if (exact_fallbacks) *exact_fallbacks = n_redo;
  return out;
}

Model Deformer::model(const RayState& target, const DeformOptions& options) const {
  Model m = model_;
  m.deformed = to_deformed_tree(rays_, target);
  m.approximate = false;
  m.points = double_points(target, nullptr, options.threads);
  if (options.exact) m.exact_points = exact_points(target, options.threads);
  else m.exact_points.clear();
  return m;
}

Model deform(const Model& model, const Mesh& input, const Deformation& d, const DeformOptions& options) {
  const Deformer deformer(model, input);
  return deformer.model(apply(d, deformer.rays(), deformer.state()), options);
}

// --- location in a deformed tree -----------------------------------------------

namespace {

std::vector<std::vector<DeformedLocation>> locate_in(const Model& model, const TreeRays& rays, const RayState& s,
                                                     const InverseFrames& f, const std::vector<RVec3>& points) {
  auto leaf_location = [&](std::size_t i, const RVec3& x) {
    const RVec3 c = f.coords(i, x);
    std::array<int, 3> sg;
    for (int k = 0; k < 3; ++k) sg[static_cast<std::size_t>(k)] = CGAL::sign(c[static_cast<std::size_t>(k)]);
    return location_from_signs(sg);
  };
  // The frames' enclosures, to skip in intervals the leaves certainly not holding p.
  using Interval = CGAL::Interval_nt<false>;
  std::vector<std::array<std::array<Interval, 3>, 3>> boxes(f.n.size());
  for (std::size_t i = 0; i < f.n.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t j = 0; j < 3; ++j) boxes[i][k][j] = CGAL::to_interval(f.n[i][k][j]);
  std::vector<std::vector<DeformedLocation>> out;
  for (const RVec3& p : points) {
    const RVec3 x = vec::sub(p, s.apex);
    std::vector<DeformedLocation> found;
    // The guess: descend into children whose cone spanned by their deformed
    // corners holds p (closed), stop at the first leaf holding it inside.
    std::function<bool(NodeKey, const Cone&)> descend = [&](NodeKey key, const Cone& cone) {
      if (model.tree.is_leaf(key)) {
        const long i = rays.leaf_index(key);
        const ConeLocation l = leaf_location(static_cast<std::size_t>(i), x);
        if (l.where == Location::inside) {
          found.push_back({key, l});
          return true;
        }
        return false;
      }
      for (int c = 0; c < 4; ++c) {
        const Cone child = child_cone(cone, c);
        std::array<RVec3, 3> r;
        bool known = true;
        for (int k = 0; k < 3; ++k) {
          const long ri = rays.find(child.ray[static_cast<std::size_t>(k)]);
          if (ri < 0) {
            known = false;
            break;
          }
          r[static_cast<std::size_t>(k)] = s.rays[static_cast<std::size_t>(ri)];
        }
        if (known) {
          const Rational d = det3(r[0], r[1], r[2]);
          if (d <= 0 || det3(x, r[1], r[2]) * d < 0 || det3(r[0], x, r[2]) * d < 0 || det3(r[0], r[1], x) * d < 0) continue;
        }
        if (descend(child_key(key, c), child)) return true;
      }
      return false;
    };
    const auto& roots = root_cones(model.tree.roots());
    bool done = false;
    for (std::size_t r = 0; r < roots.size() && !done; ++r) done = descend(root_key(static_cast<int>(r)), roots[r]);
    if (!done) {  // on a boundary, or the guess missed: every leaf not certainly outside
      found.clear();
      CGAL::Protect_FPU_rounding<true> guard;
      const std::array<Interval, 3> xb{CGAL::to_interval(x[0]), CGAL::to_interval(x[1]), CGAL::to_interval(x[2])};
      for (std::size_t i = 0; i < rays.leaves.size(); ++i) {
        bool outside = false;
        for (int k = 0; k < 3 && !outside; ++k) outside = vec::dot(boxes[i][static_cast<std::size_t>(k)], xb).sup() < 0;
        if (outside) continue;
        const ConeLocation l = leaf_location(i, x);
        if (l.where != Location::outside) found.push_back({rays.leaves[i], l});
      }
    }
    out.push_back(std::move(found));
  }
  return out;
}

}  // namespace

std::vector<std::vector<DeformedLocation>> locate_deformed(const Model& model, const std::vector<RVec3>& points) {
  const TreeRays rays = tree_rays(model.tree);
  const RayState s = current_state(model, rays);
  return locate_in(model, rays, s, InverseFrames(rays, s), points);
}

LeafFrames leaf_frames(const Model& model) {
  const TreeRays rays = tree_rays(model.tree);
  const RayState s = current_state(model, rays);
  InverseFrames f(rays, s);
  return {s.apex, rays.leaves, std::move(f.n)};
}

std::vector<RVec3> pull_back_points(const Model& model, const std::vector<RVec3>& points) {
  if (!model.deformed) return points;
  const TreeRays rays = tree_rays(model.tree);
  const RayState s = current_state(model, rays);
  const InverseFrames f(rays, s);
  const RVec3 o = to_rational(model.tree.apex());
  const auto found = locate_in(model, rays, s, f, points);
  std::vector<RVec3> out;
  out.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    TETRATREE_CHECK(!found[i].empty(), "a point in no deformed leaf");
    const long leaf = rays.leaf_index(found[i][0].leaf);
    out.push_back(original_point(rays, f, static_cast<std::size_t>(leaf), vec::sub(points[i], s.apex), o));
  }
  return out;
}

}  // namespace tetratree
