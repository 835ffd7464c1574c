// Tests of the query component: exact point in solid (agreement with an Epeck
// brute force on shared and limit-case meshes, and one named test per
// degenerate case), ray hits against the brute force, layers on a hand-built
// U shape, holes on mesh_with_border.off, and the properties of the curve.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <filesystem>
#include <map>
#include <random>
#include <unordered_map>

#include "brute_force.h"
#include "test_support.h"
#include "tetratree/deform/deform.h"
#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/mesh/topology.h"
#include "tetratree/query/curve.h"
#include "tetratree/query/holes.h"
#include "tetratree/query/layers.h"
#include "tetratree/query/rays.h"
#include "tetratree/query/solid.h"
#include "tetratree/study/limit_cases.h"

namespace tetratree {
namespace {

using test::BruteForce;

Model model_of(const Mesh& m, int depth, TreeOptions t = TreeOptions()) { return test::run(m, Arithmetic::filtered, depth, t); }

// A closed axis-aligned box [lo, hi]^3 as 12 triangles, outward.
Mesh box_mesh(const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i) p.push_back({i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]});
  const std::vector<Tri> t{{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                           {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return test::make_mesh(p, t);
}

// Query points: random in the (slightly grown) box, the model's vertices and
// edge midpoints (rounded), points on the rays and faces of every leaf, the apex.
// The bounding box of a model's double points.
std::array<Vec3, 2> bounding_box(const Model& m) {
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const Vec3& p : m.points)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  return {lo, hi};
}

std::vector<Vec3> query_points(const Model& m, std::size_t random, std::size_t per_kind, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::array<Vec3, 2> box = bounding_box(m);
  const Vec3 &lo = box[0], &hi = box[1];
  std::vector<Vec3> out;
  std::uniform_real_distribution<double> u(-0.1, 1.1);
  for (std::size_t i = 0; i < random; ++i) out.push_back({lo[0] + u(rng) * (hi[0] - lo[0]), lo[1] + u(rng) * (hi[1] - lo[1]), lo[2] + u(rng) * (hi[2] - lo[2])});
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
  for (std::size_t i = 0; i < per_kind; ++i) {
    out.push_back(m.points[pick(m.points.size())]);
    const Tri& t = m.triangles[pick(m.triangles.size())];
    const Vec3 &a = m.points[t[0]], &b = m.points[t[1]];
    out.push_back({0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])});
  }
  const auto leaves = m.tree.leaves();
  const Vec3& o = m.tree.apex();
  const double scale = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  for (std::size_t i = 0; i < per_kind; ++i) {
    const Cone c = m.tree.cone(leaves[pick(leaves.size())]);
    const double s = std::ldexp(scale, -static_cast<int>(1 + pick(4))) * static_cast<double>(1 + pick(7));
    const Vec3& r = c.ray[pick(3)];
    out.push_back({o[0] + s * r[0], o[1] + s * r[1], o[2] + s * r[2]});
    const Vec3 &x = c.ray[0], &y = c.ray[1];
    out.push_back({o[0] + s * (x[0] + y[0]), o[1] + s * (x[1] + y[1]), o[2] + s * (x[2] + y[2])});
  }
  out.push_back(o);
  return out;
}

// Our answers against the brute force on every point; returns the number checked.
std::size_t expect_agreement(const Model& m, const std::vector<Vec3>& pts, const std::string& what) {
  const QueryIndex index(m);
  const SolidQuery solid(index);
  const BruteForce bf(m);
  std::size_t bad = 0;
  for (const Vec3& p : pts) {
    const Side ours = solid.side(p), ref = bf.side(to_rational(p));
    if (ours != ref && bad++ < 5)
      ADD_FAILURE() << what << ": point " << p[0] << "," << p[1] << "," << p[2] << ": " << side_name(ours) << " vs brute force "
                    << side_name(ref);
  }
  EXPECT_EQ(bad, 0u) << what;
  // The batch form (which locates points ahead and prefetches) answers the same.
  for (int threads : {1, 2}) {
    const std::vector<Side> batch = solid.sides(pts, threads);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) differ += batch[i] != solid.side(pts[i]);
    EXPECT_EQ(differ, 0u) << what << ", sides() on " << threads << " threads";
  }
  return pts.size();
}

TEST(QuerySolid, AgreesWithBruteForceOnSphere) {
  const Mesh mesh = read_mesh(test::repo_mesh_dir() + "/sphere966.off");
  for (int depth : {1, 3}) {
    const Model m = model_of(mesh, depth);
    expect_agreement(m, query_points(m, 150, 25, 7), "sphere966 depth " + std::to_string(depth));
  }
}

TEST(QuerySolid, AgreesWithBruteForceOnSharedMeshesSlow) {
  if (test::shared_mesh_dir().empty()) GTEST_SKIP() << "no shared meshes";
  for (const char* name : {"cube-meshed.off", "elephant.off", "knot1.off", "fandisk.off"}) {
    const Mesh mesh = read_mesh(test::shared_mesh_dir() + "/" + name);
    TreeOptions adaptive;
    adaptive.adaptive = true;
    adaptive.max_triangles = 32;
    adaptive.max_depth = 6;
    expect_agreement(model_of(mesh, 3), query_points(model_of(mesh, 3), 60, 15, 3), std::string(name) + " depth 3");
    const Model a = model_of(mesh, 1, adaptive);
    expect_agreement(a, query_points(a, 40, 10, 4), std::string(name) + " adaptive 32");
  }
}

TEST(QuerySolid, AgreesWithBruteForceOnLimitCaseFamilies) {
  LimitCaseOptions lo;
  lo.triangles = 48;
  for (const char* fam : {"closed_tetra_in_face_plane", "closed_octahedron_on_rays"})
    for (RootKind kind : {RootKind::cube, RootKind::octahedron}) {
      lo.roots = kind;
      const LimitCase lc = limit_case(fam, lo);
      const Model m = model_of(lc.mesh, 3, lc.tree);
      expect_agreement(m, query_points(m, 80, 20, 11), std::string(fam) + " " + root_kind_name(kind));
    }
}

// Points exactly on and next to the surface on models whose leaves hold many
// input triangles (depth 2: per-leaf grids, radial bounds, the exact stage on
// the input doubles): input vertices, edge midpoints and centroids, each also
// moved by one ulp along every axis; points on tree rays and faces from O
// out through the surface; plus points near O and far out.
TEST(QuerySolid, OnAndNextToTheSurfaceWithLeafGrids) {
  std::vector<std::string> meshes{test::repo_mesh_dir() + "/sphere966.off"};
  if (!test::shared_mesh_dir().empty()) meshes.push_back(test::shared_mesh_dir() + "/elephant.off");
  for (const std::string& path : meshes) {
    const Mesh mesh = read_mesh(path);
    const Model m = model_of(mesh, 2);
    std::mt19937_64 rng(5);
    std::vector<Vec3> pts;
    auto nudged = [&](const Vec3& p) {
      pts.push_back(p);
      const int k = static_cast<int>(rng() % 3);
      Vec3 a = p, b = p;
      a[k] = std::nextafter(p[k], HUGE_VAL);
      b[k] = std::nextafter(p[k], -HUGE_VAL);
      pts.push_back(a);
      pts.push_back(b);
    };
    for (int i = 0; i < 25; ++i) {
      const Tri& t = mesh.triangles[rng() % mesh.triangles.size()];
      const Vec3 &a = mesh.points[t[0]], &b = mesh.points[t[1]], &c = mesh.points[t[2]];
      nudged(a);
      nudged({0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])});
      nudged({(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3});
    }
    const Vec3& o = m.tree.apex();
    // Along tree rays and faces (P in several leaves: each leaf's cell),
    // through the surface: dyadic steps from O out to beyond the mesh.
    const auto lv = m.tree.leaves();
    const std::array<Vec3, 2> bb = bounding_box(m);
    const double far = std::max({bb[1][0] - bb[0][0], bb[1][1] - bb[0][1], bb[1][2] - bb[0][2]});
    for (int i = 0; i < 10; ++i) {
      const Cone c = m.tree.cone(lv[rng() % lv.size()]);
      const std::size_t i0 = rng() % 3, i1 = (i0 + 1 + rng() % 2) % 3;
      const Vec3 &r = c.ray[i0], &r2 = c.ray[i1];
      const Vec3 d = i % 2 ? r : Vec3{r[0] + r2[0], r[1] + r2[1], r[2] + r2[2]};
      for (int k = 1; k <= 24; ++k) {
        const double s = std::ldexp(far, -5) * k;
        pts.push_back({o[0] + s * d[0], o[1] + s * d[1], o[2] + s * d[2]});
      }
    }
    std::uniform_real_distribution<double> u(-1, 1);
    for (double s : {1e-6, 1e-3, 1e3}) {
      const Vec3 d{u(rng), u(rng), u(rng)};
      pts.push_back({o[0] + s * d[0], o[1] + s * d[1], o[2] + s * d[2]});
    }
    const QueryIndex index(m);
    const SolidQuery solid(index);
    expect_agreement(m, pts, path + " depth 2");
    for (const Vec3& p : pts) (void)solid.side(p);
    const SolidCounters c = solid.counters();
    EXPECT_GT(c.near_filter, 0u) << path;  // the stage near P was reached (points on the surface)
    EXPECT_EQ(solid.side(mesh.points[mesh.triangles[0][0]]), Side::on_surface);
  }
}

// The filter near P and its fallback, on a tetrahedron with integer corners
// (tilted faces) at several scales (2^±210: beyond the filter's range for
// some terms): points exactly on its faces, on its edges and at its corners
// (the filter det_sign cannot decide a zero of a tilted plane: the exact
// stage must), each moved by one ulp along every axis (signs too small for
// the filter relative to O, mostly decided by det_sign). Plus points on, one
// ulp outside and one ulp inside the faces of an axis-aligned box (the
// bounding-box rejection: strictly outside only). All against the brute force.
TEST(QuerySolid, NearSurfaceFiltersAndTheirFallbacks) {
  const std::vector<Vec3> corners{{0, 0, 0}, {7, 1, 2}, {2, 6, 1}, {1, 2, 5}};
  const std::vector<Tri> faces{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::mt19937_64 rng(17);
  for (int e : {0, -3, 210, -210}) {
    std::vector<Vec3> c = corners;
    for (Vec3& v : c)
      for (double& x : v) x = std::ldexp(x, e);
    const Mesh mesh = test::make_mesh(c, faces);
    std::vector<Vec3> pts;
    auto with_neighbours = [&](const Vec3& p) {
      pts.push_back(p);
      for (int k = 0; k < 3; ++k)
        for (double dir : {HUGE_VAL, -HUGE_VAL}) {
          if (p[k] == 0) continue;  // (a subnormal neighbour)
          Vec3 q = p;
          q[k] = std::nextafter(p[k], dir);
          pts.push_back(q);
        }
    };
    for (const Tri& f : faces) {
      const Vec3 &a = c[f[0]], &b = c[f[1]], &d = c[f[2]];
      with_neighbours(a);
      for (int i = 0; i < (std::abs(e) > 100 ? 2 : 6); ++i) {  // on the face: a + s(b − a) + t(d − a), s, t in eighths
        const double s = static_cast<double>(rng() % 8) / 8, t = static_cast<double>(rng() % (8 - static_cast<int>(8 * s))) / 8;
        with_neighbours({a[0] + s * (b[0] - a[0]) + t * (d[0] - a[0]), a[1] + s * (b[1] - a[1]) + t * (d[1] - a[1]),
                         a[2] + s * (b[2] - a[2]) + t * (d[2] - a[2])});
      }
      with_neighbours({0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])});  // exact midpoints
      with_neighbours({(a[0] + b[0] + d[0]) / 3, (a[1] + b[1] + d[1]) / 3, (a[2] + b[2] + d[2]) / 3});
    }
    for (int depth : std::abs(e) > 100 ? std::vector<int>{2} : std::vector<int>{1, 3}) {  // (brute force slow far out)
      const Model m = model_of(mesh, depth);
      const std::string what = "tetrahedron 2^" + std::to_string(e) + " depth " + std::to_string(depth);
      expect_agreement(m, pts, what);
      const QueryIndex index(m);
      const SolidQuery solid(index);
      std::size_t on = 0;
      for (const Vec3& p : pts) on += solid.side(p) == Side::on_surface;
      EXPECT_GT(on, pts.size() / 8) << what;
      const SolidCounters n = solid.counters();
      EXPECT_GT(n.near_filter, 0u) << what;
      EXPECT_GT(n.exact_tests, 0u) << what;  // zeros on tilted planes
    }
  }
  const Model box = model_of(box_mesh({-1, -0.5, -0.25}, {1.5, 0.75, 2}), 2);
  const std::array<Vec3, 2> bb{Vec3{-1, -0.5, -0.25}, Vec3{1.5, 0.75, 2}};
  std::vector<Vec3> pts;
  for (int k = 0; k < 3; ++k)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < 8; ++i) {
        Vec3 p;
        for (int j = 0; j < 3; ++j) p[j] = bb[0][j] + (bb[1][j] - bb[0][j]) * static_cast<double>(rng() % 9) / 8;
        p[k] = bb[side][k];
        pts.push_back(p);
        p[k] = std::nextafter(bb[side][k], side ? HUGE_VAL : -HUGE_VAL);
        pts.push_back(p);
        p[k] = std::nextafter(bb[side][k], side ? -HUGE_VAL : HUGE_VAL);
        pts.push_back(p);
      }
  expect_agreement(box, pts, "box faces and one ulp off");
  const QueryIndex index(box);
  const SolidQuery solid(index);
  EXPECT_EQ(solid.side({1.5, 0.75, 2}), Side::on_surface);
  EXPECT_EQ(solid.side({1.5, 0.75, std::nextafter(2.0, 3.0)}), Side::outside);
  EXPECT_EQ(solid.side({-1, 0, 1}), Side::on_surface);
  EXPECT_EQ(solid.side({std::nextafter(-1.0, 0.0), 0, 1}), Side::inside);
}

// Lines from O through an input vertex and in the plane of input edges: the
// input triangles (not only their pieces) meet the line at their boundary on
// one side of P, so the other side decides.
// A non-finite point is a UsageError from side() and from sides(), whatever
// thread meets it (not a crash).
TEST(QuerySolid, NonFinitePointIsAnError) {
  const Model m = model_of(read_mesh(test::repo_mesh_dir() + "/sphere966.off"), 2);
  const QueryIndex index(m);
  const SolidQuery solid(index);
  std::vector<Vec3> pts(50, Vec3{0.1, 0.2, 0.3});
  pts[37] = {0.1, std::nan(""), 0.3};
  EXPECT_THROW(solid.side(pts[37]), UsageError);
  for (int threads : {1, 2}) EXPECT_THROW(solid.sides(pts, threads), UsageError);
  pts[37] = {HUGE_VAL, 0, 0};
  EXPECT_THROW(solid.sides(pts, 2), UsageError);
}

TEST(QuerySolid, LineAlongAnInputEdge) {
  // An octahedron around O = (0.1, 0.2, 0.3) whose vertex (0.1, 0.2, 1.3) lies
  // straight above O: the line from O up runs through that vertex.
  const Vec3 O{0.1, 0.2, 0.3};
  std::vector<Vec3> p{{1.1, 0.2, 0.3}, {-0.9, 0.2, 0.3}, {0.1, 1.2, 0.3}, {0.1, -0.8, 0.3}, {0.1, 0.2, 1.3}, {0.1, 0.2, -0.7}};
  const std::vector<Tri> t{{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  const Mesh mesh = test::make_mesh(p, t);
  TreeOptions to;
  to.apex_mode = ApexMode::point;
  to.apex_point = O;
  const Model m = model_of(mesh, 2, to);
  std::vector<Vec3> pts;
  for (double z : {0.5, 1.0, 1.3, 1.7, 2.5}) pts.push_back({0.1, 0.2, z});      // above O through vertex 4
  for (double s : {0.25, 0.5, 1.0, 1.5}) pts.push_back({0.1 + s, 0.2, 1.3 - s});  // on the line of edge 0-4
  for (double s : {0.25, 0.5, 1.0, 1.5}) pts.push_back({0.1 + 0.5 * s, 0.2 + 0.5 * s, 0.3});  // between vertices 0 and 2
  expect_agreement(m, pts, "octahedron");
  const QueryIndex index(m);
  const SolidQuery solid(index);
  for (const Vec3& q : pts) (void)solid.side(q);
  // Degenerate beyond P (inside: decided by O→P) and before P (outside: by the ray beyond).
  EXPECT_GT(solid.counters().inward, 0u);
  EXPECT_GT(solid.counters().outward, 0u);
}

// The segment O→P, or the ray beyond P, passes exactly through a vertex of the
// surface (a cube's corners seen from its centre).
TEST(QuerySolid, SegmentThroughSurfaceVertex) {
  const Model m = model_of(box_mesh({-1, -1, -1}, {1, 1, 1}), 2);
  const QueryIndex index(m);
  const SolidQuery solid(index);
  EXPECT_EQ(solid.apex_side(), Side::inside);
  for (double s : {0.5, 0.25}) EXPECT_EQ(solid.side({s, s, s}), Side::inside);  // the ray beyond P hits the corner
  for (double s : {2.0, 1.5}) EXPECT_EQ(solid.side({s, -s, s}), Side::outside);  // the segment O→P hits the corner
  EXPECT_EQ(solid.side({1, 1, 1}), Side::on_surface);
  EXPECT_GT(solid.counters().inward, 0u);
}

// The line O→P meets the surface at a vertex on both sides of P (a shell
// between two cubes, O at their centre, P on a diagonal): neither parity from
// O nor the ray beyond P decides, the general exact ray does.
TEST(QuerySolid, DegenerateOnBothSidesFallsBackToAGeneralRay) {
  const Mesh outer = box_mesh({-2, -2, -2}, {2, 2, 2}), inner = box_mesh({-1, -1, -1}, {1, 1, 1});
  std::vector<Vec3> p = outer.points;
  std::vector<Tri> t = outer.triangles;
  p.insert(p.end(), inner.points.begin(), inner.points.end());
  for (const Tri& x : inner.triangles) t.push_back({x[0] + 8, x[2] + 8, x[1] + 8});  // facing the hole
  TreeOptions to;
  to.apex_mode = ApexMode::point;
  to.apex_point = {0, 0, 0};
  const Model m = model_of(test::make_mesh(p, t), 2, to);
  const QueryIndex index(m);
  const SolidQuery solid(index);
  EXPECT_EQ(solid.apex_side(), Side::outside);
  EXPECT_EQ(solid.side({1.5, 1.5, 1.5}), Side::inside);
  EXPECT_EQ(solid.side({-1.25, 1.25, -1.25}), Side::inside);
  EXPECT_EQ(solid.counters().fallback, 2u);
  EXPECT_EQ(solid.side({0.5, 0.5, 0.5}), Side::outside);  // in the hole: only beyond P degenerate
  EXPECT_EQ(solid.side({3, 3, 3}), Side::outside);        // only O→P degenerate
  EXPECT_EQ(solid.counters().fallback, 2u);
  std::vector<Vec3> diag;
  for (double s : {0.5, 1.0, 1.25, 1.5, 2.0, 3.0})
    for (const Vec3& d : {Vec3{1, 1, 1}, Vec3{-1, 1, 1}, Vec3{1, -1, -1}, Vec3{1, 0, 1}, Vec3{0, -1, 1}}) diag.push_back({s * d[0], s * d[1], s * d[2]});
  expect_agreement(m, diag, "shell between two cubes");
}

TEST(QuerySolid, SegmentThroughSurfaceEdge) {
  const Model m = model_of(box_mesh({-1, -1, -1}, {1, 1, 1}), 3);
  const QueryIndex index(m);
  const SolidQuery solid(index);
  for (double s : {0.5, 0.75}) EXPECT_EQ(solid.side({s, s, 0}), Side::inside);
  for (double s : {1.25, 3.0}) EXPECT_EQ(solid.side({s, 0, -s}), Side::outside);
  EXPECT_EQ(solid.side({1, 0, 1}), Side::on_surface);
  // The diagonal edges of the faces' triangulation too.
  EXPECT_EQ(solid.side({2, 2, 2}), Side::outside);
  EXPECT_EQ(solid.side({1, 0.5, 0.5}), Side::on_surface);
}

// P on a leaf face, on a source that has a piece in only one of P's leaves:
// two tetrahedra, each touching the root face x = y (O = 0) along one edge
// from its own side (x > y for the first, y > x for the second), each leaf
// with a grid. A point of such an edge is on the surface, which only the
// cell of the leaf holding that tetrahedron can tell (whichever leaf is found
// first, one of the two edges is in the other one).
TEST(QuerySolid, SourceOnOneSideOfALeafFace) {
  const Mesh mesh = test::make_mesh({{1, 1, 0.5}, {2, 2, 0.5}, {2, 1, 0.5}, {1.75, 1.25, 1},
                                     {1, 1, -0.5}, {2, 2, -0.5}, {1, 2, -0.5}, {1.25, 1.75, -1}},
                                    {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {4, 6, 5}, {4, 5, 7}, {5, 6, 7}, {6, 4, 7}});
  TreeOptions t;
  t.apex_mode = ApexMode::point;
  for (int depth : {1, 2}) {
    const Model m = model_of(mesh, depth, t);
    const QueryIndex index(m);
    const SolidQuery solid(index);
    std::vector<Vec3> pts;
    for (double z : {0.5, -0.5}) {
      for (double s : {1.0, 1.25, 1.5, 2.0}) {
        EXPECT_EQ(solid.side({s, s, z}), Side::on_surface) << s << "," << s << "," << z << " depth " << depth;
        pts.push_back({s, s, z});
      }
      for (double s : {0.5, 2.5}) EXPECT_EQ(solid.side({s, s, z}), Side::outside) << s << " depth " << depth;
      pts.push_back({3, 3, 2 * z});   // O→P through the touching edge
      pts.push_back({1.5, 1.5, 0.75 * z});
    }
    expect_agreement(m, pts, "tetrahedra touching x = y, depth " + std::to_string(depth));
  }
}

// A triangle's plane holds O: the line O→P lies in it.
TEST(QuerySolid, SegmentInTrianglePlane) {
  // The box [0,2]x[-1,1]x[-1,1] with O = (0,0,0) on its face x = 0.
  const Mesh mesh = box_mesh({0, -1, -1}, {2, 1, 1});
  TreeOptions t;
  t.apex_mode = ApexMode::point;
  t.apex_point = {0, 0.25, 0.5};  // on the face x = 0, not on an edge of it
  const Model m = model_of(mesh, 2, t);
  const QueryIndex index(m);
  const SolidQuery solid(index);
  EXPECT_EQ(solid.apex_side(), Side::on_surface);
  EXPECT_EQ(solid.side({0, 0.5, -0.5}), Side::on_surface);  // in the face's plane, on the face
  EXPECT_EQ(solid.side({0, 3, 0.5}), Side::outside);        // in the plane, beyond the face
  EXPECT_EQ(solid.side({1, 0.25, 0.5}), Side::inside);
  EXPECT_EQ(solid.side({-1, 0.25, 0.5}), Side::outside);
  expect_agreement(m, query_points(m, 100, 25, 5), "box with O on a face");
}

TEST(QuerySolid, ApexAtSurfaceVertex) {
  TreeOptions t;
  t.apex_mode = ApexMode::point;
  t.apex_point = {-1, -1, -1};
  const Model m = model_of(box_mesh({-1, -1, -1}, {1, 1, 1}), 3, t);
  const QueryIndex index(m);
  const SolidQuery solid(index);
  EXPECT_EQ(solid.apex_side(), Side::on_surface);
  EXPECT_EQ(solid.side({0, 0, 0}), Side::inside);
  EXPECT_EQ(solid.side({2, 2, 2}), Side::outside);
  EXPECT_EQ(solid.side({-1, 0, 0}), Side::on_surface);
  expect_agreement(m, query_points(m, 100, 25, 6), "box with O at a corner");
}

TEST(QuerySolid, ApexOnSurfaceTriangle) {
  const Mesh sphere = read_mesh(test::repo_mesh_dir() + "/sphere966.off");
  // O at the centroid of an input triangle (rounded: then on it or not, the brute force decides).
  const Tri& tr = sphere.triangles[17];
  TreeOptions t;
  t.apex_mode = ApexMode::point;
  const Vec3 &a = sphere.points[tr[0]], &b = sphere.points[tr[1]];
  t.apex_point = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
  const Model m = model_of(sphere, 2, t);
  const QueryIndex index(m);
  const SolidQuery solid(index);
  EXPECT_EQ(solid.apex_side(), BruteForce(m).side(to_rational(t.apex_point)));
  expect_agreement(m, query_points(m, 50, 12, 8), "sphere with O on an edge");
}

// The message of SolidQuery's refusal of m ("" when it accepts it).
std::string solid_refusal(const Model& m) {
  const QueryIndex index(m);
  try {
    SolidQuery solid(index);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(QuerySolid, OpenMeshIsAnErrorListingItsLoops) {
  const std::string why = solid_refusal(model_of(read_mesh(test::repo_mesh_dir() + "/mesh_with_border.off"), 2));
  EXPECT_NE(why.find("1 boundary loop: loop 0 ("), std::string::npos) << why;
}

TEST(QueryRays, HitsAgreeWithBruteForce) {
  const Mesh mesh = read_mesh(test::repo_mesh_dir() + "/sphere966.off");
  for (int depth : {1, 3}) {
    const Model m = model_of(mesh, depth);
    const QueryIndex index(m);
    const BruteForce bf(m);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    const Vec3& o = m.tree.apex();
    std::vector<std::pair<Vec3, Vec3>> rays;
    for (int i = 0; i < 40; ++i) rays.push_back({{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}});
    for (int i = 0; i < 10; ++i) rays.push_back({o, {u(rng), u(rng), u(rng)}});                   // from the apex
    for (int i = 0; i < 10; ++i) rays.push_back({m.points[rng() % m.points.size()], {u(rng), u(rng), u(rng)}});  // from a vertex
    for (int i = 0; i < 10; ++i) {  // through an input vertex, and from the apex through one
      const Vec3& v = m.points[rng() % m.input_points];
      const Vec3 from{u(rng), u(rng), u(rng)};
      rays.push_back({from, {v[0] - from[0], v[1] - from[1], v[2] - from[2]}});
      rays.push_back({o, {v[0] - o[0], v[1] - o[1], v[2] - o[2]}});
    }
    const Cone c = m.tree.cone(m.tree.leaves()[5]);
    rays.push_back({o, c.ray[0]});  // along a tree ray
    rays.push_back({o, {c.ray[0][0] + c.ray[1][0], c.ray[0][1] + c.ray[1][1], c.ray[0][2] + c.ray[1][2]}});  // in a face
    for (const auto& [org, dir] : rays) {
      const auto ours = ray_hits(index, org, dir);
      const auto ref = bf.ray_hits(to_rational(org), to_rational(dir));
      ASSERT_EQ(ours.size(), ref.size()) << "ray " << org[0] << "," << org[1] << "," << org[2];
      for (std::size_t i = 0; i < ours.size(); ++i) {
        EXPECT_EQ(ours[i].triangle, ref[i].first);
        EXPECT_EQ(ours[i].t, ref[i].second);
        EXPECT_EQ(ours[i].source, m.source[ours[i].triangle]);
      }
      const auto first = first_hit(index, org, dir);
      EXPECT_EQ(first.has_value(), !ref.empty());
    }
  }
}

TEST(QueryRays, RayFromApexVisitsOneLeaf) {
  const Model m = model_of(read_mesh(test::repo_mesh_dir() + "/sphere966.off"), 3);
  const QueryIndex index(m);
  const Vec3& o = m.tree.apex();
  EXPECT_EQ(ray_leaves(index, o, {0.3, 0.17, 0.05}).size(), 1u);
  EXPECT_EQ(ray_leaves(index, o, {1, 0.1234, -0.4321}).size(), 1u);
  // A ray from elsewhere passes several leaves, each of which it meets.
  const auto many = ray_leaves(index, {o[0] - 2, o[1] - 0.1, o[2] + 0.05}, {1, 0.01, -0.02});
  EXPECT_GT(many.size(), 2u);
  EXPECT_LT(many.size(), m.tree.leaf_count() / 4);
}

// A U-shaped prism: from O inside the left arm, the right arm is behind the
// left arm's wall: rays cross three times, the right arm's triangles are in
// layers 1 and 2.
Mesh u_shape() {
  // Cross-section in (x, y), extruded along z in [0, 1].
  const std::vector<std::array<double, 2>> poly{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  std::vector<Vec3> p;
  for (double z : {0.0, 1.0})
    for (const auto& q : poly) p.push_back({q[0], q[1], z});
  const std::uint32_t n = static_cast<std::uint32_t>(poly.size());
  std::vector<Tri> t;
  for (std::uint32_t i = 0; i < n; ++i) {  // walls, outward (polygon counter-clockwise)
    const std::uint32_t j = (i + 1) % n;
    t.push_back({i, j, j + n});
    t.push_back({i, j + n, i + n});
  }
  // Caps: the U split into convex pieces (fans): bottom z = 0 faces down, top up.
  const std::vector<Tri> caps{{0, 1, 5}, {1, 4, 5}, {1, 2, 4}, {2, 3, 4}, {0, 5, 6}, {0, 6, 7}};
  for (const Tri& c : caps) {
    t.push_back({c[0], c[2], c[1]});
    t.push_back({c[0] + n, c[1] + n, c[2] + n});
  }
  return test::make_mesh(p, t);
}

TEST(QueryLayers, UShapeIsNotStarShaped) {
  const Mesh mesh = u_shape();
  ASSERT_TRUE(topology(mesh.points, mesh.triangles).closed());
  TreeOptions t;
  t.apex_mode = ApexMode::point;
  t.apex_point = {0.5, 2.5, 0.5};  // in the left arm
  const Model m = model_of(mesh, 2, t);
  const QueryIndex index(m);
  EXPECT_EQ(SolidQuery(index).apex_side(), Side::inside);
  const LayerReport rep = layers(index);
  EXPECT_FALSE(rep.star_shaped);
  EXPECT_EQ(rep.max_layers, 3);
  ASSERT_FALSE(rep.concavities.empty());
  // Triangle layers against the ray hits from O through each centroid.
  int max_layer = 0;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const Tri& tr = m.triangles[i];
    Vec3 g;
    for (int k = 0; k < 3; ++k) g[k] = (m.points[tr[0]][k] + m.points[tr[1]][k] + m.points[tr[2]][k]) / 3;
    max_layer = std::max(max_layer, rep.triangle_layer[i]);
    auto all_x = [&](double x) { return m.points[tr[0]][0] == x && m.points[tr[1]][0] == x && m.points[tr[2]][0] == x; };
    if (all_x(0) || all_x(1)) { EXPECT_EQ(rep.triangle_layer[i], 0) << i; }  // the left arm's walls, seen from O
    if (all_x(2)) { EXPECT_EQ(rep.triangle_layer[i], 1) << i; }               // behind x = 1
    if (all_x(3)) { EXPECT_EQ(rep.triangle_layer[i], 2) << i; }               // behind x = 1 and x = 2
  }
  EXPECT_EQ(max_layer, 2);
  EXPECT_EQ(triangle_layers(m), rep.triangle_layer);
}

TEST(QueryLayers, SphereFromItsCentreIsStarShaped) {
  const Model m = model_of(read_mesh(test::repo_mesh_dir() + "/sphere966.off"), 3);
  const QueryIndex index(m);
  const LayerReport rep = layers(index);
  EXPECT_TRUE(rep.star_shaped);
  EXPECT_EQ(rep.max_layers, 1);
  for (int l : rep.triangle_layer) EXPECT_EQ(l, 0);
}

// Three thin triangles at depths 1, 1.5 and 2 in front of O whose shadows
// share a small region, while no triangle's centroid and no vertex mean of a
// pairwise overlap lies in the third shadow: three layers, which pair by pair
// sampling would miss (it saw two).
TEST(QueryLayers, ThreeShadowsSharingOnlyASmallRegion) {
  const std::array<std::array<std::array<double, 2>, 3>, 3> shadow{{{{{0.328, 0.687}, {-0.396, -1.218}, {0.37, -1.35}}},
                                                                    {{{-1.115, 0.572}, {0.755, -0.144}, {0.824, 0.069}}},
                                                                    {{{-1.267, 0.215}, {0.649, -0.413}, {0.745, 0.083}}}}};
  std::vector<Vec3> p;
  std::vector<Tri> t;
  const double depth[3] = {1, 1.5, 2};
  for (std::uint32_t i = 0; i < 3; ++i) {
    for (const auto& xy : shadow[i]) {
      // Shrunk and moved into the root cone x >= |y| of the +z face, then
      // lifted to its depth along the rays from O = (0, 0, 0).
      const double x = 0.6 + 0.2 * xy[0], y = 0.2 * xy[1];
      p.push_back({x * depth[i], y * depth[i], depth[i]});
    }
    t.push_back({3 * i, 3 * i + 1, 3 * i + 2});
  }
  TreeOptions o;
  o.apex_mode = ApexMode::point;
  o.apex_point = {0, 0, 0};
  const Model m = model_of(test::make_mesh(p, t), 1, o);
  const QueryIndex index(m);
  const LayerReport rep = layers(index);
  EXPECT_EQ(rep.max_layers, 3);
  ASSERT_EQ(rep.leaf_layers.size(), 1u);
  EXPECT_EQ(rep.leaf_layers[0].second, 3);
  ASSERT_EQ(rep.concavities.size(), 1u);
  EXPECT_EQ(rep.concavities[0].triangles, 3u);
  // No ray from O crosses more often (the brute force on sampled rays).
  const BruteForce bf(m);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::size_t most = 0;
  for (int i = 0; i < 3000; ++i) {
    const RVec3 d = to_rational(Vec3{0.6 + u(rng), u(rng), 1});
    most = std::max(most, bf.ray_hits(to_rational(Vec3{0, 0, 0}), d).size());
  }
  EXPECT_LE(most, 3u);
}

TEST(QueryHoles, MeshWithBorder) {
  const Mesh mesh = read_mesh(test::repo_mesh_dir() + "/mesh_with_border.off");
  const Topology topo = topology(mesh.points, mesh.triangles);
  const Model m = model_of(mesh, 3);
  const auto loops = holes(m);
  ASSERT_EQ(loops.size(), topo.boundary_loops);
  const auto input_loops = boundary_loops(mesh.points, mesh.triangles);
  ASSERT_EQ(input_loops.size(), loops.size());
  EXPECT_EQ(input_loops[0].vertices.size(), topo.boundary_edges);
  // Same loop, refined: same length (up to rounding), at least as many edges.
  EXPECT_GE(loops[0].vertices.size(), input_loops[0].vertices.size());
  EXPECT_NEAR(loops[0].length, input_loops[0].length, 1e-9 * input_loops[0].length);
  EXPECT_GT(loops[0].leaves.size(), 1u);
  // Every input vertex of the loop is in the model's loop, in the same cyclic order.
  std::vector<std::uint32_t> kept;
  for (std::uint32_t v : loops[0].vertices)
    if (v < m.input_points) kept.push_back(v);
  ASSERT_EQ(kept.size(), input_loops[0].vertices.size());
  auto it = std::find(kept.begin(), kept.end(), input_loops[0].vertices[0]);
  ASSERT_NE(it, kept.end());
  std::rotate(kept.begin(), it, kept.end());
  EXPECT_EQ(kept, input_loops[0].vertices);
  // A manifold mesh: its odd edges are its boundary edges, the loop's edges.
  EXPECT_EQ(odd_edges(mesh.triangles), topo.boundary_edges);
  EXPECT_EQ(odd_edges(m.triangles), loops[0].vertices.size());
}

// Checks that `mesh` has one boundary loop, through `vertices` in order, of
// `length`, and so has its depth-2 model with apex `apex` (more edges, the same
// length up to rounding); gives the model.
Model expect_one_loop(const Mesh& mesh, const std::vector<std::uint32_t>& vertices, double length, const Vec3& apex) {
  const auto input_loops = boundary_loops(mesh.points, mesh.triangles);
  EXPECT_EQ(input_loops.size(), 1u);
  if (input_loops.size() == 1) {
    EXPECT_EQ(input_loops[0].vertices, vertices);
    EXPECT_NEAR(input_loops[0].length, length, 1e-15 * length);
  }
  TreeOptions t;
  t.apex_mode = ApexMode::point;
  t.apex_point = apex;
  Model m = model_of(mesh, 2, t);
  const auto loops = holes(m);
  EXPECT_EQ(loops.size(), 1u);
  if (loops.size() == 1) {
    EXPECT_GT(loops[0].vertices.size(), vertices.size());
    EXPECT_NEAR(loops[0].length, length, 1e-12 * length);
  }
  return m;
}

// A unit square of two triangles, the second one wrongly oriented: its edges
// run against the first one's, and the loop still goes once around the square
// (it was two open chains, reported as two holes).
TEST(QueryHoles, AWronglyOrientedTriangleIsOnTheSameLoop) {
  expect_one_loop(test::make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 3, 2}}), {0, 1, 2, 3}, 4,
                  {0.3, 0.4, 0.5});
}

// An octahedron with a square membrane across its equator: every equator edge
// has three triangles, so the surface is not closed for parity (point in
// solid refuses it) and the equator is its one boundary loop (none before: only
// edges of one triangle counted, and the refusal listed 0 loops).
TEST(QueryHoles, AnEdgeOfThreeTrianglesIsOnALoop) {
  const Mesh mesh = test::make_mesh({{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
                                    {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}, {1, 0, 5}, {2, 1, 5}, {3, 2, 5}, {0, 3, 5},
                                     {0, 1, 2}, {0, 2, 3}});
  EXPECT_EQ(odd_edges(mesh.triangles), 4u);
  const std::string why = solid_refusal(expect_one_loop(mesh, {0, 1, 2, 3}, 4 * std::sqrt(2.0), {0.05, 0.02, 0.3}));
  EXPECT_NE(why.find("1 boundary loop: loop 0 ("), std::string::npos) << why;
}

// Every loop closes, and each boundary edge (odd number of triangles) is on
// exactly one loop, once: on meshes of random triangles over few vertices
// (non-manifold edges, pinches, both orientations, repeated corners).
TEST(QueryHoles, LoopsCoverTheOddEdgesOnce) {
  std::mt19937_64 rng(5);
  for (int round = 0; round < 200; ++round) {
    const std::uint32_t nv = 4 + static_cast<std::uint32_t>(rng() % 6);
    std::vector<Vec3> pts;
    for (std::uint32_t v = 0; v < nv; ++v) pts.push_back({double(rng() % 7), double(rng() % 7), double(rng() % 7)});
    std::vector<Tri> tris;
    for (std::size_t k = 0, n = 1 + rng() % 12; k < n; ++k) {
      const std::uint32_t a = rng() % nv, b = rng() % nv, c = rng() % nv;
      tris.push_back({a, b, c});  // repeated corners too (tombstones): they change no parity
    }
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> odd;
    for (const Tri& t : tris)
      for (int i = 0; i < 3; ++i) {
        auto e = std::minmax(t[i], t[(i + 1) % 3]);
        if (e.first != e.second) odd[{e.first, e.second}] ^= 1;
      }
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> on_loops;
    for (const auto& l : boundary_loops(pts, tris)) {
      ASSERT_FALSE(l.vertices.empty());
      for (std::size_t i = 0; i < l.vertices.size(); ++i) {
        auto e = std::minmax(l.vertices[i], l.vertices[(i + 1) % l.vertices.size()]);
        ++on_loops[{e.first, e.second}];
      }
    }
    for (const auto& [e, o] : odd) EXPECT_EQ(on_loops.count(e) ? on_loops[e] : 0, o) << "round " << round;
    for (const auto& [e, n] : on_loops) EXPECT_TRUE(odd.count(e) && odd[e] == 1) << "round " << round;
  }
}

// --- the curve ---------------------------------------------------------------

bool share_ray(const Cone& a, const Cone& b) {
  for (const Vec3& x : a.ray)
    for (const Vec3& y : b.ray)
      if (x == y) return true;
  return false;
}

void expect_curve_properties(const Tree& tree, const std::string& what) {
  const auto curve = curve_order(tree);
  const auto leaves = tree.leaves();
  ASSERT_EQ(curve.size(), leaves.size()) << what;
  std::unordered_map<NodeKey, std::size_t> pos;
  for (std::size_t i = 0; i < curve.size(); ++i) EXPECT_TRUE(pos.emplace(curve[i].leaf, i).second) << what << ": leaf twice";
  for (NodeKey k : leaves) EXPECT_TRUE(pos.count(k)) << what << ": leaf missing";
  for (std::size_t i = 0; i + 1 < curve.size(); ++i) {
    const Cone a = tree.cone(curve[i].leaf), b = tree.cone(curve[i + 1].leaf);
    EXPECT_TRUE(share_ray(a, b)) << what << ": " << key_to_string(curve[i].leaf) << " / " << key_to_string(curve[i + 1].leaf);
    EXPECT_EQ(curve[i].exit, curve[i + 1].entry) << what;
  }
  // Every subtree is one run: for each node, its leaves' positions are contiguous.
  std::map<NodeKey, std::pair<std::size_t, std::size_t>> range;  // min, max
  std::map<NodeKey, std::size_t> count;
  for (std::size_t i = 0; i < curve.size(); ++i)
    for (NodeKey k = curve[i].leaf;; k = parent_key(k)) {
      auto [it, fresh] = range.emplace(k, std::make_pair(i, i));
      if (!fresh) it->second = {std::min(it->second.first, i), std::max(it->second.second, i)};
      ++count[k];
      if (key_depth(k) == 1) break;
    }
  for (const auto& [k, r] : range) EXPECT_EQ(r.second - r.first + 1, count[k]) << what << ": " << key_to_string(k) << " not contiguous";
}

TEST(QueryCurve, PropertiesOnUniformTrees) {
  for (RootKind kind : {RootKind::cube, RootKind::octahedron})
    for (int d = 1; d <= 5; ++d) expect_curve_properties(Tree::uniform(kind, {0, 0, 0}, d), std::string(root_kind_name(kind)) + " depth " + std::to_string(d));
}

TEST(QueryCurve, PropertiesOnAdaptiveTrees) {
  const Mesh mesh = read_mesh(test::repo_mesh_dir() + "/mesh_with_border.off");
  for (RootKind kind : {RootKind::cube, RootKind::octahedron})
    for (std::size_t n : {8, 64}) {
      TreeOptions t;
      t.roots = kind;
      t.adaptive = true;
      t.max_triangles = n;
      t.max_depth = 7;
      const Tree tree = build_tree(mesh, t);
      ASSERT_FALSE(tree.is_uniform());
      expect_curve_properties(tree, std::string(root_kind_name(kind)) + " adaptive " + std::to_string(n));
    }
  // A lopsided tree: one branch down to depth 6.
  std::vector<NodeKey> leaves;
  NodeKey k = root_key(3);
  for (int d = 1; d < 6; ++d) {
    for (int c = 0; c < 4; ++c)
      if (c != 2) leaves.push_back(child_key(k, c));
    k = child_key(k, 2);
  }
  leaves.push_back(k);
  for (int r = 0; r < 24; ++r)
    if (r != 3) leaves.push_back(root_key(r));
  expect_curve_properties(Tree::from_leaves(RootKind::cube, {0, 0, 0}, leaves), "lopsided");
}

TEST(QueryCurve, ModelInCurveOrderStaysExactWithRunsPerNode) {
  const Mesh mesh = read_mesh(test::repo_mesh_dir() + "/sphere966.off");
  Model m = model_of(mesh, 3);
  const auto runs = order_along_curve(m);
  EXPECT_TRUE(test::verify_result(m, mesh).ok());
  for (const NodeRun& r : runs) {
    const auto tris = node_triangles(m, r.node);
    ASSERT_EQ(tris.size(), r.last - r.first + 1) << key_to_string(r.node);
    EXPECT_EQ(tris.front(), r.first);
    EXPECT_EQ(tris.back(), r.last);
  }
  EXPECT_EQ(node_triangles(m, key_from_string("r5")).size(), [&] {
    std::size_t n = 0;
    for (NodeKey k : m.node) n += key_root(k) == 5;
    return n;
  }());
  EXPECT_THROW(node_triangles(m, key_from_string("r5.0.0.0.0")), UsageError);
}

}  // namespace
}  // namespace tetratree

namespace tetratree {
namespace {

// Deformed models (deform.h) are queried in their own space: apex O', each
// leaf the cone from O' spanned by its deformed corners. Checked against the
// brute force on the deformed triangles, against the undeformed model through
// the pull-back, and layers (a ray from O inside a leaf maps to a ray from O'
// inside its image) against the undeformed model's.
Deformation twist(double degrees, const RVec3& axis) {
  Deformation d;
  d.kind = Deformation::Kind::field;
  d.field.kind = FieldKind::twist;
  d.field.amount = degrees;
  d.field.axis = axis;
  return d;
}

void expect_deformed_queries(const Model& m, const Model& def, std::size_t random, const std::string& what) {
  ASSERT_TRUE(def.deformed.has_value());
  // Point in solid: brute force on the deformed surface, and the undeformed
  // model at the pulled-back point.
  const std::vector<Vec3> pts = query_points(def, random, random / 6, 17);
  expect_agreement(def, pts, what);
  {
    const QueryIndex index(def);
    const SolidQuery solid(index);
    const BruteForce original(m);
    std::vector<RVec3> exact;
    for (std::size_t i = 0; i < pts.size(); i += 4) exact.push_back(to_rational(pts[i]));
    const auto back = pull_back_points(def, exact);
    for (std::size_t i = 0; i < exact.size(); ++i)
      EXPECT_EQ(solid.side(to_double(exact[i])), original.side(back[i])) << what << ": pulled-back point " << i;
    EXPECT_EQ(solid.apex_side(), original.side(to_rational(m.tree.apex()))) << what << ": the apex";
  }
  // Rays: the brute force on the deformed triangles.
  {
    const QueryIndex index(def);
    const BruteForce bf(def);
    std::mt19937_64 rng(5);
    const std::array<Vec3, 2> box = bounding_box(def);
    const Vec3 &lo = box[0], &hi = box[1];
    std::uniform_real_distribution<double> u(-0.2, 1.2), d(-1, 1);
    auto inside_box = [&]() { return Vec3{lo[0] + u(rng) * (hi[0] - lo[0]), lo[1] + u(rng) * (hi[1] - lo[1]), lo[2] + u(rng) * (hi[2] - lo[2])}; };
    std::vector<std::pair<Vec3, Vec3>> rays;
    for (int i = 0; i < 30; ++i) rays.push_back({inside_box(), {d(rng), d(rng), d(rng)}});
    for (int i = 0; i < 8; ++i) rays.push_back({def.points[rng() % def.points.size()], {d(rng), d(rng), d(rng)}});
    const Vec3 apex = to_double(def.deformed->apex);
    for (int i = 0; i < 8; ++i) rays.push_back({apex, {d(rng), d(rng), d(rng)}});
    for (const auto& [org, dir] : rays) {
      const auto ours = ray_hits(index, org, dir);
      const auto ref = bf.ray_hits(to_rational(org), to_rational(dir));
      ASSERT_EQ(ours.size(), ref.size()) << what << ": ray from " << org[0] << "," << org[1] << "," << org[2];
      for (std::size_t i = 0; i < ours.size(); ++i) {
        EXPECT_EQ(ours[i].triangle, ref[i].first) << what;
        EXPECT_EQ(ours[i].t, ref[i].second) << what;
      }
    }
  }
  // Layers: the same as the undeformed model's, triangle by triangle.
  const LayerReport a = layers(QueryIndex(m), 2), b = layers(QueryIndex(def), 2);
  EXPECT_EQ(a.triangle_layer, b.triangle_layer) << what;
  EXPECT_EQ(a.leaf_layers, b.leaf_layers) << what;
  EXPECT_EQ(a.star_shaped, b.star_shaped) << what;
  // Pulled back, deformed vertices are the model's, bit for bit.
  std::vector<RVec3> some, expected;
  for (std::size_t v = 0; v < def.exact_points.size(); v += 97) {
    some.push_back(def.exact_points[v]);
    expected.push_back(m.exact_points[v]);
  }
  EXPECT_EQ(pull_back_points(def, some), expected) << what;
}

TEST(QueryDeformed, TwistedSphere) {
  const Mesh mesh = read_mesh(test::repo_mesh_dir() + "/sphere966.off");
  const Model m = model_of(mesh, 3);
  expect_deformed_queries(m, deform(m, mesh, twist(70, {Rational(1), Rational(2), Rational(3)})), 120, "twisted sphere");
  const Model m2 = model_of(mesh, 2);
  expect_deformed_queries(m2, deform(m2, mesh, twist(45, {Rational(0), Rational(0), Rational(1)})), 60, "sphere twisted about z");
}

TEST(QueryDeformed, MovedApexIsNoDouble) {
  // A rotation and a translation by tenths: O' is a rational that no double
  // holds, so only the interval and exact stages decide.
  const Mesh mesh = read_mesh(test::repo_mesh_dir() + "/sphere966.off");
  const Model m = model_of(mesh, 2);
  Deformation d;
  d.kind = Deformation::Kind::affine;
  d.affine = compose(translation({Rational(1, 10), Rational(-2, 10), Rational(3, 10)}),
                     rotation({Rational(1), Rational(1), Rational(0)}, 33, to_rational(m.tree.apex())));
  const Model def = deform(m, mesh, d);
  ASSERT_NE(to_rational(to_double(def.deformed->apex)), def.deformed->apex);
  expect_deformed_queries(m, def, 90, "rotated and translated sphere");
}

TEST(QueryDeformed, AdaptiveTree) {
  const Mesh mesh = read_mesh(test::repo_mesh_dir() + "/sphere966.off");
  TreeOptions adaptive;
  adaptive.adaptive = true;
  adaptive.max_triangles = 60;
  adaptive.max_depth = 4;
  const Model a = model_of(mesh, 1, adaptive);
  expect_deformed_queries(a, deform(a, mesh, twist(50, {Rational(1), Rational(0), Rational(1)})), 60, "adaptive twist");
}

TEST(QueryDeformed, LimitCases) {
  LimitCaseOptions lo;
  lo.triangles = 48;
  for (const char* fam : {"closed_tetra_in_face_plane", "closed_octahedron_on_rays"}) {
    const LimitCase lc = limit_case(fam, lo);
    const Model m = model_of(lc.mesh, 3, lc.tree);
    expect_deformed_queries(m, deform(m, lc.mesh, twist(40, {Rational(1), Rational(2), Rational(3)})), 60, fam);
  }
}

TEST(QueryCli, InsideRaysHolesNodeLayers) {
  const std::string sphere = test::repo_mesh_dir() + "/sphere966.off";
  auto r = test::run_cli({"query", sphere, "--inside", "-p", "0,0,0", "-p", "20,0,0", "-p", "10,0,0", "--depth", "2", "--format", "csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("0,0,0,0,inside"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1,20,0,0,outside"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2,10,0,0,on_surface"), std::string::npos) << r.out;
  const std::string rays = test::write_scratch("q_rays.txt", "# origin direction\n0 0 0 1 0 0\n-20,0,0, 1,0,0\n");
  r = test::run_cli({"query", sphere, "--ray", "--rays", rays, "--format", "csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("0,0,"), std::string::npos);
  EXPECT_NE(r.out.find(",10,10,boundary"), std::string::npos) << r.out;  // through the vertex (10, 0, 0)
  r = test::run_cli({"query", test::repo_mesh_dir() + "/mesh_with_border.off", "--holes", "--format", "json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"holes\""), std::string::npos);
  r = test::run_cli({"query", sphere, "--node", "r5.0", "--depth", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("node r5.0 (key 148)"), std::string::npos) << r.out;
  const std::string ply = test::scratch_dir("q_layers") + "/layers.ply";
  r = test::run_cli({"query", sphere, "--layers", "-o", ply});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("star-shaped from the apex: yes"), std::string::npos) << r.out;
  const PlyModel pm = read_ply_model(ply);
  EXPECT_EQ(pm.faces.layer.size(), pm.triangles.size());
}

TEST(QueryCli, Errors) {
  const std::string sphere = test::repo_mesh_dir() + "/sphere966.off";
  const std::string bad = test::write_scratch("q_bad.txt", "1 2 3\n\n0.5 x 1\n");
  auto r = test::run_cli({"query", sphere, "--inside", "--points", bad});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("q_bad.txt: line 3: bad point"), std::string::npos) << r.err;
  const std::string badray = test::write_scratch("q_badray.txt", "0 0 0 1 0 0\n0 0 0 0 0\n");
  r = test::run_cli({"query", sphere, "--ray", "--rays", badray});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("q_badray.txt: line 2: bad ray"), std::string::npos) << r.err;
  r = test::run_cli({"query", test::repo_mesh_dir() + "/mesh_with_border.off", "--inside", "-p", "0,0,0"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not closed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("boundary loop"), std::string::npos) << r.err;
  r = test::run_cli({"query", sphere, "--inside", "--holes"});
  EXPECT_EQ(r.status, 2);
}

TEST(QueryCli, RemeshCurveOrderWithNodeIndexAndLayers) {
  const std::string sphere = test::repo_mesh_dir() + "/sphere966.off";
  const std::string dir = test::scratch_dir("q_curve");
  auto r = test::run_cli({"remesh", sphere, "-o", dir + "/s.ply", "--exact-out", dir + "/s.ttx", "--order", "curve", "--layers", "--depth", "3"});
  ASSERT_EQ(r.status, 0) << r.err;
  r = test::run_cli({"verify", dir + "/s.ttx", "--input", sphere});
  EXPECT_EQ(r.status, 0) << r.out;
  const PlyModel pm = read_ply_model(dir + "/s.ply");
  ASSERT_EQ(pm.faces.layer.size(), pm.triangles.size());
  std::ifstream idx(dir + "/s.ply.nodes");
  ASSERT_TRUE(idx.good());
  std::string line;
  std::getline(idx, line);
  std::size_t checked = 0;
  std::string key;
  std::uint32_t first = 0, last = 0;
  while (idx >> key >> first >> last) {
    const NodeKey k = key_from_string(key);
    for (std::uint32_t t = first; t <= last; ++t) EXPECT_TRUE(in_subtree(pm.faces.node[t], k)) << key;
    if (first > 0) { EXPECT_FALSE(in_subtree(pm.faces.node[first - 1], k)) << key; }
    if (last + 1 < pm.triangles.size()) { EXPECT_FALSE(in_subtree(pm.faces.node[last + 1], k)) << key; }
    ++checked;
  }
  EXPECT_GT(checked, 24u);
}

}  // namespace
}  // namespace tetratree
