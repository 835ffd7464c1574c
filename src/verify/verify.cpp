// The verifier on CGAL's exact kernel: every sign below is an Epeck predicate
// (orientation, coplanar_orientation, collinear, Plane_3::oriented_side,
// do_intersect, squared_distance comparisons) on the model's points and on
// cone planes built from the tree's ray directions. Epeck filters each
// predicate with intervals and evaluates it exactly only when that is
// uncertain; points are converted once per vertex.
#include "tetratree/verify/verify.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>

#include "tetratree/cases/cases.h"
#include "tetratree/error.h"
#include "tetratree/mesh/topology.h"

namespace tetratree {

bool VerifyReport::ok() const {
  for (const auto& c : checks)
    if (c.failures) return false;
  return true;
}

std::size_t VerifyReport::failures(const std::string& check) const {
  for (const auto& c : checks)
    if (c.name == check) return c.failures;
  return 0;
}

namespace {

std::string index_list(const std::vector<std::size_t>& v) {
  std::ostringstream s;
  for (std::size_t i = 0; i < v.size() && i < 10; ++i) s << (i ? ", " : "") << v[i];
  if (v.size() > 10) s << ", ...";
  return s.str();
}

}  // namespace

std::string VerifyReport::text() const {
  std::ostringstream s;
  s << "verified " << triangles << " triangles, " << vertices << " vertices"
    << (approximate ? " (approximate model: double coordinates)" : " (exact coordinates)") << "\n";
  for (const auto& c : checks) {
    s << (c.failures ? "FAIL " : "ok   ") << c.name;
    if (c.failures) s << ": " << c.failures << " violation(s)";
    s << "\n";
    for (const auto& e : c.examples) s << "       " << e << "\n";
  }
  if (approximate) {
    s << "rounding: tolerance " << tolerance << ", largest deviation " << max_deviation << "\n";
    s << "  " << rounded_outside.size() << " triangle(s) leave their cone within the tolerance"
      << (rounded_outside.empty() ? "" : ": " + index_list(rounded_outside)) << "\n";
    s << "  " << rounded_degenerate.size() << " triangle(s) made degenerate by rounding"
      << (rounded_degenerate.empty() ? "" : ": " + index_list(rounded_degenerate)) << "\n";
    s << "  " << rounded_flipped.size() << " triangle(s) flipped by rounding"
      << (rounded_flipped.empty() ? "" : ": " + index_list(rounded_flipped)) << "\n";
  }
  s << (ok() ? "all properties hold" : "some properties do not hold") << "\n";
  return s.str();
}

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = K::FT;
using Pt = K::Point_3;
using Vc = K::Vector_3;
using Pl = K::Plane_3;

// Epeck's exact number type is Gmpq or a GMP-backed rational (mpq_class):
// either is built from the Gmpq's mpq_t without rounding.
template <class ET>
FT make_ft(const Rational& q) {
  if constexpr (std::is_same_v<ET, Rational>) return FT(ET(q));  // dependent on ET: clang checks both branches otherwise
  else return FT(ET(q.mpq()));
}
FT to_ft(const Rational& q) { return make_ft<FT::ET>(q); }
Pt to_point(const RVec3& p) { return Pt(to_ft(p[0]), to_ft(p[1]), to_ft(p[2])); }
Pt to_point(const Vec3& p) { return Pt(p[0], p[1], p[2]); }
Vc to_vector(const Vec3& v) { return Vc(v[0], v[1], v[2]); }
Vc to_vector(const IVec3& v) {
  return Vc(static_cast<double>(v[0]), static_cast<double>(v[1]), static_cast<double>(v[2]));
}

std::uint64_t ekey(std::uint32_t a, std::uint32_t b) { return (static_cast<std::uint64_t>(a) << 32) | b; }
std::uint64_t ukey(std::uint32_t a, std::uint32_t b) { return a < b ? ekey(a, b) : ekey(b, a); }

// Runs f(i) for i in [0, n) on `threads` workers; rethrows the first exception.
template <class F>
void parallel_for(int threads, std::size_t n, F&& f) {
  if (threads <= 1 || n < 2) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  const std::size_t grain = std::max<std::size_t>(1, n / (static_cast<std::size_t>(threads) * 64));
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&]() {
    try {
      for (std::size_t lo; (lo = next.fetch_add(grain)) < n;)
        for (std::size_t i = lo; i < std::min(n, lo + grain); ++i) f(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// Failures of one check, collected from any thread; the report keeps the
// first few by `order` (a triangle, vertex or piece number), so that it does
// not depend on the thread count.
class Checker {
 public:
  Checker(VerifyReport& r, const std::string& name) : c_(&r.checks.emplace_back()) { c_->name = name; }
  Checker(const Checker&) = delete;
  ~Checker() { finish(); }
  template <class... A>
  void fail(std::uint64_t order, const A&... parts) {
    std::ostringstream s;
    (s << ... << parts);
    std::lock_guard<std::mutex> lock(mutex_);
    ++count_;
    if (examples_.size() < 4096) examples_.emplace_back(order, s.str());
  }
  std::size_t failures() const { return count_; }
  void finish() {
    if (!c_) return;
    std::sort(examples_.begin(), examples_.end());
    c_->failures = count_;
    for (std::size_t i = 0; i < examples_.size() && i < 5; ++i) c_->examples.push_back(examples_[i].second);
    c_ = nullptr;
  }

 private:
  VerifyCheck* c_;
  std::mutex mutex_;
  std::size_t count_ = 0;
  std::vector<std::pair<std::uint64_t, std::string>> examples_;
};

// A leaf cone in Epeck: its rays and its face planes, face i through O and
// rays i+1, i+2, oriented so that ray i is on its positive side (the cone is
// where all three are >= 0).
struct LeafGeom {
  std::array<Vc, 3> ray;
  std::array<Pl, 3> face;
};

LeafGeom leaf_geom(const Pt& O, const Cone& c) {
  LeafGeom g;
  for (int i = 0; i < 3; ++i) g.ray[i] = to_vector(c.ray[i]);
  for (int i = 0; i < 3; ++i) {
    g.face[i] = Pl(O, O + g.ray[(i + 1) % 3], O + g.ray[(i + 2) % 3]);
    if (g.face[i].oriented_side(O + g.ray[i]) != CGAL::ON_POSITIVE_SIDE) g.face[i] = g.face[i].opposite();
  }
  return g;
}

// First non-zero component positive (DESIGN §2.6).
bool lex_positive(const Vc& n) {
  for (int k = 0; k < 3; ++k) {
    const CGAL::Sign s = CGAL::sign(n[k]);
    if (s != CGAL::ZERO) return s == CGAL::POSITIVE;
  }
  return false;
}

int side(const Pl& pl, const Pt& p) { return static_cast<int>(pl.oriented_side(p)); }

// The case of (T = abc, leaf g) from T and the cone alone (cases.h, in the
// order of precedence the taxonomy gives).
Case classify(const std::array<Pt, 3>& t, const Pt& O, const LeafGeom& g) {
  std::array<std::array<int, 3>, 3> s;  // s[k][i]: corner k against face i
  bool all_in = true;
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) {
      s[k][i] = side(g.face[i], t[k]);
      all_in = all_in && s[k][i] >= 0;
    }
  if (all_in) return Case::whole;
  for (int i = 0; i < 3; ++i)
    if (s[0][i] == 0 && s[1][i] == 0 && s[2][i] == 0) return Case::coplanar;
  if (CGAL::orientation(t[0], t[1], t[2], O) == CGAL::COPLANAR) {
    bool in = true;
    for (int k = 0; k < 3 && in; ++k) in = CGAL::coplanar_orientation(t[k], t[(k + 1) % 3], t[(k + 2) % 3], O) != CGAL::NEGATIVE;
    if (in) return Case::through_apex;
  }
  // An edge of T crossing a ray of C at one point inside the edge.
  for (int k = 0; k < 3; ++k) {
    const K::Segment_3 e(t[k], t[(k + 1) % 3]);
    for (int j = 0; j < 3; ++j) {
      const K::Ray_3 r(O, g.ray[j]);
      if (!CGAL::do_intersect(e, r)) continue;
      const auto x = CGAL::intersection(e, r);
      if (const Pt* p = x ? boost::get<Pt>(&*x) : nullptr)
        if (*p != e.source() && *p != e.target()) return Case::edge_on_ray;
    }
  }
  CaseCounts counts;
  for (int k = 0; k < 3; ++k) {
    const bool in = s[k][0] >= 0 && s[k][1] >= 0 && s[k][2] >= 0;
    if (in && (s[k][0] == 0 || s[k][1] == 0 || s[k][2] == 0)) return Case::vertex_on_boundary;
    counts.n_in += in;
  }
  const K::Triangle_3 tri(t[0], t[1], t[2]);
  for (int j = 0; j < 3; ++j) counts.n_rays += CGAL::do_intersect(K::Ray_3(O, g.ray[j]), tri);
  for (int i = 0; i < 3; ++i) {
    bool crossed = false;
    for (int k = 0; k < 3 && !crossed; ++k) {
      const int a = s[k][i], b = s[(k + 1) % 3][i];
      if (a * b >= 0) continue;
      const auto x = CGAL::intersection(K::Segment_3(t[k], t[(k + 1) % 3]), g.face[i]);
      const Pt* p = x ? boost::get<Pt>(&*x) : nullptr;
      crossed = p && side(g.face[(i + 1) % 3], *p) > 0 && side(g.face[(i + 2) % 3], *p) > 0;
    }
    counts.n_faces += crossed;
  }
  return generic_case(counts);
}

// One input triangle in Epeck: corners, normal, and the three planes through
// its edges perpendicular to it, each positive towards the triangle.
struct InputTri {
  std::array<Pt, 3> c;
  Vc n;
  Pl plane;
  std::array<Pl, 3> edge;  // edge k joins corners k and k + 1
};

InputTri input_tri(const Pt& a, const Pt& b, const Pt& c) {
  InputTri t;
  t.c = {a, b, c};
  t.n = CGAL::cross_product(b - a, c - a);
  t.plane = Pl(a, t.n);
  for (int k = 0; k < 3; ++k) {
    const Pt& p = t.c[k];
    t.edge[k] = Pl(p, t.c[(k + 1) % 3], p + t.n);
    if (t.edge[k].oriented_side(t.c[(k + 2) % 3]) != CGAL::ON_POSITIVE_SIDE) t.edge[k] = t.edge[k].opposite();
  }
  return t;
}

// The length of the cycle of `next` through its first vertex; 0 when that
// walk leaves the map.
std::size_t cycle_length(const std::unordered_map<std::uint32_t, std::uint32_t>& next) {
  if (next.empty()) return 0;
  const std::uint32_t start = next.begin()->first;
  std::uint32_t x = start;
  std::size_t len = 0;
  do {
    const auto it = next.find(x);
    if (it == next.end()) return 0;
    x = it->second;
    ++len;
  } while (x != start && len <= next.size());
  return x == start ? len : 0;
}

struct Group {  // the triangles of one (input triangle, leaf) piece
  std::uint32_t source;
  NodeKey leaf;
  std::vector<std::uint32_t> faces;
};

// Shared state of one verification.
class Verifier {
 public:
  Verifier(const Model& m, const Mesh& in, const VerifyOptions& o, const std::vector<RVec3>* exact)
      : m_(m), in_(in), o_(o), threads_(std::max(1, o.threads)), approx_(m.approximate), exact_(exact),
        F_(m.triangles) {}

  VerifyReport run() {
    const auto t0 = std::chrono::steady_clock::now();
    rep_.approximate = approx_;
    rep_.checks.reserve(16);  // Checkers keep pointers into it
    rep_.triangles = F_.size();
    rep_.vertices = nv_ = approx_ ? m_.points.size() : exact_->size();
    if (structure()) {
      prepare();
      progress(0.15);
      in_cone();
      progress(0.35);
      non_degenerate();
      tiling();
      progress(0.6);
      conforming();
      progress(0.8);
      pieces();
    } else {
      for (const char* name : {"in_cone", "tiling", "non_degenerate", "conforming", "minimal", "tie_break", "cases"}) {
        Checker c(rep_, name);
        c.fail(0, "not checked: the model's structure is broken");
      }
    }
    progress(1.0);
    rep_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::move(rep_);
  }

 private:
  void progress(double f) const {
    if (o_.progress) o_.progress(f);
  }

  // --- structure: false when nothing else can be checked ------------------
  bool structure() {
    Checker c(rep_, "structure");
    const std::size_t n_in = in_.points.size();
    if (m_.node.size() != F_.size() || m_.source.size() != F_.size() || (!m_.kase.empty() && m_.kase.size() != F_.size())) {
      c.fail(0, "per-face properties do not match the triangle count");
      return false;
    }
    if (m_.input.points != 0 && m_.input != fingerprint(in_)) {
      c.fail(0, "the model was made from another mesh (input fingerprint differs)");
      return false;
    }
    if (nv_ < n_in) {
      c.fail(0, "the model has ", nv_, " vertices, fewer than the input's ", n_in);
      return false;
    }
    if (m_.input_points != n_in) c.fail(0, "the model records ", m_.input_points, " input points, the input has ", n_in);
    for (std::size_t i = 0; i < n_in; ++i) {
      const bool same = approx_ ? m_.points[i] == in_.points[i] : (*exact_)[i] == to_rational(in_.points[i]);
      if (!same) c.fail(i, "input vertex ", i, " was moved");
    }
    in_degenerate_.assign(in_.triangles.size(), 0);
    for (std::size_t t = 0; t < in_.triangles.size(); ++t) {
      const Tri& T = in_.triangles[t];
      in_degenerate_[t] = CGAL::collinear(to_point(in_.points[T[0]]), to_point(in_.points[T[1]]), to_point(in_.points[T[2]]));
    }
    bool fatal = false;
    for (std::size_t f = 0; f < F_.size(); ++f) {
      const Tri& t = F_[f];
      if (t[0] >= nv_ || t[1] >= nv_ || t[2] >= nv_) {
        c.fail(f, "triangle ", f, " has a vertex index out of range");
        fatal = true;
        continue;
      }
      if (repeats_a_corner(t)) c.fail(f, "triangle ", f, " repeats a vertex");
      if (m_.source[f] >= in_.triangles.size()) {
        c.fail(f, "triangle ", f, " has source ", m_.source[f], " out of range");
        fatal = true;
        continue;
      }
      if (in_degenerate_[m_.source[f]]) {
        c.fail(f, "triangle ", f, " comes from a zero-area input triangle");
        fatal = true;
      }
      if (!m_.tree.is_leaf(m_.node[f])) {
        c.fail(f, "triangle ", f, " is assigned to node ", key_to_string(m_.node[f]), ", not a leaf of the tree");
        fatal = true;
      }
      if (!m_.kase.empty() && !is_case_code(m_.kase[f])) c.fail(f, "triangle ", f, " has an unknown case code ", m_.kase[f]);
    }
    return !fatal;
  }

  // --- Epeck points, input triangles, groups, leaf cones -------------------
  void prepare() {
    O_ = to_point(m_.tree.apex());
    P_.resize(nv_);
    parallel_for(threads_, nv_, [&](std::size_t i) { P_[i] = approx_ ? to_point(m_.points[i]) : to_point((*exact_)[i]); });
    if (approx_) {
      double big = std::max({std::abs(m_.tree.apex()[0]), std::abs(m_.tree.apex()[1]), std::abs(m_.tree.apex()[2])});
      for (const Vec3& p : m_.points) big = std::max({big, std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
      const double ulp = big > 0 ? std::nextafter(big, HUGE_VAL) - big : std::numeric_limits<double>::denorm_min();
      rep_.tolerance = 2 * ulp;
      tol2_ = FT(rep_.tolerance) * FT(rep_.tolerance);
    }
    T_.resize(in_.triangles.size());
    parallel_for(threads_, in_.triangles.size(), [&](std::size_t t) {
      if (in_degenerate_[t]) return;
      const Tri& T = in_.triangles[t];
      T_[t] = input_tri(P_[T[0]], P_[T[1]], P_[T[2]]);
    });
    by_source_.assign(in_.triangles.size(), {});
    for (std::uint32_t f = 0; f < F_.size(); ++f) by_source_[m_.source[f]].push_back(f);
    std::map<std::pair<std::uint32_t, NodeKey>, std::size_t> at;
    for (std::uint32_t f = 0; f < F_.size(); ++f) {
      auto [it, fresh] = at.emplace(std::make_pair(m_.source[f], m_.node[f]), groups_.size());
      if (fresh) groups_.push_back({m_.source[f], m_.node[f], {}});
      groups_[it->second].faces.push_back(f);
    }
    std::vector<NodeKey> leaves;
    for (NodeKey k : m_.node) leaves.push_back(k);
    std::sort(leaves.begin(), leaves.end());
    leaves.erase(std::unique(leaves.begin(), leaves.end()), leaves.end());
    std::vector<LeafGeom> geoms(leaves.size());
    parallel_for(threads_, leaves.size(), [&](std::size_t i) { geoms[i] = leaf_geom(O_, m_.tree.cone(leaves[i])); });
    for (std::size_t i = 0; i < leaves.size(); ++i) leaf_.emplace(leaves[i], std::move(geoms[i]));
  }

  // Whether p is within the tolerance of plane pl's non-negative side (always
  // false for an exact model); records the deviation.
  bool within_tolerance(const Pl& pl, const Pt& p) {
    if (!approx_) return false;
    const FT d2 = CGAL::squared_distance(pl, p);
    note_deviation(d2);
    return d2 <= tol2_;
  }
  void note_deviation(const FT& d2) {
    const double d = std::sqrt(CGAL::to_double(d2));
    std::lock_guard<std::mutex> lock(dev_mutex_);
    rep_.max_deviation = std::max(rep_.max_deviation, d);
  }
  // p on the plane: exactly, or within the tolerance. A `required` fact
  // records its deviation whatever it is; a classifying question only when
  // the answer is yes.
  bool on(const Pl& pl, const Pt& p, bool required = false) {
    const int s = side(pl, p);
    if (s == 0) return true;
    if (!approx_) return false;
    const FT d2 = CGAL::squared_distance(pl, p);
    const bool yes = d2 <= tol2_;
    if (yes || required) note_deviation(d2);
    return yes;
  }
  // p on the non-negative side of the plane, up to the tolerance.
  bool above(const Pl& pl, const Pt& p) { return side(pl, p) >= 0 || within_tolerance(pl, p); }

  // --- (1) in cone --------------------------------------------------------
  void in_cone() {
    Checker c(rep_, "in_cone");
    // Per leaf, its distinct vertices, each tested once against its 3 faces.
    std::vector<std::pair<NodeKey, std::uint32_t>> pairs;
    pairs.reserve(3 * F_.size());
    for (std::uint32_t f = 0; f < F_.size(); ++f)
      for (int k = 0; k < 3; ++k) pairs.emplace_back(m_.node[f], F_[f][k]);
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    std::vector<char> state(pairs.size(), 0);  // 0 in, 1 within tolerance outside, 2 outside
    parallel_for(threads_, pairs.size(), [&](std::size_t i) {
      const LeafGeom& g = leaf_.at(pairs[i].first);
      const Pt& p = P_[pairs[i].second];
      for (int j = 0; j < 3; ++j)
        if (side(g.face[j], p) < 0) state[i] = std::max<char>(state[i], within_tolerance(g.face[j], p) ? 1 : 2);
    });
    for (std::uint32_t f = 0; f < F_.size(); ++f) {
      char worst = 0;
      for (int k = 0; k < 3; ++k) {
        const auto it = std::lower_bound(pairs.begin(), pairs.end(), std::make_pair(m_.node[f], F_[f][k]));
        worst = std::max(worst, state[static_cast<std::size_t>(it - pairs.begin())]);
      }
      if (worst == 2) c.fail(f, "triangle ", f, " leaves the cone of leaf ", key_to_string(m_.node[f]));
      else if (worst == 1) rep_.rounded_outside.push_back(f);
    }
  }

  // A triangle thinner than 2τ (approximate models): rounding may flip or flatten it.
  bool thin(const Pt& p, const Pt& q, const Pt& r) const {
    if (!approx_) return false;
    const Vc x = CGAL::cross_product(q - p, r - p);
    const FT l2 = std::max({CGAL::squared_distance(p, q), CGAL::squared_distance(q, r), CGAL::squared_distance(r, p)});
    return x.squared_length() <= FT(4) * tol2_ * l2;
  }

  // --- (3) non-degenerate -------------------------------------------------
  void non_degenerate() {
    Checker c(rep_, "non_degenerate");
    std::vector<char> flat(F_.size(), 0);
    parallel_for(threads_, F_.size(), [&](std::size_t f) {
      flat[f] = CGAL::collinear(P_[F_[f][0]], P_[F_[f][1]], P_[F_[f][2]]);
    });
    for (std::size_t f = 0; f < F_.size(); ++f) {
      if (!flat[f]) continue;
      if (approx_) rep_.rounded_degenerate.push_back(f);
      else c.fail(f, "triangle ", f, " (", F_[f][0], ", ", F_[f][1], ", ", F_[f][2], ") has zero area");
    }
  }

  // Edge k of input triangle s on which both vertices a and b lie, or -1.
  // Exactly, only one edge can hold both (a vertex on two is a corner). On
  // an approximate model, within τ of two edges (an output edge rounded to
  // or near a corner of T), the one both vertices name: a corner of T by
  // being its end, a new vertex by its recorded support.
  int common_edge(std::uint32_t s, std::uint32_t a, std::uint32_t b) {
    const Tri& T = in_.triangles[s];
    auto names = [&](int e, std::uint32_t v) {
      const std::uint32_t x = T[e], y = T[(e + 1) % 3];
      return v < in_.points.size() ? v == x || v == y : records_edge(v, x, y);
    };
    int found = -1;
    for (int e = 0; e < 3; ++e)
      if (on(T_[s].edge[e], P_[a]) && on(T_[s].edge[e], P_[b]) && (found < 0 || (names(e, a) && names(e, b)))) found = e;
    return found;
  }

  // --- (2) tiling, per input triangle -------------------------------------
  void tiling() {
    Checker c(rep_, "tiling");
    std::unordered_map<std::uint64_t, std::uint32_t> input_valence;
    for (std::size_t t = 0; t < in_.triangles.size(); ++t)
      if (!in_degenerate_[t])
        for (int k = 0; k < 3; ++k) ++input_valence[ukey(in_.triangles[t][k], in_.triangles[t][(k + 1) % 3])];
    std::vector<std::vector<std::pair<std::uint64_t, std::uint32_t>>> boundary(in_.triangles.size());
    std::vector<std::vector<std::uint64_t>> interior(in_.triangles.size());
    std::vector<std::vector<std::size_t>> flipped(in_.triangles.size());
    parallel_for(threads_, in_.triangles.size(), [&](std::size_t s) {
      if (in_degenerate_[s]) return;
      const Tri& T = in_.triangles[s];
      const InputTri& it = T_[s];
      const auto& faces = by_source_[s];
      if (faces.empty()) {
        c.fail(s, "input triangle ", s, " has no output triangle (a gap)");
        return;
      }
      std::unordered_map<std::uint64_t, int> directed;
      std::unordered_set<std::uint32_t> seen;
      bool outside = false;
      for (std::uint32_t f : faces) {
        const Pt &p = P_[F_[f][0]], &q = P_[F_[f][1]], &r = P_[F_[f][2]];
        for (int k = 0; k < 3; ++k) {
          ++directed[ekey(F_[f][k], F_[f][(k + 1) % 3])];
          const std::uint32_t v = F_[f][k];
          if (v == T[0] || v == T[1] || v == T[2] || !seen.insert(v).second) continue;
          if (!on(it.plane, P_[v], true)) outside = true;
          for (int e = 0; e < 3; ++e)
            if (!above(it.edge[e], P_[v])) outside = true;
        }
        if (CGAL::orientation(q - p, r - p, it.n) != CGAL::POSITIVE) {
          if (thin(p, q, r)) flipped[s].push_back(f);
          else c.fail(f, "triangle ", f, " is flipped with respect to input triangle ", s);
        }
      }
      if (outside) c.fail(s, "a triangle of input triangle ", s, " leaves it (off its plane or outside its edges)");
      // Unmatched edges: on T's edges, each once, one simple cycle (with the
      // pairing and the orientation, the triangles then cover T exactly once).
      std::unordered_map<std::uint32_t, std::uint32_t> next;
      bool branching = false;
      for (const auto& [key, count] : directed) {
        const std::uint32_t a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key);
        if (count > 1) c.fail(s, "edge ", a, "-", b, " is used twice in input triangle ", s, " (overlap)");
        if (directed.count(ekey(b, a))) {
          if (a < b) interior[s].push_back(ukey(a, b));
          continue;
        }
        const int e = common_edge(static_cast<std::uint32_t>(s), a, b);
        if (e < 0) {
          c.fail(s, "edge ", a, "-", b, " inside input triangle ", s, " has no twin (a T-junction or a gap)");
          continue;
        }
        boundary[s].emplace_back(ukey(a, b), input_valence[ukey(T[e], T[(e + 1) % 3])]);
        branching = branching || !next.emplace(a, b).second;
      }
      if (branching || cycle_length(next) != next.size())
        c.fail(s, "the boundary of the triangles of input triangle ", s, " is not one simple cycle (gap or overlap)");
    });
    // Expected valence of an output edge: the valence of the input edge it
    // lies on, plus two per input triangle it lies inside (coincident input
    // triangles, which share their edges' vertices, share such edges).
    for (auto& b : boundary)
      for (const auto& [key, valence] : b) expected_valence_[key] = valence;
    for (auto& in : interior)
      for (std::uint64_t key : in) expected_valence_[key] += 2;
    for (auto& v : flipped) rep_.rounded_flipped.insert(rep_.rounded_flipped.end(), v.begin(), v.end());
    std::sort(rep_.rounded_flipped.begin(), rep_.rounded_flipped.end());
  }

  // --- (4) conforming -----------------------------------------------------
  void conforming() {
    Checker c(rep_, "conforming");
    const std::uint32_t n_in = static_cast<std::uint32_t>(in_.points.size());
    std::vector<std::vector<std::uint32_t>> users(nv_);  // input triangles using each vertex
    for (std::uint32_t f = 0; f < F_.size(); ++f)
      for (int k = 0; k < 3; ++k) users[F_[f][k]].push_back(m_.source[f]);
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> around;  // input triangles of each input edge
    for (std::uint32_t t = 0; t < in_.triangles.size(); ++t)
      if (!in_degenerate_[t])
        for (int k = 0; k < 3; ++k) around[ukey(in_.triangles[t][k], in_.triangles[t][(k + 1) % 3])].push_back(t);
    // The support of each new vertex, found in the first input triangle using it.
    std::vector<std::pair<std::uint64_t, int>> support(nv_, {0, -1});  // (edge key or triangle, 1 edge / 0 face)
    parallel_for(threads_, nv_ - n_in, [&](std::size_t i) {
      const std::uint32_t v = n_in + static_cast<std::uint32_t>(i);
      auto& u = users[v];
      std::sort(u.begin(), u.end());
      u.erase(std::unique(u.begin(), u.end()), u.end());
      if (u.empty()) {
        c.fail(v, "new vertex ", v, " is used by no triangle");
        return;
      }
      const std::uint32_t s = u[0];
      const Tri& T = in_.triangles[s];
      int zeros = 0, edge = -1;
      bool near[3];
      for (int e = 0; e < 3; ++e)
        if ((near[e] = on(T_[s].edge[e], P_[v]))) ++zeros, edge = e;
      if (approx_ && zeros >= 1) {
        // Rounded within τ of `zeros` of T's edges (a sliver's corner, or
        // near a corner of T): placed by incidence. An edge fits when its
        // triangles are exactly the vertex's users, the face when only s
        // uses it; between fits the recorded support decides (an edge
        // first); with none, the closest edge (failed below).
        const bool face_fits = u.size() == 1;
        const bool face_recorded = i < m_.new_vertices.size() && m_.new_vertices[i].support.kind == VertexSupport::face;
        int fit = -1, closest = -1;
        FT best = 0;
        for (int e = 0; e < 3; ++e) {
          if (!near[e]) continue;
          const auto& ar = around.at(ukey(T[e], T[(e + 1) % 3]));
          const bool fits = ar.size() == u.size() && std::all_of(u.begin(), u.end(), [&](std::uint32_t w) {
                              return std::find(ar.begin(), ar.end(), w) != ar.end();
                            });
          if (fits && (fit < 0 || records_edge(v, T[e], T[(e + 1) % 3]))) fit = e;
          const FT d2 = CGAL::squared_distance(T_[s].edge[e], P_[v]);
          if (closest < 0 || d2 < best) best = d2, closest = e;
        }
        if (fit >= 0 && !(face_fits && face_recorded)) edge = fit, zeros = 1;
        else if (face_fits) zeros = 0;
        else edge = closest, zeros = 1;
      }
      if (zeros >= 2) {
        c.fail(v, "new vertex ", v, " coincides with a vertex of input triangle ", s);
        return;
      }
      VertexSupport found{VertexSupport::face, s, 0};
      if (zeros == 0) {
        if (u.size() != 1) c.fail(v, "new vertex ", v, " inside input triangle ", s, " is used by other input triangles");
        support[v] = {s, 0};
      } else {
        const std::uint32_t a = T[edge], b = T[(edge + 1) % 3];
        found = {VertexSupport::edge, std::min(a, b), std::max(a, b)};
        const std::uint64_t ek = ukey(a, b);
        support[v] = {ek, 1};
        const auto& ar = around.at(ek);
        for (std::uint32_t w : u)
          if (std::find(ar.begin(), ar.end(), w) == ar.end())
            c.fail(v, "new vertex ", v, " on input edge ", a, "-", b, " is used by input triangle ", w, " which does not have that edge");
        for (std::uint32_t t : ar)
          if (!std::binary_search(u.begin(), u.end(), t))
            c.fail(v, "new vertex ", v, " on input edge ", a, "-", b, " is missing from input triangle ", t, " (a T-junction across the edge)");
      }
      if (i < m_.new_vertices.size()) definition(c, v, m_.new_vertices[i], found);
    });
    // A new vertex exists once per support (exact models: equal points).
    if (!approx_) {
      std::map<std::pair<std::uint64_t, int>, std::vector<std::uint32_t>> by_support;
      for (std::uint32_t v = n_in; v < nv_; ++v)
        if (support[v].second >= 0) by_support[support[v]].push_back(v);
      for (auto& [sup, list] : by_support) {
        std::sort(list.begin(), list.end(), [&](std::uint32_t a, std::uint32_t b) { return CGAL::compare_xyz(P_[a], P_[b]) == CGAL::SMALLER; });
        for (std::size_t i = 1; i < list.size(); ++i)
          if (P_[list[i]] == P_[list[i - 1]]) c.fail(list[i], "new vertices ", list[i - 1], " and ", list[i], " coincide (duplicate)");
      }
    }
    // Output edge valence.
    std::unordered_map<std::uint64_t, std::uint32_t> valence;
    for (const Tri& t : F_)
      for (int k = 0; k < 3; ++k) ++valence[ukey(t[k], t[(k + 1) % 3])];
    for (const auto& [key, count] : valence) {
      auto it = expected_valence_.find(key);
      const std::uint32_t want = it == expected_valence_.end() ? 0u : it->second;
      if (count != want)
        c.fail(key, "output edge ", key >> 32, "-", static_cast<std::uint32_t>(key), " has ", count, " triangle(s), expected ", want);
    }
    // Topology against the input without its zero-area triangles. Coincident
    // input triangles (the same three vertex indices, in either orientation)
    // share the output edges between their edges' vertices, which glues their
    // refinements: they and their pieces are left out of this comparison (the
    // rest refines the rest), their own tiling and valences are checked above.
    const std::vector<char> coincident = coincident_triangles();
    std::vector<Tri> kept, out;
    for (std::size_t t = 0; t < in_.triangles.size(); ++t)
      if (!in_degenerate_[t] && !coincident[t]) kept.push_back(in_.triangles[t]);
    for (std::size_t f = 0; f < F_.size(); ++f)
      if (!coincident[m_.source[f]]) out.push_back(F_[f]);
    std::vector<Vec3> approx(nv_);
    for (std::size_t i = 0; i < nv_; ++i) approx[i] = {CGAL::to_double(P_[i].x()), CGAL::to_double(P_[i].y()), CGAL::to_double(P_[i].z())};
    const Topology a = topology(in_.points, kept), b = topology(approx, out);
    if (a.euler != b.euler) c.fail(0, "Euler characteristic changed: ", a.euler, " -> ", b.euler);
    if (a.boundary_loops != b.boundary_loops) c.fail(0, "boundary loops changed: ", a.boundary_loops, " -> ", b.boundary_loops);
    if (a.components != b.components) c.fail(0, "components changed: ", a.components, " -> ", b.components);
    if (a.manifold() != b.manifold()) c.fail(0, "manifoldness changed");
    if (a.oriented() != b.oriented()) c.fail(0, "orientation consistency changed");
  }

  // Input triangles of positive area that share their three vertex indices
  // with another one.
  std::vector<char> coincident_triangles() const {
    std::map<std::array<std::uint32_t, 3>, std::vector<std::uint32_t>> by_corners;
    for (std::uint32_t t = 0; t < in_.triangles.size(); ++t) {
      if (in_degenerate_[t]) continue;
      std::array<std::uint32_t, 3> k = in_.triangles[t];
      std::sort(k.begin(), k.end());
      by_corners[k].push_back(t);
    }
    std::vector<char> out(in_.triangles.size(), 0);
    for (const auto& [k, list] : by_corners)
      if (list.size() > 1)
        for (std::uint32_t t : list) out[t] = 1;
    return out;
  }

  // Whether new vertex v records edge support (a, b), in either order.
  bool records_edge(std::uint32_t v, std::uint32_t a, std::uint32_t b) const {
    const std::size_t i = v - in_.points.size();
    return i < m_.new_vertices.size() &&
           m_.new_vertices[i].support == VertexSupport{VertexSupport::edge, std::min(a, b), std::max(a, b)};
  }

  // The recorded support and definition of new vertex v (model.h NewVertex).
  // Files that do not record them (a version-1 .ttx: support `unknown`; a
  // PLY: supports but no definition vectors) are checked on what they hold.
  void definition(Checker& c, std::uint32_t v, const NewVertex& nv, const VertexSupport& found) {
    if (nv.support.kind == VertexSupport::unknown) return;
    if (!(nv.support == found)) {
      c.fail(v, "new vertex ", v, " records support ", nv.support.kind == VertexSupport::edge ? "edge " : "triangle ",
             nv.support.a, nv.support.kind == VertexSupport::edge ? "-" + std::to_string(nv.support.b) : std::string(),
             " but lies ", found.kind == VertexSupport::edge ? "on input edge " : "inside input triangle ", found.a,
             found.kind == VertexSupport::edge ? "-" + std::to_string(found.b) : std::string());
      return;
    }
    if (approx_ && nv.dir == IVec3{0, 0, 0}) return;
    const Vc d = to_vector(nv.dir);
    if (d == CGAL::NULL_VECTOR) {
      c.fail(v, "new vertex ", v, " has a zero definition vector");
      return;
    }
    const Pt& p = P_[v];
    bool ok;
    if (nv.support.kind == VertexSupport::edge) {
      ok = on(Pl(O_, d), p, true);
    } else if (T_[nv.support.a].plane.has_on(O_)) {
      ok = p == O_;
    } else {
      ok = CGAL::collinear(O_, O_ + d, p);
      if (!ok && approx_) {
        const FT d2 = CGAL::squared_distance(K::Line_3(O_, d), p);
        note_deviation(d2);
        ok = d2 <= tol2_;
      }
    }
    if (!ok) c.fail(v, "new vertex ", v, " does not lie on its definition (the tree ", nv.support.kind == VertexSupport::edge ? "plane" : "line",
                    " through O with vector ", nv.dir[0], ",", nv.dir[1], ",", nv.dir[2], ")");
  }

  // --- (5) minimal, (6) tie-break and the case codes, per piece ------------
  void pieces() {
    Checker minimal(rep_, "minimal");
    Checker tie(rep_, "tie_break");
    Checker cases(rep_, "cases");
    const std::uint32_t n_in = static_cast<std::uint32_t>(in_.points.size());
    std::vector<std::atomic<char>> corner(nv_);
    for (auto& x : corner) x = 0;
    parallel_for(threads_, groups_.size(), [&](std::size_t gi) {
      const Group& g = groups_[gi];
      const std::string name = "piece (input triangle " + std::to_string(g.source) + ", leaf " + key_to_string(g.leaf) + ")";
      std::unordered_map<std::uint64_t, int> directed;
      std::unordered_set<std::uint32_t> verts;
      for (std::uint32_t f : g.faces)
        for (int k = 0; k < 3; ++k) {
          ++directed[ekey(F_[f][k], F_[f][(k + 1) % 3])];
          verts.insert(F_[f][k]);
        }
      std::unordered_map<std::uint32_t, std::uint32_t> next;
      bool branching = false;
      for (const auto& [key, count] : directed) {
        const std::uint32_t a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key);
        if (directed.count(ekey(b, a))) continue;
        branching = branching || !next.emplace(a, b).second;
      }
      // One boundary cycle through every vertex of the piece.
      const std::size_t len = branching ? 0 : cycle_length(next);
      const bool cycle = len > 0 && len == next.size();
      if (!cycle || len != verts.size()) minimal.fail(gi, name, " is not one polygon with all its vertices on its boundary");
      else if (g.faces.size() != len - 2)
        minimal.fail(gi, name, " has ", len, " vertices but ", g.faces.size(), " triangles (expected ", len - 2, ")");
      if (cycle && !approx_)
        for (const auto& [a, b] : next) {
          const auto n = next.find(b);
          if (b >= n_in && n != next.end() && !CGAL::collinear(P_[a], P_[b], P_[n->second])) corner[b] = 1;
        }
      // Tie-break and case, from the input triangle and the leaf alone.
      const LeafGeom& L = leaf_.at(g.leaf);
      const InputTri& T = T_[g.source];
      for (int i = 0; i < 3; ++i)
        if (side(L.face[i], T.c[0]) == 0 && side(L.face[i], T.c[1]) == 0 && side(L.face[i], T.c[2]) == 0 &&
            !lex_positive(L.face[i].orthogonal_vector()))
          tie.fail(gi, name, " lies in face plane ", i, " of its leaf, whose inward normal is not lexicographically positive");
      if (m_.kase.empty()) return;
      const int code = m_.kase[g.faces[0]];
      for (std::uint32_t f : g.faces)
        if (m_.kase[f] != code) {
          cases.fail(gi, name, " mixes case codes");
          return;
        }
      const Case want = classify(T.c, O_, L);
      if (code != static_cast<int>(want))
        cases.fail(gi, name, " has case ", is_case_code(code) ? case_name(static_cast<Case>(code)) : "?", " (", code, "), but it is ",
                   case_name(want), " (", static_cast<int>(want), ")");
    });
    if (!approx_)
      for (std::uint32_t v = n_in; v < nv_; ++v)
        if (!corner[v]) minimal.fail(v, "new vertex ", v, " is a corner of no piece (a Steiner point)");
  }

  const Model& m_;
  const Mesh& in_;
  const VerifyOptions& o_;
  const int threads_;
  const bool approx_;
  const std::vector<RVec3>* exact_;
  const std::vector<Tri>& F_;
  VerifyReport rep_;
  std::size_t nv_ = 0;
  std::vector<char> in_degenerate_;
  Pt O_;
  std::vector<Pt> P_;
  std::vector<InputTri> T_;
  std::vector<std::vector<std::uint32_t>> by_source_;
  std::vector<Group> groups_;
  std::unordered_map<NodeKey, LeafGeom> leaf_;
  std::unordered_map<std::uint64_t, std::uint32_t> expected_valence_;
  FT tol2_ = 0;
  std::mutex dev_mutex_;
};

}  // namespace

VerifyReport verify(const Model& model, const Mesh& input, const VerifyOptions& options) {
  if (model.deformed) throw UsageError("verify: deformed models are not supported yet");
  if (model.approximate) {
    if (model.points.size() < model.input_points)
      throw UsageError("verify: an approximate model needs its double coordinates");
    return Verifier(model, input, options, nullptr).run();
  }
  if (!model.exact_points.empty()) return Verifier(model, input, options, &model.exact_points).run();
  Model copy = model;
  build_exact_points(copy, input, options.threads);
  return Verifier(copy, input, options, &copy.exact_points).run();
}

namespace {

// Walks the tree with Epeck cones built from each node's rays.
class Oracle {
 public:
  explicit Oracle(const Tree& tree) : tree_(tree), O_(to_point(tree.apex())) {}

  void locate(NodeKey k, const Cone& c, const Pt& p, std::vector<std::pair<NodeKey, ConeLocation>>& out) const {
    const LeafGeom& g = geom(k, c);
    std::array<int, 3> s;
    for (int i = 0; i < 3; ++i)
      if ((s[i] = side(g.face[i], p)) < 0) return;
    if (tree_.is_leaf(k)) {
      out.emplace_back(k, location_from_signs(s));
      return;
    }
    for (int i = 0; i < 4; ++i) locate(child_key(k, i), child_cone(c, i), p, out);
  }

  void pairs(NodeKey k, const Cone& c, const std::vector<Pt>& poly, const std::array<Pt, 3>& t, std::vector<OraclePair>& out) const {
    const LeafGeom& g = geom(k, c);
    std::vector<Pt> cur = poly;
    for (int i = 0; i < 3 && cur.size() >= 3; ++i) cur = clip(cur, g.face[i]);
    if (!positive_area(cur)) return;
    if (!tree_.is_leaf(k)) {
      for (int i = 0; i < 4; ++i) pairs(child_key(k, i), child_cone(c, i), cur, t, out);
      return;
    }
    for (int i = 0; i < 3; ++i)
      if (side(g.face[i], t[0]) == 0 && side(g.face[i], t[1]) == 0 && side(g.face[i], t[2]) == 0 &&
          !lex_positive(g.face[i].orthogonal_vector()))
        return;  // rejected_coplanar: the other side keeps it
    out.push_back({k, classify(t, O_, g)});
  }

  const Pt& apex() const { return O_; }

 private:
  const LeafGeom& geom(NodeKey k, const Cone& c) const {
    auto it = cache_.find(k);
    if (it == cache_.end()) it = cache_.emplace(k, leaf_geom(O_, c)).first;
    return it->second;
  }
  mutable std::unordered_map<NodeKey, LeafGeom> cache_;
  // poly ∩ {h >= 0}; fewer than 3 points when only a touch is left.
  static std::vector<Pt> clip(const std::vector<Pt>& poly, const Pl& h) {
    std::vector<int> s(poly.size());
    bool neg = false;
    for (std::size_t i = 0; i < poly.size(); ++i) neg = (s[i] = side(h, poly[i])) < 0 || neg;
    if (!neg) return poly;
    std::vector<Pt> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const std::size_t j = (i + 1) % poly.size();
      if (s[i] >= 0) out.push_back(poly[i]);
      if (s[i] * s[j] < 0) {
        const auto x = CGAL::intersection(K::Segment_3(poly[i], poly[j]), h);
        if (const Pt* p = x ? boost::get<Pt>(&*x) : nullptr) out.push_back(*p);
      }
    }
    return out;
  }
  static bool positive_area(const std::vector<Pt>& poly) {
    for (std::size_t i = 1; i + 1 < poly.size(); ++i)
      if (!CGAL::collinear(poly[0], poly[i], poly[i + 1])) return true;
    return false;
  }

  const Tree& tree_;
  Pt O_;
};

}  // namespace

std::vector<std::vector<std::pair<NodeKey, ConeLocation>>> oracle_locations(const Tree& tree, const std::vector<Vec3>& points) {
  const Oracle o(tree);
  const auto& roots = root_cones(tree.roots());
  std::vector<std::vector<std::pair<NodeKey, ConeLocation>>> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t r = 0; r < roots.size(); ++r) o.locate(root_key(static_cast<int>(r)), roots[r], to_point(points[i]), out[i]);
  return out;
}

std::vector<std::vector<OraclePair>> oracle_pairs(const Tree& tree, const Mesh& input) {
  const Oracle o(tree);
  const auto& roots = root_cones(tree.roots());
  std::vector<std::vector<OraclePair>> out(input.triangles.size());
  for (std::size_t t = 0; t < input.triangles.size(); ++t) {
    const Tri& T = input.triangles[t];
    const std::array<Pt, 3> c = {to_point(input.points[T[0]]), to_point(input.points[T[1]]), to_point(input.points[T[2]])};
    if (CGAL::collinear(c[0], c[1], c[2])) continue;
    const std::vector<Pt> poly(c.begin(), c.end());
    for (std::size_t r = 0; r < roots.size(); ++r) o.pairs(root_key(static_cast<int>(r)), roots[r], poly, c, out[t]);
  }
  return out;
}

Case recompute_case(const Mesh& input, std::uint32_t triangle, const Tree& tree, NodeKey leaf) {
  const Pt O = to_point(tree.apex());
  const Tri& T = input.triangles.at(triangle);
  return classify({to_point(input.points[T[0]]), to_point(input.points[T[1]]), to_point(input.points[T[2]])}, O,
                  leaf_geom(O, tree.cone(leaf)));
}

}  // namespace tetratree
