// Kernel benchmarks (Google Benchmark): point location and remeshing for the
// three arithmetic paths of DESIGN §4.
//
// BM_Locate{Fast,Filtered,Exact}/<depth>/<on_face>
//   Descends one point at a time through a uniform tree (cube roots, apex O at
//   the origin) to its leaf with the library's cone coordinates
//   (cone_coords.h: cone_coords at the root, then split_values / child_coords
//   per level, no determinant below the root) in double, in
//   CGAL::Interval_nt<false> (under Protect_FPU_rounding; the whole descent is
//   redone in CGAL::Gmpq when a sign is uncertain) and in CGAL::Gmpq. Ties go
//   to the first cone that holds the point (roots in order, then child 0, 1,
//   2, centre). Points: 4096 uniform in [-1, 1]^3 (on_face = 0), or on a face
//   of a random leaf of the benchmarked depth up to the rounding of their
//   coordinates (on_face = 1: within an ulp of a face, the case the filter
//   exists for). Counters: points/s,
//   fallback_rate (share of points redone in Gmpq) and, for fast,
//   leaf_differs (share of points whose double leaf is not the Gmpq one).
//
// BM_Remesh{Fast,Filtered,Exact}
//   tetratree::remesh of data/meshes/sphere966.off at uniform depth 4 with
//   options.coordinates = false (counts and statistics only). Counters: input
//   triangles/s, output triangles, sign evaluations, exact fallbacks and
//   filter-failure rate (RemeshStats). Set TETRATREE_BENCH_MESH to use another
//   mesh.
//
// BM_Remesh{FastPly,FilteredPly,FilteredExactCoordinates}
//   The same with output coordinates: doubles only (what `-o OUT.ply` asks
//   for; filtered rounds them from the definitions by expansions), or with
//   exact rational coordinates too (`--exact-out`, verify).
//
// BM_RemeshAdaptive/<max_triangles>/<max_depth>, BM_RemeshUniform/<depth>
//   Issue 14's adaptive claim: tetratree::remesh (filtered, doubles out, as
//   `remesh -o OUT.ply`) of camel.off (../shared/meshes, else the bench mesh)
//   with an adaptive tree (tree built inside the run) or a uniform one.
//   One thread. Counter s_per_out_tri: CPU time per output triangle, to
//   compare between the two (target: adaptive within 1.5x of uniform).
//
// BM_RoundEdgePoint{Expansion,Rational}
//   Correctly rounded doubles of edge ∩ plane points of the bench mesh: by
//   exact expansions (round_quotient, the filtered path's output rounding)
//   or by building the exact rational and rounding it with MPFR (before).
//
// BM_Sign{SemiStatic,Interval}
//   Sign of g·p for the bench mesh's vertices and six small integer forms:
//   the filtered path's semi-static bound on plain doubles (Ball::sign) or
//   an interval dot product (CGAL::Interval_nt, as before).
#include <CGAL/FPU.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Interval_nt.h>
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "tetratree/tree/cone.h"
#include "tetratree/tree/cone_coords.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/tree/node_key.h"
#include "tetratree/remesh/remesh.h"
#include "tetratree/numbers/exact.h"
#include "../src/remesh/path_filtered.h"

namespace {

using tetratree::Cone;
using tetratree::NodeKey;
using tetratree::Vec3;
using I = CGAL::Interval_nt<false>;
using Q = CGAL::Gmpq;

// Sign with "unknown" for intervals that contain zero but are not zero.
enum class S { neg, zero, pos, unknown };
S sgn(double x) { return x > 0 ? S::pos : (x < 0 ? S::neg : S::zero); }
S sgn(const Q& x) { const int s = CGAL::sign(x); return s > 0 ? S::pos : (s < 0 ? S::neg : S::zero); }
S sgn(const I& x) {
  const auto s = CGAL::sign(x);
  if (!CGAL::is_certain(s)) return S::unknown;
  const int v = CGAL::get_certain(s);
  return v > 0 ? S::pos : (v < 0 ? S::neg : S::zero);
}
bool nonneg(S s) { return s == S::pos || s == S::zero; }

// Leaf of the closed tree holding q (first by the tie order above), or 0 when
// a sign was uncertain (intervals only).
template <class NT>
NodeKey locate(const Vec3& p, int depth) {
  const std::array<NT, 3> q{NT(p[0]), NT(p[1]), NT(p[2])};
  const auto& roots = tetratree::root_cones(tetratree::RootKind::cube);
  for (std::size_t r = 0; r < roots.size(); ++r) {
    tetratree::Coords<NT> c = tetratree::cone_coords(roots[r], q);
    bool in = true;
    for (int i = 0; i < 3 && in; ++i) {
      const S s = sgn(c[i]);
      if (s == S::unknown) return 0;
      in = nonneg(s);
    }
    if (!in) continue;
    NodeKey key = tetratree::root_key(static_cast<int>(r));
    for (int d = 1; d < depth; ++d) {
      const auto sv = tetratree::split_values(c);
      int child = 3;
      for (int i = 0; i < 3 && child == 3; ++i) {
        const S s = sgn(sv[i]);
        if (s == S::unknown) return 0;
        if (nonneg(s)) child = i;
      }
      c = tetratree::child_coords(c, child);
      key = tetratree::child_key(key, child);
    }
    return key;
  }
  return 0;  // not reached for finite points (the roots cover space)
}

const Cone& cone_of(NodeKey key, std::vector<std::pair<NodeKey, Cone>>& cache) {
  for (auto& kc : cache)
    if (kc.first == key) return kc.second;
  Cone c = tetratree::root_cones(tetratree::RootKind::cube)[static_cast<std::size_t>(tetratree::key_root(key))];
  for (int i : tetratree::key_path(key)) c = tetratree::child_cone(c, i);
  cache.push_back({key, c});
  return cache.back().second;
}

std::vector<Vec3> make_points(int depth, bool on_face) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> root(0, 23), child(0, 3), face(0, 2);
  std::vector<Vec3> pts;
  std::vector<std::pair<NodeKey, Cone>> cache;
  for (int i = 0; i < 4096; ++i) {
    if (!on_face) {
      pts.push_back({u(rng), u(rng), u(rng)});
      continue;
    }
    // On face f of a random leaf, up to rounding: s·ray[f+1] + t·ray[f+2]
    // with full-precision s, t, rounded to double (so within an ulp of the
    // face, sometimes exactly on it).
    NodeKey k = tetratree::root_key(root(rng));
    for (int d = 1; d < depth; ++d) k = tetratree::child_key(k, child(rng));
    const Cone c = cone_of(k, cache);
    const int f = face(rng);
    const double s = 0.5 * (u(rng) + 1.0), t = 0.5 * (u(rng) + 1.0);
    const Vec3 &a = c.ray[(f + 1) % 3], &b = c.ray[(f + 2) % 3];
    pts.push_back({s * a[0] + t * b[0], s * a[1] + t * b[1], s * a[2] + t * b[2]});
  }
  return pts;
}

void BM_LocateFast(benchmark::State& state) {
  const int depth = static_cast<int>(state.range(0));
  const auto pts = make_points(depth, state.range(1) != 0);
  std::size_t wrong = 0;
  for (const auto& p : pts) wrong += locate<double>(p, depth) != locate<Q>(p, depth);
  for (auto _ : state)
    for (const auto& p : pts) benchmark::DoNotOptimize(locate<double>(p, depth));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * pts.size()));
  state.counters["leaf_differs"] = benchmark::Counter(static_cast<double>(wrong) / static_cast<double>(pts.size()));
}

void BM_LocateFiltered(benchmark::State& state) {
  const int depth = static_cast<int>(state.range(0));
  const auto pts = make_points(depth, state.range(1) != 0);
  std::size_t fallbacks = 0, located = 0;
  for (auto _ : state) {
    CGAL::Protect_FPU_rounding<true> guard;
    for (const auto& p : pts) {
      NodeKey k = locate<I>(p, depth);
      if (k == 0) {
        ++fallbacks;
        k = locate<Q>(p, depth);
      }
      benchmark::DoNotOptimize(k);
      ++located;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(located));
  state.counters["fallback_rate"] = benchmark::Counter(static_cast<double>(fallbacks) / static_cast<double>(located));
}

void BM_LocateExact(benchmark::State& state) {
  const int depth = static_cast<int>(state.range(0));
  const auto pts = make_points(depth, state.range(1) != 0);
  for (auto _ : state)
    for (const auto& p : pts) benchmark::DoNotOptimize(locate<Q>(p, depth));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * pts.size()));
}

void locate_args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"depth", "on_face"});
  for (int on_face : {0, 1})
    for (int d = 4; d <= 8; d += 2) b->Args({d, on_face});
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_LocateFast)->Apply(locate_args);
BENCHMARK(BM_LocateFiltered)->Apply(locate_args);
BENCHMARK(BM_LocateExact)->Apply(locate_args);

const tetratree::Mesh& bench_mesh() {
  static const tetratree::Mesh mesh = [] {
    const char* env = std::getenv("TETRATREE_BENCH_MESH");
    std::string path = env ? env : std::string(__FILE__);
    if (!env) path = path.substr(0, path.find_last_of('/')) + "/../data/meshes/sphere966.off";
    return tetratree::read_mesh(path);
  }();
  return mesh;
}

// The timed loop of the remeshing benchmarks; the last run's statistics.
tetratree::RemeshStats remesh_loop(benchmark::State& state, const tetratree::Mesh& mesh, const tetratree::RemeshOptions& o) {
  tetratree::RemeshStats st;
  for (auto _ : state) {
    const tetratree::Model r = tetratree::remesh(mesh, o);
    st = r.stats;
    benchmark::DoNotOptimize(r.points.data());
    benchmark::DoNotOptimize(st.final_triangles);
  }
  return st;
}

void remesh_bench(benchmark::State& state, tetratree::Arithmetic arith) {
  const tetratree::Mesh& mesh = bench_mesh();
  tetratree::RemeshOptions o;
  o.tree.depth = static_cast<int>(state.range(0));
  o.arithmetic = arith;
  o.coordinates = false;
  const tetratree::RemeshStats st = remesh_loop(state, mesh, o);
  state.counters["in_tri/s"] = benchmark::Counter(static_cast<double>(st.input_triangles),
                                                  benchmark::Counter::kIsIterationInvariantRate);
  state.counters["out_tri"] = static_cast<double>(st.final_triangles);
  state.counters["sign_evals"] = static_cast<double>(st.sign_evaluations);
  state.counters["exact_fallbacks"] = static_cast<double>(st.exact_fallbacks);
  state.counters["fallback_rate"] =
      st.sign_evaluations ? static_cast<double>(st.exact_fallbacks) / static_cast<double>(st.sign_evaluations) : 0.0;
}

void BM_RemeshFast(benchmark::State& state) { remesh_bench(state, tetratree::Arithmetic::fast); }
void BM_RemeshFiltered(benchmark::State& state) { remesh_bench(state, tetratree::Arithmetic::filtered); }
void BM_RemeshExact(benchmark::State& state) { remesh_bench(state, tetratree::Arithmetic::exact); }

// The same with output coordinates as the CLI's `-o OUT.ply` asks for them
// (doubles only: the filtered path rounds them from the definitions), and
// with exact coordinates too (`--exact-out`, verify: rationals built).
void remesh_coordinates_bench(benchmark::State& state, tetratree::Arithmetic arith, bool exact) {
  const tetratree::Mesh& mesh = bench_mesh();
  tetratree::RemeshOptions o;
  o.tree.depth = static_cast<int>(state.range(0));
  o.arithmetic = arith;
  o.coordinates = true;
  o.exact_coordinates = exact;
  const tetratree::RemeshStats st = remesh_loop(state, mesh, o);
  state.counters["out_tri"] = static_cast<double>(st.final_triangles);
  state.counters["coordinates_ms"] = st.seconds_coordinates * 1e3;
  state.counters["coordinate_fallbacks"] = static_cast<double>(st.coordinate_fallbacks);
}
void BM_RemeshFastPly(benchmark::State& state) { remesh_coordinates_bench(state, tetratree::Arithmetic::fast, false); }
void BM_RemeshFilteredPly(benchmark::State& state) {
  remesh_coordinates_bench(state, tetratree::Arithmetic::filtered, false);
}
void BM_RemeshFilteredExactCoordinates(benchmark::State& state) {
  remesh_coordinates_bench(state, tetratree::Arithmetic::filtered, true);
}

// The camel mesh of issue 14's adaptive figures, or the bench mesh.
const tetratree::Mesh& camel_mesh() {
  static const tetratree::Mesh mesh = [] {
    const std::string here = std::string(__FILE__).substr(0, std::string(__FILE__).find_last_of('/'));
    const std::string camel = here + "/../../shared/meshes/camel.off";
    return std::ifstream(camel).good() ? tetratree::read_mesh(camel) : bench_mesh();
  }();
  return mesh;
}

void adaptive_bench(benchmark::State& state, bool adaptive) {
  const tetratree::Mesh& mesh = camel_mesh();
  tetratree::RemeshOptions o;
  o.tree.adaptive = adaptive;
  if (adaptive) {
    o.tree.max_triangles = static_cast<std::size_t>(state.range(0));
    o.tree.max_depth = static_cast<int>(state.range(1));
  } else {
    o.tree.depth = static_cast<int>(state.range(0));
  }
  o.coordinates = true;
  o.exact_coordinates = false;
  o.threads = 1;  // CPU time of this thread is the whole cost (a loaded machine's wall time is not)
  const tetratree::RemeshStats st = remesh_loop(state, mesh, o);
  state.counters["out_tri"] = static_cast<double>(st.final_triangles);
  state.counters["leaves"] = static_cast<double>(st.leaves);
  state.counters["s_per_out_tri"] = benchmark::Counter(static_cast<double>(st.final_triangles),
                                                       benchmark::Counter::kIsIterationInvariantRate |
                                                           benchmark::Counter::kInvert);
  state.counters["tree_ms"] = st.seconds_tree * 1e3;
  state.counters["t_junctions_ms"] = st.seconds_t_junctions * 1e3;
}
void BM_RemeshAdaptive(benchmark::State& state) { adaptive_bench(state, true); }
void BM_RemeshUniform(benchmark::State& state) { adaptive_bench(state, false); }
BENCHMARK(BM_RemeshAdaptive)->ArgNames({"max_triangles", "max_depth"})->Args({32, 8})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RemeshUniform)->ArgName("depth")->Arg(4)->Unit(benchmark::kMillisecond);

// Output rounding of one new vertex: an edge ∩ plane point of the bench
// mesh, x = ((pu·fv − pv·fu)/(fv − fu)) with f a tree-like integer form,
// rounded to the nearest doubles by exact expansions (FilteredPath's
// round_point, through round_quotient) or by building the rational and
// rounding it (MPFR), as before.
struct EdgePoint {
  tetratree::Vec3 u, v;
  tetratree::IVec3 f;
};
std::vector<EdgePoint> edge_points() {
  const tetratree::Mesh& mesh = bench_mesh();
  std::vector<EdgePoint> out;
  const tetratree::IVec3 forms[4] = {{1, -1, 0}, {0, 1, -1}, {2, -1, -1}, {1, 1, -3}};
  for (std::size_t t = 0; t < mesh.triangles.size() && out.size() < 4096; ++t) {
    const auto& T = mesh.triangles[t];
    const tetratree::Vec3 &a = mesh.points[T[0]], &b = mesh.points[T[1]];
    for (const auto& f : forms) {
      const double fa = f[0] * a[0] + f[1] * a[1] + f[2] * a[2], fb = f[0] * b[0] + f[1] * b[1] + f[2] * b[2];
      if ((fa > 0 && fb < 0) || (fa < 0 && fb > 0)) out.push_back({a, b, f});
    }
  }
  return out;
}
tetratree::detail::Expansion form_of(const tetratree::IVec3& f, const tetratree::Vec3& p) {
  using namespace tetratree::detail;
  Expansion r;
  for (int i = 0; i < 3; ++i) add(r, scale(Expansion(p[i]), static_cast<double>(f[i])));
  return r;
}
void BM_RoundEdgePointExpansion(benchmark::State& state) {
  using namespace tetratree::detail;
  const auto pts = edge_points();
  std::size_t undecided = 0, done = 0;
  for (auto _ : state) {
    for (const auto& e : pts) {
      const Expansion fu = form_of(e.f, e.u), fv = form_of(e.f, e.v), den = difference(fv, fu);
      for (int i = 0; i < 3; ++i) {
        double x;
        if (!round_quotient(difference(scale(fv, e.u[i]), scale(fu, e.v[i])), den, x)) ++undecided;
        benchmark::DoNotOptimize(x);
      }
    }
    done += pts.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(done));
  state.counters["undecided"] = benchmark::Counter(static_cast<double>(undecided) / (3.0 * static_cast<double>(done)));
}
void BM_RoundEdgePointRational(benchmark::State& state) {
  const auto pts = edge_points();
  std::size_t done = 0;
  for (auto _ : state) {
    for (const auto& e : pts) {
      const tetratree::RVec3 qu = tetratree::to_rational(e.u), qv = tetratree::to_rational(e.v);
      Q fu(0), fv(0);
      for (int i = 0; i < 3; ++i) {
        fu += Q(static_cast<double>(e.f[i])) * qu[i];
        fv += Q(static_cast<double>(e.f[i])) * qv[i];
      }
      const Q den = fv - fu;
      for (int i = 0; i < 3; ++i) benchmark::DoNotOptimize(tetratree::rational_to_double((qu[i] * fv - qv[i] * fu) / den));
    }
    done += pts.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(done));
}
BENCHMARK(BM_RoundEdgePointExpansion)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RoundEdgePointRational)->Unit(benchmark::kMicrosecond);

// Sign of g·(P − O) for input vertices and small integer forms: the
// semi-static filter on plain doubles (FilteredPath's Ball::sign) against an
// interval dot product (CGAL::Interval_nt under Protect_FPU_rounding, as
// before). undecided: share the filter leaves to the exact stage.
struct SignCase {
  tetratree::detail::Ball ball;
  std::array<I, 3> box;
};
std::vector<SignCase> sign_cases() {
  CGAL::Protect_FPU_rounding<true> guard;
  std::vector<SignCase> out;
  for (const Vec3& p : bench_mesh().points) {
    std::array<I, 3> box{I(p[0]), I(p[1]), I(p[2])};
    out.push_back({tetratree::detail::Ball::from(box), box});
  }
  return out;
}
const tetratree::IVec3 kForms[6] = {{1, -1, 0}, {0, 1, -1}, {1, 0, -1}, {2, -1, -1}, {1, 1, -3}, {3, -1, -1}};
void BM_SignSemiStatic(benchmark::State& state) {
  const auto cs = sign_cases();
  CGAL::Protect_FPU_rounding<true> guard;
  std::size_t undecided = 0, done = 0;
  for (auto _ : state) {
    for (const auto& c : cs)
      for (const auto& g : kForms) {
        const int s = c.ball.sign(g);
        undecided += s == 0;
        benchmark::DoNotOptimize(s);
      }
    done += cs.size() * 6;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(done));
  state.counters["undecided"] = benchmark::Counter(static_cast<double>(undecided) / static_cast<double>(done));
}
void BM_SignInterval(benchmark::State& state) {
  const auto cs = sign_cases();
  CGAL::Protect_FPU_rounding<true> guard;
  std::size_t undecided = 0, done = 0;
  for (auto _ : state) {
    for (const auto& c : cs)
      for (const auto& g : kForms) {
        const I v = c.box[0] * I(static_cast<double>(g[0])) + c.box[1] * I(static_cast<double>(g[1])) +
                    c.box[2] * I(static_cast<double>(g[2]));
        const auto s = CGAL::sign(v);
        undecided += !CGAL::is_certain(s);
        benchmark::DoNotOptimize(s);
      }
    done += cs.size() * 6;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(done));
  state.counters["undecided"] = benchmark::Counter(static_cast<double>(undecided) / static_cast<double>(done));
}
BENCHMARK(BM_SignSemiStatic)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SignInterval)->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_RemeshFast)->ArgName("depth")->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RemeshFiltered)->ArgName("depth")->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RemeshExact)->ArgName("depth")->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RemeshFastPly)->ArgName("depth")->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RemeshFilteredPly)->ArgName("depth")->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RemeshFilteredExactCoordinates)->ArgName("depth")->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace
