// Updates (issue 11): an updated model equals the rebuild in the same tree,
// after every step of long random edit sequences, and passes the verifier.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/io/model_io.h"
#include "tetratree/remesh/remesh.h"
#include "tetratree/study/limit_cases.h"
#include "tetratree/update/canonical.h"
#include "tetratree/update/update.h"
#include "test_support.h"

namespace tetratree {
namespace {

Model rebuild(const Mesh& mesh, const Tree& tree) {
  RemeshOptions o;
  o.given_tree = tree;
  return remesh(mesh, o);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Random edits, a fifth of them moving a vertex exactly onto a cone face, a
// ray or the apex of the tree (whose apex is dyadic, so the points are exact).
class EditMaker {
 public:
  // set_faces: also give existing triangles new corners (set_face edits, as
  // `--new-input` makes them).
  EditMaker(const Tree& tree, double scale, std::uint64_t seed, bool set_faces = false)
      : tree_(tree), leaves_(tree.leaves()), rng_(seed), set_faces_(set_faces) {
    scale_ = std::exp2(std::round(std::log2(scale)));
  }

  Edits next(const Mesh& m, int count) {
    Edits e;
    e.file = "random";
    std::size_t nv = m.points.size(), nf = m.triangles.size();
    for (int i = 0; i < count; ++i) {
      Edit ed;
      const int what = pick(20);
      if (set_faces_ && pick(8) == 0) {  // new corners for a triangle of the mesh
        ed.kind = Edit::Kind::set_face;
        ed.index = live_face(m, m.triangles.size());
        const Tri& t = m.triangles[ed.index];
        ed.corners = {t[1], t[0], static_cast<std::uint32_t>(pick(nv))};
        if (is_removed(ed.corners)) ed.corners[2] = (ed.corners[0] + 1) % static_cast<std::uint32_t>(nv);
      } else if (what < 9) {  // jitter a vertex
        ed.kind = Edit::Kind::move_vertex;
        ed.index = static_cast<std::uint32_t>(pick(nv));
        ed.point = m.points[ed.index];
        for (auto& x : ed.point) x += scale_ * (std::uniform_real_distribution<double>(-0.05, 0.05)(rng_));
      } else if (what < 13) {  // onto a face, a ray or the apex
        ed.kind = Edit::Kind::move_vertex;
        ed.index = static_cast<std::uint32_t>(pick(nv));
        ed.point = limit_point();
      } else if (what < 15) {  // a new vertex and a triangle on an edge of an existing one
        const std::uint32_t f = live_face(m, nf);
        Edit a;
        a.kind = Edit::Kind::add_vertex;
        a.point = pick(2) ? limit_point() : m.points[m.triangles[f][0]];
        if (!pick(2))
          for (auto& x : a.point) x += scale_ * 0.125;
        e.list.push_back(a);
        ed.kind = Edit::Kind::add_face;
        ed.corners = {m.triangles[f][1], m.triangles[f][0], static_cast<std::uint32_t>(nv++)};
        ++nf;
      } else if (what < 17) {  // a triangle between existing vertices
        ed.kind = Edit::Kind::add_face;
        ed.corners = {static_cast<std::uint32_t>(pick(nv)), static_cast<std::uint32_t>(pick(nv)),
                      static_cast<std::uint32_t>(pick(nv))};
        if (is_removed(ed.corners)) ed.corners[0] = (ed.corners[1] + 1) % static_cast<std::uint32_t>(nv);
        ++nf;
      } else {
        ed.kind = Edit::Kind::remove_face;
        ed.index = live_face(m, nf);
        if (ed.index >= m.triangles.size()) continue;  // only faces the mesh had before this batch
        removed_.push_back(ed.index);
      }
      e.list.push_back(ed);
    }
    return e;
  }

 private:
  std::size_t pick(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
  std::uint32_t live_face(const Mesh& m, std::size_t nf) {
    for (;;) {
      const auto f = static_cast<std::uint32_t>(pick(std::min(nf, m.triangles.size())));
      if (!is_removed(m.triangles[f]) && std::find(removed_.begin(), removed_.end(), f) == removed_.end()) return f;
    }
  }
  Vec3 limit_point() {
    const Vec3& o = tree_.apex();
    const Cone c = tree_.cone(leaves_[pick(leaves_.size())]);
    const double s = scale_ * static_cast<double>(1 + pick(8)) / 8, t = scale_ * static_cast<double>(1 + pick(8)) / 8;
    const int kind = static_cast<int>(pick(3));
    const std::size_t i = pick(3), j = (i + 1) % 3;
    Vec3 p = o;
    for (int k = 0; k < 3; ++k) {
      if (kind >= 1) p[k] += s * c.ray[i][k];
      if (kind == 2) p[k] += t * c.ray[j][k];
    }
    return p;
  }
  const Tree& tree_;
  std::vector<NodeKey> leaves_;
  std::mt19937_64 rng_;
  double scale_ = 1;
  bool set_faces_ = false;
  std::vector<std::uint32_t> removed_;  // this batch
 public:
  void new_batch() { removed_.clear(); }
};

// Applies random batches of 1–5 edits until at least `min_edits` were made;
// after each batch the update must be the rebuild, and every `verify_every`
// batches (and after the last) it must pass the verifier. Returns the number
// of edits.
std::size_t run_sequence(Mesh mesh, const Tree& tree, std::size_t min_edits, std::uint64_t seed, int verify_every) {
  const auto box = bounding_box(mesh);
  double extent = 0;
  for (int k = 0; k < 3; ++k) extent = std::max(extent, box[1][k] - box[0][k]);
  EditMaker maker(tree, extent / 2, seed);
  Model model = rebuild(mesh, tree);
  std::size_t edits = 0;
  for (int step = 0; edits < min_edits; ++step) {
    maker.new_batch();
    const Edits e = maker.next(mesh, 1 + step % 5);
    edits += e.list.size();
    UpdateStats st;
    Mesh edited;
    Model updated;
    if (step % 2 == 0) {
      updated = update(model, mesh, e, &st, &edited);
    } else {  // in place, what the CLI and an interactive loop use
      update_in_place(model, mesh, e, &st, &edited);
      updated = std::move(model);
    }
    const Model full = rebuild(edited, tree);
    const std::string diff = same_model(updated, full);
    EXPECT_EQ(diff, "") << "step " << step;
    if (!diff.empty()) return edits;
    EXPECT_EQ(st.kept_triangles + st.resplit_triangles, edited.triangles.size());
    EXPECT_EQ(updated.triangles.size(), full.triangles.size());
    if (step % verify_every == 0 || edits >= min_edits) {
      const VerifyReport rep = test::verify_result(updated, edited);
      EXPECT_TRUE(rep.ok()) << "step " << step << "\n" << rep.text();
      if (!rep.ok()) return edits;
    }
    mesh = std::move(edited);
    model = std::move(updated);
  }
  return edits;
}

// A dyadic apex near the bounding-box centre, so that limit points are exact.
TreeOptions dyadic_apex(const Mesh& mesh, const TreeOptions& base) {
  TreeOptions t = base;
  const Vec3 c = compute_apex(mesh, TreeOptions());
  t.apex_mode = ApexMode::point;
  for (int k = 0; k < 3; ++k) t.apex_point[k] = std::round(c[k] * 64) / 64;
  return t;
}

TEST(UpdateEdits, ParsesEveryKindAndSkipsComments) {
  const Edits e = parse_edits("# comment\nv 3 1.5 -2 +0.1\n\na 0 0 1e-3\nf 0 1 2   # trailing\nr 7\n", "e.txt");
  ASSERT_EQ(e.list.size(), 4u);
  EXPECT_EQ(e.list[0].kind, Edit::Kind::move_vertex);
  EXPECT_EQ(e.list[0].index, 3u);
  EXPECT_EQ(e.list[0].point[2], 0.1);  // the nearest double, as the mesh readers read it
  EXPECT_EQ(e.list[0].line, 2u);
  EXPECT_EQ(e.list[1].kind, Edit::Kind::add_vertex);
  EXPECT_EQ(e.list[2].corners, (Tri{0, 1, 2}));
  EXPECT_EQ(e.list[3].kind, Edit::Kind::remove_face);
  EXPECT_EQ(e.list[3].line, 6u);
}

TEST(UpdateEdits, SyntaxErrorsNameFileAndLine) {
  EXPECT_EQ(error_of([] { parse_edits("v 1 0 0 0\nx 1\n", "e.txt"); }), "e.txt: line 2: unknown edit 'x' (expected v, a, f or r)");
  EXPECT_EQ(error_of([] { parse_edits("v 1 0 0\n", "e.txt"); }), "e.txt: line 1: 'v' takes 4 values, not 3");
  EXPECT_EQ(error_of([] { parse_edits("a 0 nan 0\n", "e.txt"); }), "e.txt: line 1: non-finite coordinate 'nan'");
  EXPECT_EQ(error_of([] { parse_edits("a 0 1e999 0\n", "e.txt"); }), "e.txt: line 1: non-finite coordinate '1e999'");
  EXPECT_EQ(error_of([] { parse_edits("r -1\n", "e.txt"); }), "e.txt: line 1: '-1' is not an index (a non-negative integer)");
  EXPECT_EQ(error_of([] { parse_edits("f 0 1 x\n", "e.txt"); }), "e.txt: line 1: 'x' is not an index (a non-negative integer)");
}

TEST(UpdateEdits, ApplyChecksIndicesAndRemovals) {
  const Mesh m = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 1, 2}, {0, 3, 1}});
  EXPECT_EQ(error_of([&] { apply(m, parse_edits("v 4 0 0 0\n", "e")); }), "e: line 1: vertex 4 does not exist (the mesh has 4 vertices)");
  EXPECT_EQ(error_of([&] { apply(m, parse_edits("a 1 1 1\nf 0 4 5\n", "e")); }), "e: line 2: vertex 5 does not exist (the mesh has 5 vertices)");
  EXPECT_EQ(error_of([&] { apply(m, parse_edits("r 2\n", "e")); }), "e: line 1: triangle 2 does not exist (the mesh has 2 triangles)");
  EXPECT_EQ(error_of([&] { apply(m, parse_edits("r 1\n\nr 1\n", "e")); }), "e: line 3: triangle 1 is already removed");
  EXPECT_EQ(error_of([&] { apply(m, parse_edits("f 2 2 2\n", "e")); }), "e: line 1: a triangle needs corners that are not all one vertex");
  const Mesh e = apply(m, parse_edits("a 1 1 1\nf 1 2 4\nr 0\nv 3 0 0 2\n", "e"));
  ASSERT_EQ(e.points.size(), 5u);
  ASSERT_EQ(e.triangles.size(), 3u);
  EXPECT_EQ(e.triangles[0], (Tri{0, 0, 0}));  // tombstone
  EXPECT_TRUE(is_removed(e.triangles[0]));
  EXPECT_EQ(e.triangles[2], (Tri{1, 2, 4}));
  EXPECT_EQ(e.points[3], (Vec3{0, 0, 2}));
  EXPECT_EQ(e.source_face.size(), 3u);
}

TEST(UpdateEdits, DiffOfWholeMeshes) {
  const Mesh m = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 1, 2}, {0, 3, 1}});
  Mesh n = m;
  n.points[2] = {0, 2, 0};
  n.triangles[1] = {0, 1, 3};
  const Edits e = diff_meshes(m, n, "new.off");
  ASSERT_EQ(e.list.size(), 2u);
  EXPECT_EQ(e.list[0].kind, Edit::Kind::move_vertex);
  EXPECT_EQ(e.list[1].kind, Edit::Kind::set_face);
  Mesh fewer = m;
  fewer.points.pop_back();
  EXPECT_EQ(error_of([&] { diff_meshes(m, fewer, "new.off"); }), "new.off: has 3 vertices, the old mesh 4");
  fewer = m;
  fewer.triangles.pop_back();
  EXPECT_EQ(error_of([&] { diff_meshes(m, fewer, "new.off"); }), "new.off: has 1 triangles, the old mesh 2");
}

TEST(Update, RefusesAModelOfAnotherMesh) {
  const Mesh m = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
  Mesh other = m;
  other.points[0][0] += 1;
  const Model model = test::run(m, Arithmetic::filtered, 2);
  EXPECT_EQ(error_of([&] { update(model, other, parse_edits("v 0 0 0 0\n", "e")); }),
            "e: the model was not made from the old mesh (its input fingerprint differs)");
}

TEST(Update, KeepsWhatIsNotTouched) {
  const Mesh m = read_mesh(test::repo_mesh_dir() + "/sphere966.off");
  const Tree tree = build_tree(m, dyadic_apex(m, [] { TreeOptions t; t.depth = 3; return t; }()));
  const Model model = rebuild(m, tree);
  Edits e = parse_edits("v 5 0.1 0.2 0.3\n", "e");
  UpdateStats st;
  Mesh edited;
  const Model u = update(model, m, e, &st, &edited);
  EXPECT_EQ(same_model(u, rebuild(edited, tree)), "");
  std::size_t incident = 0;
  for (const Tri& t : m.triangles) incident += t[0] == 5 || t[1] == 5 || t[2] == 5;
  EXPECT_EQ(st.moved_vertices, 1u);
  EXPECT_EQ(st.resplit_triangles, incident);
  EXPECT_EQ(st.engine_triangles, incident);
  EXPECT_EQ(st.kept_triangles, m.triangles.size() - incident);
  EXPECT_GT(st.kept_output_triangles, model.triangles.size() - 20 * incident);
  // An empty edit keeps everything.
  const Model same = update(model, m, Edits{}, &st);
  EXPECT_EQ(st.resplit_triangles, 0u);
  EXPECT_EQ(same_model(same, model), "");
}

TEST(Update, RemovedFaceTombstoneMatchesRebuildOfWrittenMesh) {
  const Mesh m = read_mesh(test::repo_mesh_dir() + "/mesh_with_border.off");
  const Tree tree = build_tree(m, dyadic_apex(m, [] { TreeOptions t; t.depth = 2; return t; }()));
  const Model model = rebuild(m, tree);
  Mesh edited;
  const Model u = update(model, m, parse_edits("r 10\nr 11\n", "e"), nullptr, &edited);
  // The edited mesh written with its tombstones reads back as the same mesh.
  const std::string path = test::scratch_dir("update_tombstone") + "/edited.off";
  write_off(path, edited.points, edited.triangles);
  const Mesh back = read_mesh(path);
  EXPECT_EQ(back.triangles, edited.triangles);
  EXPECT_EQ(same_model(u, rebuild(back, tree)), "");
  for (std::uint32_t s : u.source) EXPECT_TRUE(s != 10 && s != 11);
  EXPECT_TRUE(test::verify_result(u, edited).ok());
}

struct Config {
  const char* mesh;
  int depth;
  bool adaptive;
};

Tree shared_tree(const Mesh& m, const Config& c) {
  TreeOptions t;
  t.depth = c.depth;
  t.adaptive = c.adaptive;
  t.max_triangles = 16;
  t.max_depth = 5;
  return build_tree(m, dyadic_apex(m, t));
}

TEST(Update, RandomSequencesOnASharedMeshEqualRebuild) {
  if (test::shared_mesh_dir().empty()) GTEST_SKIP() << "no shared meshes";
  for (const Config& c : {Config{"sphere966.off", 2, false}, Config{"mesh_with_border.off", 0, true}}) {
    SCOPED_TRACE(std::string(c.mesh) + (c.adaptive ? " adaptive" : " depth " + std::to_string(c.depth)));
    const Mesh m = read_mesh(test::shared_mesh_dir() + "/" + c.mesh);
    EXPECT_GE(run_sequence(m, shared_tree(m, c), 100, 7, 10), 100u);
  }
}

TEST(Update, BothFingerprintsInOnePassEqualEachAlone) {
  Mesh a = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 1, 2}, {0, 3, 1}}), b = a;
  b.points.push_back({0.25, 0.5, 0.75});
  b.triangles.push_back({0, 1, 4});
  b.triangles.push_back({1, 2, 4});
  for (const auto& [x, y] : {std::pair<const Mesh*, const Mesh*>{&a, &b}, {&b, &a}, {&a, &a}}) {
    const auto [fx, fy] = fingerprints(*x, *y);
    EXPECT_EQ(fx, fingerprint(*x));
    EXPECT_EQ(fy, fingerprint(*y));
  }
  EXPECT_NE(fingerprint(a), fingerprint(b));
}

TEST(Update, RandomSequencesOnLimitCasesEqualRebuild) {
  LimitCaseOptions lo;
  lo.triangles = 40;
  for (const char* name : {"vertices_on_rays", "triangles_through_apex", "triangles_in_face_planes"}) {
    SCOPED_TRACE(name);
    const LimitCase lc = limit_case(name, lo);
    TreeOptions t = lc.tree;
    t.depth = 3;
    EXPECT_GE(run_sequence(lc.mesh, build_tree(lc.mesh, t), 100, 11, 10), 100u);
    t.adaptive = true;
    t.max_triangles = 8;
    t.max_depth = 4;
    EXPECT_GE(run_sequence(lc.mesh, build_tree(lc.mesh, t), 100, 13, 10), 100u);
  }
}

// The long version (ctest label "slow"): more meshes and depths, every limit
// family, the verifier after every step.
TEST(UpdateSlow, RandomSequencesOnSharedMeshesEqualRebuild) {
  if (test::shared_mesh_dir().empty()) GTEST_SKIP() << "no shared meshes";
  for (const Config& c : {Config{"sphere966.off", 3, false}, Config{"mesh_with_border.off", 2, false},
                          Config{"cube-meshed.off", 3, false}, Config{"elephant.off", 4, false},
                          Config{"sphere966.off", 0, true}, Config{"mesh_with_border.off", 0, true}}) {
    SCOPED_TRACE(std::string(c.mesh) + (c.adaptive ? " adaptive" : " depth " + std::to_string(c.depth)));
    const Mesh m = read_mesh(test::shared_mesh_dir() + "/" + c.mesh);
    EXPECT_GE(run_sequence(m, shared_tree(m, c), 120, 7, 1), 120u);
  }
}

// One test per limit-case family (they run in parallel under ctest -j).
class UpdateSlowFamily : public ::testing::TestWithParam<std::string> {};
TEST_P(UpdateSlowFamily, RandomSequencesEqualRebuild) {
  LimitCaseOptions lo;
  lo.triangles = 120;
  const LimitCase lc = limit_case(GetParam(), lo);
  TreeOptions t = lc.tree;
  t.depth = 3;
  EXPECT_GE(run_sequence(lc.mesh, build_tree(lc.mesh, t), 120, 11, 1), 120u);
  t.adaptive = true;
  t.max_triangles = 8;
  t.max_depth = 4;
  EXPECT_GE(run_sequence(lc.mesh, build_tree(lc.mesh, t), 120, 13, 1), 120u);
}
INSTANTIATE_TEST_SUITE_P(LimitCases, UpdateSlowFamily, ::testing::ValuesIn(limit_case_names()),
                         [](const auto& info) { return info.param; });

// The session (UpdateSession): the same random sequences plus set_face
// edits, one session over the whole sequence. After every step its model is
// the one-shot update_in_place's (same places) and the rebuild's
// (same_model), its fingerprint is its mesh's; the verifier every
// `verify_every` steps and at the end.
void run_session(const Mesh& start, const Tree& tree, std::size_t min_edits, std::uint64_t seed, int verify_every) {
  const auto box = bounding_box(start);
  double extent = 0;
  for (int k = 0; k < 3; ++k) extent = std::max(extent, box[1][k] - box[0][k]);
  EditMaker maker(tree, extent / 2, seed, true);
  UpdateSession session(rebuild(start, tree), start);
  Model one_shot = session.model();
  Mesh mesh = start;
  std::size_t edits = 0;
  for (int step = 0; edits < min_edits; ++step) {
    maker.new_batch();
    const Edits e = maker.next(mesh, 1 + step % 5);
    edits += e.list.size();
    UpdateStats st, st1;
    session.update(e, &st);
    Mesh edited;
    update_in_place(one_shot, mesh, e, &st1, &edited);
    mesh = std::move(edited);
    ASSERT_EQ(session.mesh().points, mesh.points) << "step " << step;
    ASSERT_EQ(session.mesh().triangles, mesh.triangles) << "step " << step;
    EXPECT_EQ(st.resplit_triangles, st1.resplit_triangles) << "step " << step;
    EXPECT_EQ(st.engine_triangles, st1.engine_triangles) << "step " << step;
    EXPECT_EQ(st.seconds_fingerprint, 0.0);
    const Model& m = session.model();
    EXPECT_EQ(m.input, fingerprint(session.mesh())) << "step " << step;
    // The same places as the one-shot update.
    ASSERT_EQ(m.triangles, one_shot.triangles) << "step " << step;
    ASSERT_EQ(m.source, one_shot.source) << "step " << step;
    ASSERT_EQ(m.node, one_shot.node) << "step " << step;
    ASSERT_EQ(m.new_vertices, one_shot.new_vertices) << "step " << step;
    ASSERT_EQ(m.points, one_shot.points) << "step " << step;
    const std::string diff = same_model(m, rebuild(session.mesh(), tree));
    ASSERT_EQ(diff, "") << "step " << step;
    if (step % verify_every == 0 || edits >= min_edits) {
      const VerifyReport rep = test::verify_result(m, session.mesh());
      ASSERT_TRUE(rep.ok()) << "step " << step << "\n" << rep.text();
    }
  }
  EXPECT_GE(edits, min_edits);
}

TEST(UpdateSession, RandomSequencesOnASharedMeshEqualRebuild) {
  if (test::shared_mesh_dir().empty()) GTEST_SKIP() << "no shared meshes";
  for (const Config& c : {Config{"sphere966.off", 2, false}, Config{"mesh_with_border.off", 0, true}}) {
    SCOPED_TRACE(std::string(c.mesh) + (c.adaptive ? " adaptive" : " depth " + std::to_string(c.depth)));
    const Mesh m = read_mesh(test::shared_mesh_dir() + "/" + c.mesh);
    run_session(m, shared_tree(m, c), 120, 17, 10);
  }
}

// A limit case's session in its own tree at depth 3, then in an adaptive
// tree (8 triangles per leaf, depth 4), each with its own seed.
void run_session_uniform_and_adaptive(const LimitCase& lc, std::size_t steps, std::uint64_t seed_uniform,
                                      std::uint64_t seed_adaptive) {
  TreeOptions t = lc.tree;
  t.depth = 3;
  run_session(lc.mesh, build_tree(lc.mesh, t), steps, seed_uniform, 10);
  t.adaptive = true;
  t.max_triangles = 8;
  t.max_depth = 4;
  run_session(lc.mesh, build_tree(lc.mesh, t), steps, seed_adaptive, 10);
}

TEST(UpdateSession, RandomSequencesOnLimitCasesEqualRebuild) {
  LimitCaseOptions lo;
  lo.triangles = 40;
  for (const char* name : {"vertices_on_rays", "triangles_in_face_planes"}) {
    SCOPED_TRACE(name);
    run_session_uniform_and_adaptive(limit_case(name, lo), 110, 19, 23);
  }
}

TEST(UpdateSession, RefusedEditsLeaveTheSessionUnchanged) {
  const Mesh m = read_mesh(test::repo_mesh_dir() + "/sphere966.off");
  const Tree tree = build_tree(m, dyadic_apex(m, [] { TreeOptions t; t.depth = 3; return t; }()));
  Mesh other = m;
  other.points[0][0] += 1;
  EXPECT_EQ(error_of([&] { UpdateSession(rebuild(m, tree), other); }),
            "mesh: the model was not made from this mesh (its input fingerprint differs)");
  UpdateSession s(rebuild(m, tree), m);
  s.update(parse_edits("v 5 0.1 0.2 0.3\nr 7\na 0 0 0.5\nf 1 2 926\n", "e"));
  const Mesh before = s.mesh();
  const Model kept = s.model();
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"v 0 0 0 0\nv 927 0 0 0\n", "e: line 2: vertex 927 does not exist (the mesh has 927 vertices)"},
      {"r 5\nr 5\n", "e: line 2: triangle 5 is already removed"},
      {"r 7\n", "e: line 1: triangle 7 is already removed"},
      {"a 1 1 1\nf 0 1 927\nr 1850\n", "e: line 3: triangle 1850 does not exist (the mesh has 1850 triangles)"},
      {"f 3 4 5\nr 1849\nr 1849\n", "e: line 3: triangle 1849 is already removed"},
      {"f 3 3 3\n", "e: line 1: a triangle needs corners that are not all one vertex"},
  };
  for (const auto& [text, message] : bad) {
    const std::string& edits = text;  // (a structured binding cannot be captured in C++17)
    EXPECT_EQ(error_of([&] { s.update(parse_edits(edits, "e")); }), message) << text;
    EXPECT_EQ(s.mesh().points, before.points) << text;
    EXPECT_EQ(s.mesh().triangles, before.triangles) << text;
    EXPECT_EQ(s.mesh().source_face, before.source_face) << text;
    EXPECT_EQ(s.mesh().file_faces, before.file_faces) << text;
    EXPECT_EQ(s.model().triangles, kept.triangles) << text;
    EXPECT_EQ(s.model().input, kept.input) << text;
  }
  // Still usable: the next update equals the rebuild.
  s.update(parse_edits("v 6 0.2 0.1 0.3\nr 5\nf 926 3 4\n", "e"));
  EXPECT_EQ(same_model(s.model(), rebuild(s.mesh(), tree)), "");
  EXPECT_TRUE(test::verify_result(s.model(), s.mesh()).ok());
  EXPECT_GT(s.index_bytes(), 4 * m.triangles.size());
  const Mesh last = s.mesh();
  const Model out = std::move(s).release();
  EXPECT_EQ(out.input, fingerprint(last));
}

// The session on every limit-case family (ctest label "slow").
class UpdateSlowSessionFamily : public ::testing::TestWithParam<std::string> {};
TEST_P(UpdateSlowSessionFamily, RandomSequencesEqualRebuild) {
  LimitCaseOptions lo;
  lo.triangles = 120;
  run_session_uniform_and_adaptive(limit_case(GetParam(), lo), 120, 29, 31);
}
INSTANTIATE_TEST_SUITE_P(LimitCases, UpdateSlowSessionFamily, ::testing::ValuesIn(limit_case_names()),
                         [](const auto& info) { return info.param; });

TEST(UpdateCli, UpdatesAModelFileAndEqualsRemeshTree) {
  const std::string dir = test::scratch_dir("update_cli");
  const std::string in = test::repo_mesh_dir() + "/sphere966.off";
  ASSERT_EQ(test::run_cli({"remesh", in, "--depth", "3", "--exact-out", dir + "/m.ttx"}).status, 0);
  const std::string edits = test::write_scratch("update_cli_edits.txt", "v 0 0.25 0.5 0.125\nr 3\na 0 0 0\nf 1 2 926\n");
  const auto r = test::run_cli({"update", dir + "/m.ttx", "--input", in, "--edits", edits, "-o", dir + "/u.ply",
                                "--exact-out", dir + "/u.ttx", "--stats", dir + "/u.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("input triangles re-split"), std::string::npos);
  EXPECT_NE(read_text_file(dir + "/u.json").find("\"resplit_triangles\""), std::string::npos);
  // The edited mesh, written with its tombstone: remesh --tree and verify agree.
  const Mesh edited = apply(read_mesh(in), read_edits(edits));
  write_off(dir + "/edited.off", edited.points, edited.triangles);
  ASSERT_EQ(test::run_cli({"remesh", dir + "/edited.off", "--tree", dir + "/m.ttx", "--exact-out", dir + "/r.ttx"}).status, 0);
  EXPECT_EQ(same_model(read_model(dir + "/u.ttx"), read_model(dir + "/r.ttx")), "");
  const auto v = test::run_cli({"verify", dir + "/u.ttx", "--input", dir + "/edited.off"});
  EXPECT_EQ(v.status, 0) << v.out << v.err;
  // --new-input: the same moves found from a whole mesh.
  Mesh moved = read_mesh(in);
  moved.points[7] = {0.1, 0.2, 0.3};
  write_off(dir + "/moved.off", moved.points, moved.triangles);
  const auto n = test::run_cli({"update", dir + "/m.ttx", "--input", in, "--new-input", dir + "/moved.off", "--exact-out", dir + "/n.ttx"});
  ASSERT_EQ(n.status, 0) << n.err;
  ASSERT_EQ(test::run_cli({"remesh", dir + "/moved.off", "--tree", dir + "/m.ttx", "--exact-out", dir + "/nr.ttx"}).status, 0);
  EXPECT_EQ(same_model(read_model(dir + "/n.ttx"), read_model(dir + "/nr.ttx")), "");
}

TEST(UpdateCli, BadEditsAreOneLineAndWriteNothing) {
  const std::string dir = test::scratch_dir("update_cli_bad");
  const std::string in = test::repo_mesh_dir() + "/sphere966.off";
  const std::string other = test::repo_mesh_dir() + "/mesh_with_border.off";
  ASSERT_EQ(test::run_cli({"remesh", in, "--depth", "2", "--exact-out", dir + "/m.ttx"}).status, 0);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"v 0 0 0 0\nv 926 0 0 0\n", "line 2: vertex 926 does not exist (the mesh has 926 vertices)"},
      {"r 5\nr 5\n", "line 2: triangle 5 is already removed"},
      {"r 1848\n", "line 1: triangle 1848 does not exist (the mesh has 1848 triangles)"},
      {"a 0 inf 0\n", "line 1: non-finite coordinate 'inf'"},
      {"q 1\n", "line 1: unknown edit 'q' (expected v, a, f or r)"},
  };
  for (const auto& [text, message] : bad) {
    const std::string edits = test::write_scratch("update_cli_bad.txt", text);
    const auto r = test::run_cli({"update", dir + "/m.ttx", "--input", in, "--edits", edits, "-o", dir + "/u.ply",
                                  "--exact-out", dir + "/u.ttx", "--stats", dir + "/u.json"});
    EXPECT_EQ(r.status, 1) << text;
    EXPECT_EQ(r.err, "tetratree: " + edits + ": " + message + "\n");
  }
  const std::string ok = test::write_scratch("update_cli_ok.txt", "v 0 0 0 0\n");
  // A model of another mesh.
  auto r = test::run_cli({"update", dir + "/m.ttx", "--input", other, "--edits", ok, "-o", dir + "/u.ply"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.rfind("tetratree: " + dir + "/m.ttx: made from another mesh", 0), 0u) << r.err;
  // A new mesh with other counts.
  r = test::run_cli({"update", dir + "/m.ttx", "--input", in, "--new-input", other, "-o", dir + "/u.ply"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "tetratree: " + other + ": has 548 vertices, the old mesh 926\n");
  // Both or neither of --edits and --new-input: usage.
  EXPECT_EQ(test::run_cli({"update", dir + "/m.ttx", "--input", in}).status, 2);
  EXPECT_EQ(test::run_cli({"update", dir + "/m.ttx", "--input", in, "--edits", ok, "--new-input", in}).status, 2);
  for (const char* f : {"/u.ply", "/u.ttx", "/u.json"}) EXPECT_FALSE(std::filesystem::exists(dir + f)) << f;
}

}  // namespace
}  // namespace tetratree
