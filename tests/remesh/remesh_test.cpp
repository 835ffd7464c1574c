// Exact-model remeshing on real meshes: the reference figures of DESIGN §5
// reproduced exactly, every output proved by the exact verifier, and the
// filtered path identical to the exact oracle.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "test_support.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/remesh/remesh.h"
#include "tetratree/mesh/topology.h"
#include "tetratree/study/limit_cases.h"
#include "tetratree/tree/locate.h"
#include "tetratree/numbers/exact.h"
#include "tetratree/numbers/vec.h"
#include "../../src/remesh/rounding.h"
#include "tetratree/tree/cone.h"
#include "tetratree/verify/verify.h"

using namespace tetratree;
using namespace tetratree::test;

namespace {

struct Figure {
  std::size_t triangles, points;
};

// DESIGN §5: minimal conforming exact models, uniform depth 1..4, default apex and roots.
const std::map<std::string, std::array<Figure, 5>> kReference = {
    {"elephant.off", {{{5558, 2775}, {8150, 4071}, {10810, 5401}, {16348, 8170}, {28268, 14130}}}},
    {"sphere966.off", {{{1848, 926}, {3072, 1538}, {4784, 2394}, {8576, 4290}, {16208, 8106}}}},
    {"fandisk.off", {{{12946, 6475}, {16656, 8330}, {21050, 10527}, {29698, 14851}, {47820, 23912}}}},
    {"knot1.off", {{{6400, 3200}, {9528, 4764}, {13652, 6826}, {21428, 10714}, {37576, 18788}}}},
    {"mesh_with_border.off", {{{1014, 548}, {1622, 859}, {2400, 1255}, {3950, 2044}, {7232, 3713}}}},
    {"cube-meshed.off", {{{1728, 866}, {1752, 878}, {1848, 926}, {2034, 1019}, {2418, 1211}}}},
    {"camel.off", {{{19536, 9770}, {23674, 11839}, {28694, 14349}, {37214, 18609}, {55356, 27680}}}},
    {"mushroom.off", {{{4608, 2337}, {6688, 3383}, {9310, 4702}, {14242, 7180}, {24494, 12330}}}},
    {"man.off", {{{34986, 17495}, {40508, 20256}, {45940, 22972}, {57596, 28800}, {81264, 40634}}}},
    {"fandisk_large.off", {{{31682, 15843}, {37384, 18694}, {44250, 22127}, {57396, 28700}, {84740, 42372}}}},
};

// The mesh file of a reference row: ../shared/meshes, else data/meshes; ""
// when neither has it.
std::string reference_mesh_path(const std::string& name) {
  for (const std::string& dir : {shared_mesh_dir(), repo_mesh_dir()})
    if (!dir.empty() && std::filesystem::exists(dir + "/" + name)) return dir + "/" + name;
  return "";
}

// One test per (reference mesh, depth): a row that cannot be checked is a
// visible skip, never a silent one.
struct ReferenceCase {
  std::string mesh;
  int depth;
  friend void PrintTo(const ReferenceCase& c, std::ostream* os) { *os << c.mesh << " depth " << c.depth; }
};
std::vector<ReferenceCase> reference_cases(int d0, int d1) {
  std::vector<ReferenceCase> out;
  for (const auto& [name, figures] : kReference)
    for (int d = d0; d <= d1; ++d) out.push_back({name, d});
  return out;
}
std::string reference_case_name(const ::testing::TestParamInfo<ReferenceCase>& info) {
  return test_name(info.param.mesh) + "_d" + std::to_string(info.param.depth);
}

void check_reference(const ReferenceCase& c) {
  const std::string path = reference_mesh_path(c.mesh);
  if (path.empty()) GTEST_SKIP() << c.mesh << " is in neither ../shared/meshes nor data/meshes (set TETRATREE_SHARED_MESHES)";
  const auto& fig = kReference.at(c.mesh);
  const Mesh mesh = read_mesh(path);
  ASSERT_EQ(mesh.triangles.size(), fig[0].triangles);
  ASSERT_EQ(mesh.points.size(), fig[0].points);
  const Topology topo = topology(mesh.points, mesh.triangles);
  const Model r = run(mesh, Arithmetic::filtered, c.depth);
  EXPECT_EQ(r.stats.final_triangles, fig[c.depth].triangles);
  EXPECT_EQ(r.stats.final_points, fig[c.depth].points);
  // On a closed manifold: V_out − V_in = (F_out − F_in) / 2 (DESIGN §2).
  if (topo.closed() && topo.manifold()) {
    EXPECT_EQ(2 * (r.stats.final_points - mesh.points.size()), r.stats.final_triangles - mesh.triangles.size());
  }
  const VerifyReport rep = verify_result(r, mesh);
  EXPECT_TRUE(rep.ok()) << rep.text();
}

}  // namespace

// Depths 1–3 in the unit suite; depth 4 (each model up to 85k triangles,
// verified) in the slow one.
class ReferenceFigures : public ::testing::TestWithParam<ReferenceCase> {};
TEST_P(ReferenceFigures, AreReproducedAndVerified) { check_reference(GetParam()); }
INSTANTIATE_TEST_SUITE_P(Depths1To3, ReferenceFigures, ::testing::ValuesIn(reference_cases(1, 3)), reference_case_name);
INSTANTIATE_TEST_SUITE_P(Depth4, ReferenceFigures, ::testing::ValuesIn(reference_cases(4, 4)), reference_case_name);

// Every mesh of the test set has its reference row: a new mesh cannot go unchecked.
TEST(ReferenceFiguresTable, CoversEveryTestMesh) {
  for (const auto& path : all_test_meshes())
    EXPECT_EQ(kReference.count(std::filesystem::path(path).filename().string()), 1u) << path << " has no reference row";
}

TEST(Remesh, NodeAndLeafCountsFollowTheTree) {
  const Mesh mesh = read_mesh(repo_mesh_dir() + "/sphere966.off");
  const std::uint64_t nodes[] = {24, 120, 504, 2040};
  for (int d = 1; d <= 4; ++d) {
    RemeshOptions o;
    o.tree.depth = d;
    o.coordinates = false;
    const Model r = remesh(mesh, o);
    EXPECT_EQ(r.stats.nodes, nodes[d - 1]);
    EXPECT_EQ(r.stats.leaves, 24u << (2 * (d - 1)));
  }
}

TEST(Remesh, EveryOutputTriangleRecordsItsLeafSourceAndCase) {
  const Mesh mesh = read_mesh(repo_mesh_dir() + "/mesh_with_border.off");
  const Model r = run(mesh, Arithmetic::filtered, 3);
  ASSERT_EQ(r.node.size(), r.triangles.size());
  std::uint64_t pairs = 0;
  for (int c = 0; c < kCaseCodeCount; ++c)
    if (!is_rejected(static_cast<Case>(c))) pairs += r.stats.cases[c];
  EXPECT_EQ(pairs, r.stats.pieces);
  for (std::size_t i = 0; i < r.triangles.size(); ++i) {
    EXPECT_TRUE(r.tree.is_leaf(r.node[i]));
    EXPECT_LT(r.source[i], mesh.triangles.size());
    EXPECT_TRUE(is_case_code(r.kase[i]));
    EXPECT_FALSE(is_rejected(static_cast<Case>(r.kase[i])));
  }
}

TEST(Remesh, ThreadCountDoesNotChangeTheOutput) {
  const Mesh mesh = read_mesh(repo_mesh_dir() + "/sphere966.off");
  for (Arithmetic a : {Arithmetic::filtered, Arithmetic::fast}) {
    RemeshOptions o;
    o.tree.depth = 4;
    o.arithmetic = a;
    const Model one = remesh(mesh, o);
    o.threads = 3;
    const Model three = remesh(mesh, o);
    EXPECT_EQ(compare_models(one, three), "") << arithmetic_name(a);
    EXPECT_EQ(one.points, three.points);
  }
  // Adaptive trees: the parallel T-junction pass too.
  RemeshOptions o;
  o.tree.adaptive = true;
  o.tree.max_triangles = 16;
  o.tree.max_depth = 5;
  const Model one = remesh(mesh, o);
  o.threads = 2;
  EXPECT_EQ(compare_models(one, remesh(mesh, o)), "");
}

// RemeshOptions::fingerprint = false (an update's run on its sub-mesh)
// leaves the input hash out and nothing else (uniform and adaptive trees,
// every path).
TEST(Remesh, WithoutTheFingerprintOnlyTheInputHashIsLeftOut) {
  const Mesh mesh = read_mesh(repo_mesh_dir() + "/sphere966.off");
  for (bool adaptive : {false, true})
    for (Arithmetic a : {Arithmetic::filtered, Arithmetic::exact, Arithmetic::fast}) {
      RemeshOptions o;
      o.arithmetic = a;
      o.tree.depth = 3;
      o.tree.adaptive = adaptive;
      o.tree.max_triangles = 16;
      o.tree.max_depth = 5;
      const Model with = remesh(mesh, o);
      o.fingerprint = false;
      Model without = remesh(mesh, o);
      const std::string what = std::string(arithmetic_name(a)) + (adaptive ? " adaptive" : " uniform");
      EXPECT_EQ(with.input, fingerprint(mesh)) << what;
      EXPECT_EQ(without.input, Fingerprint{}) << what;
      without.input = with.input;
      EXPECT_EQ(compare_models(with, without), "") << what;
      EXPECT_EQ(with.points, without.points) << what;
      EXPECT_EQ(with.exact_points, without.exact_points) << what;
    }
}

// The fast path on an adaptive tree: its pieces are only near T ∩ leaf (a
// vertex may repeat, a piece may be flat), yet every piece that got T-junction
// vertices is still triangulated into k − 2 triangles, with no internal error.
// Two squares meeting at a seam of duplicated vertices, their vertices on the
// tree's planes through the bounding-box centre (it failed: "no ear").
TEST(Remesh, TheFastPathTriangulatesEveryPieceOnAnAdaptiveTree) {
  Mesh mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0, 0}, {2, 0, 0.3}, {2, 1, 0.3}, {1, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  RemeshOptions o;
  o.arithmetic = Arithmetic::fast;
  o.tree.adaptive = true;
  o.tree.max_triangles = 2;
  o.tree.max_depth = 5;
  Model m;
  ASSERT_NO_THROW(m = remesh(mesh, o));
  EXPECT_GT(m.stats.leaves, 24u);
  EXPECT_EQ(m.triangles.size(), m.node.size());
  for (const Tri& t : m.triangles)
    for (std::uint32_t v : t) EXPECT_LT(v, m.vertex_count());
  // The exact paths make the same tree's model with every property proved.
  o.arithmetic = Arithmetic::filtered;
  EXPECT_TRUE(verify_result(remesh(mesh, o), mesh).ok());
}

TEST(Remesh, FilteredIsIdenticalToTheExactOracleOnSmallMeshes) {
  for (const char* name : {"sphere966.off", "mesh_with_border.off"}) {
    const Mesh mesh = read_mesh(repo_mesh_dir() + "/" + name);
    for (int d = 1; d <= 4; ++d) {
      const Model f = run(mesh, Arithmetic::filtered, d), e = run(mesh, Arithmetic::exact, d);
      EXPECT_EQ(compare_models(f, e), "") << name << " depth " << d;
    }
  }
}

// The PLY's doubles come from the definitions by exact expansions, without
// rationals: they must be the nearest doubles to the oracle's exact points.
TEST(Remesh, OutputDoublesAreTheNearestDoublesToTheExactPoints) {
  for (const char* name : {"sphere966.off", "mesh_with_border.off"}) {
    const Mesh mesh = read_mesh(repo_mesh_dir() + "/" + name);
    for (int d : {1, 3, 5}) {
      RemeshOptions o;
      o.tree.depth = d;
      o.exact_coordinates = false;
      const Model f = remesh(mesh, o);
      EXPECT_TRUE(f.exact_points.empty());
      const Model e = run(mesh, Arithmetic::exact, d);
      EXPECT_EQ(doubles_round_exact(f, e), "") << name << " depth " << d;
      EXPECT_EQ(f.stats.coordinate_fallbacks, 0u) << name << " depth " << d;
    }
  }
}

// The exact oracle on every test mesh, depths 1–4 (slow suite).
class OracleOnEveryMesh : public ::testing::TestWithParam<std::string> {};
TEST_P(OracleOnEveryMesh, FilteredIsIdenticalAtDepths1To4) {
  const Mesh mesh = read_mesh(GetParam());
  for (int d = 1; d <= 4; ++d) {
    const Model f = run(mesh, Arithmetic::filtered, d), e = run(mesh, Arithmetic::exact, d);
    EXPECT_EQ(compare_models(f, e), "") << "depth " << d;
  }
}
INSTANTIATE_TEST_SUITE_P(Meshes, OracleOnEveryMesh, ::testing::ValuesIn(all_test_meshes()),
                         [](const auto& info) { return test_name(info.param); });

TEST(Remesh, AdaptiveTreesAreVerified) {
  for (const char* name : {"sphere966.off", "mesh_with_border.off"}) {
    const Mesh mesh = read_mesh(repo_mesh_dir() + "/" + name);
    for (std::size_t n : {8u, 40u}) {
      TreeOptions t;
      t.adaptive = true;
      t.max_triangles = n;
      t.max_depth = 5;
      const Model f = run(mesh, Arithmetic::filtered, 1, t);
      EXPECT_FALSE(f.tree.is_uniform());
      EXPECT_GT(f.tree.max_depth(), 2);
      const VerifyReport rep = verify_result(f, mesh);
      EXPECT_TRUE(rep.ok()) << name << " N=" << n << "\n" << rep.text();
      // Mixed depths: a large leaf next to small ones gets their vertices.
      const Model e = run(mesh, Arithmetic::exact, 1, t);
      EXPECT_EQ(compare_models(f, e), "") << name << " N=" << n;
    }
  }
}

// The adaptive rule (DESIGN §1) computed independently of the tree builder:
// the input triangles with a positive-area piece in a node of depth d are
// the sources of the uniform depth-d model's triangles in that node (touching
// and lost pieces make none). The tree must subdivide exactly the nodes with
// more than max_triangles of them, below max_depth, under subdivided parents.
Tree adaptive_tree_by_the_rule(const Mesh& mesh, const TreeOptions& t) {
  std::unordered_set<NodeKey> internal;
  for (int d = 1; d < t.max_depth; ++d) {
    TreeOptions u = t;
    u.adaptive = false;
    u.depth = d;
    const Model m = run(mesh, Arithmetic::filtered, d, u);
    std::map<NodeKey, std::set<std::uint32_t>> sources;
    for (std::size_t i = 0; i < m.triangles.size(); ++i) sources[m.node[i]].insert(m.source[i]);
    for (const auto& [key, s] : sources)
      if (s.size() > t.max_triangles && (d == 1 || internal.count(parent_key(key)))) internal.insert(key);
  }
  return Tree::from_internal(t.roots, compute_apex(mesh, t), internal);
}

TEST(Remesh, AdaptiveTreeIsTheOneItsRuleDefines) {
  struct Input {
    std::string name;
    Mesh mesh;
    TreeOptions tree;
  };
  std::vector<Input> inputs;
  for (const char* name : {"sphere966.off", "mesh_with_border.off", "cube-meshed.off"})
    if (std::filesystem::exists(repo_mesh_dir() + "/" + name))
      inputs.push_back({name, read_mesh(repo_mesh_dir() + "/" + name), TreeOptions()});
  LimitCaseOptions lo;
  lo.triangles = 80;
  for (const char* name : {"vertices_on_rays", "triangles_in_face_planes", "closed_octahedron_on_rays"}) {
    LimitCase c = limit_case(name, lo);
    inputs.push_back({name, c.mesh, c.tree});
  }
  ASSERT_GE(inputs.size(), 4u);
  for (const Input& in : inputs)
    for (RootKind roots : {RootKind::cube, RootKind::octahedron})
      for (std::size_t n : {4u, 12u, 40u}) {
        TreeOptions t = in.tree;
        t.roots = roots;
        t.adaptive = true;
        t.max_triangles = n;
        t.max_depth = 5;
        const Tree built = build_tree(in.mesh, t);
        const Tree expected = adaptive_tree_by_the_rule(in.mesh, t);
        EXPECT_EQ(built.leaves(), expected.leaves()) << in.name << " " << root_kind_name(roots) << " N=" << n;
      }
}

// A filtered adaptive remesh builds the tree and splits in one descent
// (the build keeps its leaf pieces): the same model, vertex definitions and
// case counts as the split of the same tree given, on limit cases with
// touching, lost and through-the-apex pieces, both root families, 1 and 2
// threads.
TEST(Remesh, AdaptiveRemeshInOneDescentIsTheSplitOfItsTree) {
  std::vector<std::pair<std::string, LimitCase>> inputs;
  LimitCaseOptions lo;
  lo.triangles = 80;
  for (const char* name : {"vertices_on_rays", "triangles_in_face_planes", "closed_octahedron_on_rays", "triangles_through_apex"})
    inputs.push_back({name, limit_case(name, lo)});
  for (const char* name : {"sphere966.off", "cube-meshed.off"}) {
    const std::string path = reference_mesh_path(name);
    if (path.empty()) continue;
    LimitCase c;
    c.mesh = read_mesh(path);
    inputs.push_back({name, c});
  }
  ASSERT_GE(inputs.size(), 5u);
  std::size_t rejected = 0;
  for (const auto& [name, in] : inputs)
    for (RootKind roots : {RootKind::cube, RootKind::octahedron})
      for (std::size_t n : {4u, 40u}) {
        SCOPED_TRACE(name + " " + root_kind_name(roots) + " N=" + std::to_string(n));
        RemeshOptions o;
        o.tree = in.tree;
        o.tree.roots = roots;
        o.tree.adaptive = true;
        o.tree.max_triangles = n;
        o.tree.max_depth = 5;
        o.threads = n == 4 ? 2 : 1;
        const Model fused = remesh(in.mesh, o);
        RemeshOptions g = o;
        g.given_tree = build_tree(in.mesh, o.tree);
        const Model split = remesh(in.mesh, g);
        EXPECT_EQ(fused.tree.leaves(), split.tree.leaves());
        EXPECT_EQ(compare_models(fused, split), "");
        EXPECT_EQ(fused.points, split.points);
        EXPECT_EQ(fused.stats.degenerate_input_triangles, split.stats.degenerate_input_triangles);
        ASSERT_EQ(fused.new_vertices.size(), split.new_vertices.size());
        for (std::size_t i = 0; i < fused.new_vertices.size(); ++i) {
          const NewVertex &a = fused.new_vertices[i], &b = split.new_vertices[i];
          ASSERT_TRUE(a.support.kind == b.support.kind && a.support.a == b.support.a && a.support.b == b.support.b &&
                      a.dir == b.dir)
              << "new vertex " << i;
        }
        rejected += fused.stats.cases[static_cast<int>(Case::rejected_touch)] +
                    fused.stats.cases[static_cast<int>(Case::rejected_coplanar)];
      }
  EXPECT_GT(rejected, 0u);  // the touching and lost pieces' counts were compared
}

TEST(Remesh, OctahedronRootsAndOtherApexesAreVerified) {
  const Mesh mesh = read_mesh(repo_mesh_dir() + "/mesh_with_border.off");
  TreeOptions t;
  t.roots = RootKind::octahedron;
  for (ApexMode m : {ApexMode::bbox_centre, ApexMode::centroid, ApexMode::point}) {
    t.apex_mode = m;
    t.apex_point = mesh.points[17];  // a mesh vertex: every cone meets it
    for (int d = 1; d <= 3; ++d) {
      const Model r = run(mesh, Arithmetic::filtered, d, t);
      const VerifyReport rep = verify_result(r, mesh);
      EXPECT_TRUE(rep.ok()) << "depth " << d << "\n" << rep.text();
      EXPECT_EQ(compare_models(r, run(mesh, Arithmetic::exact, d, t)), "");
    }
  }
}

// A new vertex where an input edge crosses a tree ray (or passes through O)
// lies on several tree planes; its definition is one canonical plane, not the
// one that happened to clip the edge first, so it does not depend on the
// triangle order (issue 11: an update re-splits triangles in another order
// than a rebuild).
TEST(Remesh, VertexOnATreeRayHasOneDefinitionWhateverTheTriangleOrder) {
  LimitCaseOptions lo;
  lo.triangles = 120;
  for (const char* name : {"closed_octahedron_on_rays", "vertices_on_rays", "triangles_through_apex"}) {
    SCOPED_TRACE(name);
    const LimitCase lc = limit_case(name, lo);
    TreeOptions to = lc.tree;
    to.depth = 3;
    const Tree tree = build_tree(lc.mesh, to);
    Mesh reversed = lc.mesh;
    std::reverse(reversed.triangles.begin(), reversed.triangles.end());
    const std::uint32_t nf = static_cast<std::uint32_t>(lc.mesh.triangles.size());
    for (Arithmetic a : {Arithmetic::filtered, Arithmetic::exact}) {
      RemeshOptions o;
      o.given_tree = tree;
      o.arithmetic = a;
      const Model m = remesh(lc.mesh, o), r = remesh(reversed, o);
      // Definitions as sets, the reversed mesh's triangle supports mapped back.
      using Def = std::tuple<int, std::uint32_t, std::uint32_t, IVec3>;
      std::set<Def> dm, dr;
      for (const NewVertex& v : m.new_vertices) dm.insert({v.support.kind, v.support.a, v.support.b, v.dir});
      for (const NewVertex& v : r.new_vertices) {
        const std::uint32_t s = v.support.kind == VertexSupport::face ? nf - 1 - v.support.a : v.support.a;
        dr.insert({v.support.kind, s, v.support.b, v.dir});
      }
      EXPECT_EQ(dm, dr) << arithmetic_name(a);
      // The case is there: edge vertices on a ray (held by 3 or more leaves).
      std::size_t on_rays = 0;
      const RVec3 o_q = to_rational(tree.apex());
      for (std::size_t j = 0; j < m.new_vertices.size(); ++j) {
        if (m.new_vertices[j].support.kind != VertexSupport::edge) continue;
        const RVec3& p = m.exact_points[m.input_points + j];
        on_rays += leaves_holding(tree, {p[0] - o_q[0], p[1] - o_q[1], p[2] - o_q[2]}).size() >= 3;
      }
      EXPECT_GT(on_rays, 0u) << arithmetic_name(a);
    }
  }
}

TEST(Remesh, CliRemeshThenVerifySucceeds) {
  const std::string dir = scratch_dir("cli_remesh");
  const std::string in = repo_mesh_dir() + "/mesh_with_border.off";
  auto r = run_cli({"remesh", in, "-o", dir + "/out.ply", "--depth", "3", "--stats", dir + "/s.json", "--exact-out", dir + "/m.ttx"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("-> 3950 triangles / 2044 points"), std::string::npos) << r.out;
  auto v = run_cli({"verify", dir + "/m.ttx", "--input", in});
  EXPECT_EQ(v.status, 0) << v.out;
  EXPECT_NE(v.out.find("all properties hold"), std::string::npos);
  // The PLY records its tree and reads back as an approximate model: it
  // passes within the rounding tolerance, which is reported.
  auto p = run_cli({"verify", dir + "/out.ply", "--input", in, "--threads", "2"});
  EXPECT_EQ(p.status, 0) << p.out;
  EXPECT_NE(p.out.find("rounding: tolerance"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("all properties hold"), std::string::npos) << p.out;
}

// Bit for bit (−0.0 is not +0.0 in the files).
std::string bits(const Vec3& p) {
  char b[64];
  std::snprintf(b, sizeof b, "%a %a %a", p[0], p[1], p[2]);
  return b;
}

// The extended-precision stage of the output coordinates (src/remesh/
// rounding.h) on forced near ties: the exact coordinate is a rounding
// boundary (a midpoint between two doubles) moved by 2^-k of an ulp,
// k = 2..50, or exactly on it. The stage must decline or give the nearest
// double; with an error bound too small it would accept near ties whose
// extended value lies on the wrong side of the boundary. Far from the
// boundary (k <= 4) it must decide. Both definitions (edge ∩ plane, line ∩
// triangle plane), several magnitudes and apexes.
TEST(Remesh, ExtendedPrecisionRoundingDeclinesOrIsNearestOnNearTies) {
  std::size_t decided = 0, declined = 0;
  for (const double a : {1.0, 3.7, -1234.5678, 0x1.fffffffffffffp-3, 7.0e-20, 5.0e15}) {
    const double b = std::nextafter(a, INFINITY);
    for (const Vec3 o : {Vec3{0, 0, 0}, Vec3{0, 0.3, 0}, Vec3{-0.1, 0, 2.5}}) {
      for (int k = 2; k <= 51; ++k) {
        for (const double sign : {1.0, -1.0}) {
          // t = (1 + δ)/(2 + δ): offset from the midpoint ≈ δ/4 ulp.
          const double delta = k == 51 ? 0.0 : sign * std::ldexp(4.0, -k);
          const Vec3 pu{a, o[1] + 1 + delta, 0.25}, pv{b, o[1] - 1, 0.25};
          const IVec3 f{0, 1, 0};
          RVec3 q;
          ASSERT_TRUE(edge_plane_point(pu, pv, o, f, false, q));
          const Vec3 want = to_double(q);
          Vec3 got;
          if (detail::round_edge_plane(pu.data(), pv.data(), o.data(), f, got.data())) {
            EXPECT_EQ(bits(got), bits(want)) << "edge, a " << a << " k " << k;
            ++decided;
          } else {
            EXPECT_GE(k, 5) << "edge, a " << a << " k " << k << ": declined far from the boundary";
            ++declined;
          }
          // The plane of (pu, pv, pu + e_z) meets the line through o along
          // x at the same point.
          const Vec3 pc{pu[0], pu[1], pu[2] + 1};
          const IVec3 d{1, 0, 0};
          const Vec3 lo{0, o[1], 0.25};
          ASSERT_TRUE(line_plane_point(pu, pv, pc, lo, d, false, q));
          const Vec3 want_line = to_double(q);
          if (detail::round_line_plane(pu.data(), pv.data(), pc.data(), lo.data(), d, got.data())) {
            EXPECT_EQ(bits(got), bits(want_line)) << "line, a " << a << " k " << k;
            ++decided;
          } else {
            EXPECT_GE(k, 5) << "line, a " << a << " k " << k << ": declined far from the boundary";
            ++declined;
          }
        }
      }
    }
  }
  EXPECT_GT(decided, 0u);
  EXPECT_GT(declined, 0u);  // the exact ties at least
  // Coordinates known without arithmetic (edge in a coordinate plane, plane
  // or line along an axis) that are −0.0 in the input: +0.0, as rounded.
  const Vec3 pu{-0.0, 1.5, 0.25}, pv{0.0, -0.5, 0.75}, o{0.0, -0.0, 0.0};
  RVec3 q;
  Vec3 got;
  ASSERT_TRUE(edge_plane_point(pu, pv, o, IVec3{0, 1, 0}, false, q));
  ASSERT_TRUE(detail::round_edge_plane(pu.data(), pv.data(), o.data(), IVec3{0, 1, 0}, got.data()));
  EXPECT_EQ(bits(got), bits(to_double(q)));
  const Vec3 pc{1.0, 1.5, 3.0};
  ASSERT_TRUE(line_plane_point(pu, pv, pc, o, IVec3{1, 0, 0}, false, q));
  ASSERT_TRUE(detail::round_line_plane(pu.data(), pv.data(), pc.data(), o.data(), IVec3{1, 0, 0}, got.data()));
  EXPECT_EQ(bits(got), bits(to_double(q)));
}

// Random edges across planes, random triangles and lines: where the
// extended stage decides, it gives the nearest double, and it decides
// most of the time (random triangles and lines are often ill-conditioned).
TEST(Remesh, ExtendedPrecisionRoundingIsNearestOnRandomPoints) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> coord(-3, 3);
  std::uniform_int_distribution<std::int64_t> form(-40, 40);
  std::size_t tried = 0, decided = 0;
  for (int n = 0; n < 4000; ++n) {
    const Vec3 o{coord(rng) * 0.1, coord(rng) * 0.1, coord(rng) * 0.1};
    const Vec3 pu{coord(rng), coord(rng), coord(rng)}, pv{coord(rng), coord(rng), coord(rng)}, pc{coord(rng), coord(rng), coord(rng)};
    const IVec3 f{form(rng), form(rng), form(rng)};
    RVec3 q;
    Vec3 got;
    const double fu = vec::dot(pu, f) - vec::dot(o, f), fv = vec::dot(pv, f) - vec::dot(o, f);  // selection only: edges across the plane
    if ((fu > 0) != (fv > 0) && edge_plane_point(pu, pv, o, f, false, q)) {
      ++tried;
      if (detail::round_edge_plane(pu.data(), pv.data(), o.data(), f, got.data())) {
        ++decided;
        EXPECT_EQ(bits(got), bits(to_double(q))) << "edge " << n;
      }
    }
    if (line_plane_point(pu, pv, pc, o, f, false, q)) {
      ++tried;
      if (detail::round_line_plane(pu.data(), pv.data(), pc.data(), o.data(), f, got.data())) {
        ++decided;
        EXPECT_EQ(bits(got), bits(to_double(q))) << "line " << n;
      }
    }
  }
  EXPECT_GT(tried, 4000u);
  EXPECT_GT(decided * 100, tried * 80);
}

// Vertex locations (RemeshOptions::locate_vertices): the model with them is
// the model of every triangle descending from the roots, on the limit-case
// families (vertices on faces, on rays, at the apex, ulps off...), in
// uniform and adaptive trees, cube and octahedron roots, all three paths.
TEST(Remesh, LocatedVerticesGiveTheModelOfTheFullDescent) {
  std::size_t located = 0, triangles = 0;
  for (RootKind roots : {RootKind::cube, RootKind::octahedron}) {
    LimitCaseOptions lo;
    lo.roots = roots;
    lo.triangles = 60;
    for (const LimitCase& c : limit_cases(lo)) {
      for (Arithmetic a : {Arithmetic::fast, Arithmetic::filtered, Arithmetic::exact}) {
        for (bool adaptive : {false, true}) {
          if (adaptive && a == Arithmetic::exact) continue;  // slow; the filtered path is its equal
          RemeshOptions o;
          o.tree = c.tree;
          o.tree.depth = 3;
          o.tree.adaptive = adaptive;
          o.tree.max_triangles = 8;
          o.tree.max_depth = 5;
          o.arithmetic = a;
          o.exact_coordinates = a != Arithmetic::fast;
          const std::string what = c.name + " " + arithmetic_name(a) + (adaptive ? " adaptive" : " uniform") +
                                   (roots == RootKind::cube ? " cube" : " octahedron");
          // (The fast path's inconsistent signs may make a piece that the
          // T-junction pass cannot triangulate: then with and without alike.)
          auto run_or_error = [&](Model& m) {
            try {
              m = remesh(c.mesh, o);
              return std::string();
            } catch (const std::exception& e) {
              return std::string(e.what());
            }
          };
          Model with, without;
          const std::string error = run_or_error(with);
          o.locate_vertices = false;
          EXPECT_EQ(error, run_or_error(without)) << what;
          if (!error.empty()) {
            EXPECT_EQ(a, Arithmetic::fast) << what << ": " << error;
            continue;
          }
          EXPECT_EQ(compare_models(with, without), "") << what;
          EXPECT_EQ(with.points, without.points) << what;
          EXPECT_EQ(with.stats.pieces, without.stats.pieces) << what;
          EXPECT_EQ(without.stats.located_triangles, 0u) << what;
          located += with.stats.located_triangles;
          triangles += c.mesh.triangles.size();
        }
      }
    }
  }
  // The shortcut is taken, and not by every triangle (these families put
  // vertices on tree planes on purpose).
  EXPECT_GT(located, 0u);
  EXPECT_LT(located, triangles);
}

// A triangle whose vertices lie strictly inside one leaf is emitted whole
// from their locations; with one vertex exactly on a face of that leaf (a
// split plane of its parent) it is not whole there, and the located descent
// classifies it as the full one does.
TEST(Remesh, TriangleIsEmittedWholeOnlyWhenItsVerticesAreStrictlyInsideOneLeaf) {
  const NodeKey leaf = child_key(child_key(root_key(5), 1), 2);
  const Cone L = child_cone(child_cone(root_cones(RootKind::cube)[5], 1), 2);
  auto at = [&](double wa, double wb, double wc) {  // dyadic: exact in double
    Vec3 p;
    for (int i = 0; i < 3; ++i) p[i] = (wa * L.ray[0][i] + wb * L.ray[1][i] + wc * L.ray[2][i]) / 8;
    return p;
  };
  RemeshOptions o;
  o.tree.apex_mode = ApexMode::point;
  o.tree.depth = 3;
  for (Arithmetic a : {Arithmetic::fast, Arithmetic::filtered, Arithmetic::exact}) {
    o.arithmetic = a;
    o.exact_coordinates = a != Arithmetic::fast;
    o.locate_vertices = true;
    Mesh inside;
    inside.points = {at(6, 1, 1), at(1, 6, 1), at(1, 1, 6)};
    inside.triangles = {{0, 1, 2}};
    const Model m = remesh(inside, o);
    EXPECT_EQ(m.stats.located_triangles, 1u) << arithmetic_name(a);
    ASSERT_EQ(m.triangles.size(), 1u) << arithmetic_name(a);
    EXPECT_EQ(m.node[0], leaf);
    EXPECT_EQ(m.kase[0], static_cast<std::int32_t>(Case::whole));
    if (a != Arithmetic::fast) {
      EXPECT_TRUE(verify(m, inside).ok());
    }

    Mesh on_face = inside;
    on_face.points[2] = at(4, 4, 0);  // on the face opposite ray c
    const Model f = remesh(on_face, o);
    o.locate_vertices = false;
    EXPECT_EQ(compare_models(f, remesh(on_face, o)), "") << arithmetic_name(a);
    ASSERT_EQ(f.triangles.size(), 1u) << arithmetic_name(a);
    EXPECT_EQ(f.node[0], leaf);
    // Whole in L (its three input vertices, uncut), and touching the leaf
    // across that face: the piece a shortcut taking the vertex as strictly
    // inside would miss.
    EXPECT_EQ(f.kase[0], static_cast<std::int32_t>(Case::whole)) << arithmetic_name(a);
    EXPECT_EQ(f.stats.cases[static_cast<int>(Case::rejected_touch)], 1u) << arithmetic_name(a);
    if (a != Arithmetic::fast) {
      EXPECT_TRUE(verify(f, on_face).ok());
    }
  }
}
