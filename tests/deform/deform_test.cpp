#include "tetratree/deform/deform.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "test_support.h"
#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/io/model_io.h"
#include "tetratree/numbers/vec.h"
#include "tetratree/remesh/remesh.h"
#include "tetratree/study/limit_cases.h"
#include "tetratree/tree/locate.h"

namespace tetratree {
namespace {

using test::run;

const RVec3 kZero{Rational(0), Rational(0), Rational(0)};

Mesh sphere() { return read_mesh(test::repo_mesh_dir() + "/sphere966.off"); }

Deformation affine(const AffineMap& a, const std::string& name = "affine") {
  Deformation d;
  d.kind = Deformation::Kind::affine;
  d.affine = a;
  d.name = name;
  return d;
}

Deformation field(FieldKind kind, double amount, const RVec3& axis = {Rational(0), Rational(0), Rational(1)}) {
  Deformation d;
  d.kind = Deformation::Kind::field;
  d.field.kind = kind;
  d.field.amount = amount;
  d.field.axis = axis;
  d.name = field_name(kind);
  return d;
}

// Every double point is the correct rounding of its exact point.
void expect_rounded(const Model& m) {
  ASSERT_EQ(m.points.size(), m.exact_points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i) ASSERT_EQ(m.points[i], to_double(m.exact_points[i])) << "vertex " << i;
}

// Independent of the library's per-vertex coordinates: P' = O' + [a' b' c'][a b c]^-1 (P − O)
// through the leaf of every triangle using the vertex and through every leaf
// whose closed cone holds the vertex (leaves_holding on the original tree).
void expect_leaves_agree(const Model& original, const Model& deformed) {
  const TreeRays rays = tree_rays(deformed.tree);
  const RayState s = current_state(deformed, rays);
  const RVec3 o = to_rational(original.tree.apex());
  auto image = [&](NodeKey leaf, std::uint32_t v) {
    const long li = rays.leaf_index(leaf);
    EXPECT_GE(li, 0);
    const auto& r = rays.leaf_rays[static_cast<std::size_t>(li)];
    const RVec3 a = to_rational(rays.ids[r[0]]), b = to_rational(rays.ids[r[1]]), c = to_rational(rays.ids[r[2]]);
    const Rational d = vec::dot(a, vec::cross(b, c));
    const RVec3 q = vec::sub(original.exact_points[v], o);
    const Rational al = vec::dot(q, vec::cross(b, c)) / d, be = vec::dot(a, vec::cross(q, c)) / d,
                   ga = vec::dot(a, vec::cross(b, q)) / d;
    RVec3 p = s.apex;
    for (int j = 0; j < 3; ++j) p[j] += al * s.rays[r[0]][j] + be * s.rays[r[1]][j] + ga * s.rays[r[2]][j];
    return p;
  };
  for (std::size_t t = 0; t < deformed.triangles.size(); ++t)
    for (std::uint32_t v : deformed.triangles[t])
      ASSERT_EQ(image(deformed.node[t], v), deformed.exact_points[v]) << "triangle " << t << " vertex " << v;
  std::size_t shared = 0;
  for (std::uint32_t v = 0; v < deformed.exact_points.size(); ++v) {
    const auto holders = leaves_holding(original.tree, vec::sub(original.exact_points[v], o));
    shared += holders.size() > 1;
    for (NodeKey leaf : holders)
      ASSERT_EQ(image(leaf, v), deformed.exact_points[v]) << "vertex " << v << " leaf " << key_to_string(leaf);
  }
  EXPECT_GT(shared, 0u) << "no vertex on a shared face or ray: the test proves nothing";
}

void expect_proved(const Model& m, const Mesh& input, const std::string& what) {
  const VerifyReport rep = verify_deformed(m, input);
  EXPECT_TRUE(rep.ok()) << what << "\n" << rep.text();
  for (const char* c : {"deformed_tree", "leaf_agreement", "deformed_in_cone", "deformed_non_degenerate"})
    EXPECT_EQ(rep.failures(c), 0u) << what << " " << c;
}

TEST(Deform, ParsesExactNumbers) {
  Rational r;
  ASSERT_TRUE(exact_from_string("0.1", r));
  EXPECT_EQ(r, Rational(1, 10));
  ASSERT_TRUE(exact_from_string("-2.5e-3", r));
  EXPECT_EQ(r, Rational(-1, 400));
  ASSERT_TRUE(exact_from_string("3/6", r));
  EXPECT_EQ(r, Rational(1, 2));
  ASSERT_TRUE(exact_from_string("12", r));
  EXPECT_EQ(r, Rational(12));
  for (const char* bad : {"", "inf", "nan", "1e", "1/0", ".", "1.2.3", "0x10"}) EXPECT_FALSE(exact_from_string(bad, r)) << bad;
}

TEST(Deform, RotationsAreExactlyOrthogonal) {
  double used = 0;
  const RVec3 axis{Rational(1), Rational(2), Rational(3)};
  const AffineMap r = rotation(axis, 37, kZero, &used);
  EXPECT_NEAR(used, 37, 1e-6);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(vec::dot(r.m[i], r.m[j]), Rational(i == j ? 1 : 0));
  EXPECT_EQ(r.det(), Rational(1));
  EXPECT_EQ(r.linear(axis), axis);
  const AffineMap back = rotation(axis, -37, kZero);
  const AffineMap id = compose(back, r);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(id.m[i][j], Rational(i == j ? 1 : 0));
  rotation(axis, 180, kZero, &used);
  EXPECT_DOUBLE_EQ(used, 180);
}

TEST(Deform, ListsTheRaysOfUniformTrees) {
  // Depth 1, cube: 6 face centres + 8 corners; no ray hangs.
  const TreeRays r1 = tree_rays(Tree::uniform(RootKind::cube, {0, 0, 0}, 1));
  EXPECT_EQ(r1.ids.size(), 14u);
  const TreeRays r3 = tree_rays(Tree::uniform(RootKind::octahedron, {0, 0, 0}, 3));
  EXPECT_EQ(r3.leaves.size(), 8u * 16u);
  EXPECT_EQ(r3.ids.size(), 66u);  // V = F/2 + 2 on a triangulated sphere
  for (bool h : r3.hanging) EXPECT_FALSE(h);
}

TEST(Deform, AffineImagesAreExactAndUndoBitForBit) {
  const Mesh mesh = sphere();
  const Model m = run(mesh, Arithmetic::filtered, 3);
  const RVec3 o = to_rational(m.tree.apex());
  AffineMap a = rotation({Rational(1), Rational(-2), Rational(2)}, 33, o);
  a = compose(scaling({Rational(3, 2), Rational(1), Rational(7, 10)}, o), a);
  a = compose(translation({Rational(1, 10), Rational(-3), Rational(5, 7)}), a);
  const Model d = deform(m, mesh, affine(a));
  ASSERT_TRUE(d.deformed.has_value());
  for (std::size_t i = 0; i < m.exact_points.size(); ++i) ASSERT_EQ(d.exact_points[i], a.apply(m.exact_points[i])) << i;
  expect_rounded(d);
  expect_leaves_agree(m, d);
  expect_proved(d, mesh, "affine");
  // The inverse map of each leaf gives the original back, bit for bit.
  EXPECT_EQ(pull_back(d, tree_rays(d.tree)), m.exact_points);
  // So does the inverse rotation (exactly orthogonal) applied as a deformation.
  const AffineMap r = rotation({Rational(0), Rational(0), Rational(1)}, 71, o);
  const Model there = deform(m, mesh, affine(r));
  const Model back = deform(there, mesh, affine(rotation({Rational(0), Rational(0), Rational(1)}, -71, o)));
  EXPECT_EQ(back.exact_points, m.exact_points);
  EXPECT_EQ(back.points, m.points);
  for (const auto& [id, v] : back.deformed->rays) EXPECT_EQ(v, to_rational(id));
}

TEST(Deform, FieldsKeepTheModelExact) {
  const Mesh mesh = sphere();
  const Model m = run(mesh, Arithmetic::filtered, 3);
  for (const Deformation& d : {field(FieldKind::twist, 60), field(FieldKind::taper, 0.3), field(FieldKind::bulge, 0.5),
                               [] {
                                 Deformation b = field(FieldKind::bend, 25, {Rational(0), Rational(1), Rational(0)});
                                 b.field.along = {Rational(0), Rational(0), Rational(1)};
                                 return b;
                               }()}) {
    const Model t = deform(m, mesh, d);
    expect_rounded(t);
    expect_leaves_agree(m, t);
    expect_proved(t, mesh, d.name);
  }
}

TEST(Deform, DoubleOnlyOutputIsTheCorrectRounding) {
  const Mesh mesh = sphere();
  const Model m = run(mesh, Arithmetic::filtered, 4);
  const Deformer df(m, mesh);
  const RayState s = apply(field(FieldKind::twist, 90), df.rays(), df.state());
  std::size_t fallbacks = 99;
  const auto dbl = df.double_points(s, &fallbacks);
  const auto ex = df.exact_points(s);
  ASSERT_EQ(dbl.size(), ex.size());
  for (std::size_t i = 0; i < ex.size(); ++i) ASSERT_EQ(dbl[i], to_double(ex[i])) << i;
  EXPECT_LT(fallbacks, ex.size() / 10);
  DeformOptions o;
  o.exact = false;
  EXPECT_TRUE(df.model(s, o).exact_points.empty());
}

TEST(Deform, ComposesExactly) {
  const Mesh mesh = sphere();
  const Model m = run(mesh, Arithmetic::filtered, 3);
  const RVec3 o = to_rational(m.tree.apex());
  const AffineMap a = rotation({Rational(0), Rational(1), Rational(0)}, 20, o);
  const AffineMap b = scaling({Rational(2), Rational(1, 3), Rational(1)}, o);
  const Model ab = deform(deform(m, mesh, affine(a)), mesh, affine(b));
  EXPECT_EQ(ab.exact_points, deform(m, mesh, affine(compose(b, a))).exact_points);
  // A field on a deformed model acts on its current rays.
  const Model tw = deform(ab, mesh, field(FieldKind::twist, 45, {Rational(1), Rational(1), Rational(0)}));
  expect_proved(tw, mesh, "rotate, scale, then twist");
  expect_rounded(tw);
  const TreeRays rays = tree_rays(m.tree);
  const RayState s = current_state(ab, rays);
  for (std::size_t i = 0; i < rays.ids.size(); ++i)
    EXPECT_EQ(tw.deformed->rays[i].second, field_image(field(FieldKind::twist, 45, {Rational(1), Rational(1), Rational(0)}).field, s.rays[i]));
}

TEST(Deform, RefusesReflectionsAndFolds) {
  const Mesh mesh = sphere();
  const Model m = run(mesh, Arithmetic::filtered, 2);
  AffineMap mirror;
  mirror.m[0][0] = Rational(-1);
  try {
    deform(m, mesh, affine(mirror, "mirror"));
    FAIL() << "a reflection was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("reflection"), std::string::npos) << e.what();
  }
  // One ray pulled through to the other side folds its leaves.
  Deformation d;
  d.kind = Deformation::Kind::rays;
  d.name = "rays";
  d.rays = {{{1, 0, 0}, {Rational(-1), Rational(0), Rational(0)}}};
  try {
    deform(m, mesh, d);
    FAIL() << "a fold was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("leaf r"), std::string::npos) << e.what();
  }
  // A strong twist folds too.
  EXPECT_THROW(deform(m, mesh, field(FieldKind::twist, 2000)), InputError);
}

TEST(Deform, CountsTurnsAroundARay) {
  // A branched double cover of the directions (azimuth doubled about the
  // diagonal (1,1,1)): every leaf keeps det > 0, but the star around the
  // diagonal turns twice. Rays rounded to dyadics, exactly.
  const Tree tree = Tree::uniform(RootKind::cube, {0, 0, 0}, 3);
  const TreeRays rays = tree_rays(tree);
  const Vec3 u{1 / std::sqrt(3.0), 1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
  const Vec3 e1{1 / std::sqrt(2.0), -1 / std::sqrt(2.0), 0};
  const Vec3 e2{u[1] * e1[2] - u[2] * e1[1], u[2] * e1[0] - u[0] * e1[2], u[0] * e1[1] - u[1] * e1[0]};
  RayState s;
  s.apex = kZero;
  for (const Vec3& id : rays.ids) {
    const double n = std::sqrt(vec::dot(id, id));
    const double z = vec::dot(id, u) / n, x = vec::dot(id, e1) / n, y = vec::dot(id, e2) / n;
    const double th = std::atan2(y, x) * 2, rho = std::hypot(x, y);
    Vec3 v;
    for (int k = 0; k < 3; ++k) v[k] = std::ldexp(std::round(std::ldexp(z * u[k] + rho * (std::cos(th) * e1[k] + std::sin(th) * e2[k]), 30)), -30);
    s.rays.push_back(to_rational(v));
  }
  try {
    check_valid(rays, s);
    FAIL() << "a double cover was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("turn 2 times"), std::string::npos) << e.what();
  }
}

TEST(Deform, HangingRaysFollowTheirEdge) {
  const Mesh mesh = sphere();
  RemeshOptions o;
  o.tree.adaptive = true;
  o.tree.max_triangles = 24;
  o.tree.max_depth = 4;
  const Model m = remesh(mesh, o);
  const TreeRays rays = tree_rays(m.tree);
  std::size_t hanging = 0;
  long a_hanging = -1, a_free = -1;
  for (std::size_t i = 0; i < rays.ids.size(); ++i) {
    hanging += rays.hanging[i];
    if (rays.hanging[i] && a_hanging < 0) a_hanging = static_cast<long>(i);
    if (!rays.hanging[i] && a_free < 0 && rays.wedge_start[i + 1] - rays.wedge_start[i] >= 6) a_free = static_cast<long>(i);
  }
  ASSERT_GT(hanging, 0u) << "the adaptive tree has no T-junction";
  const Model t = deform(m, mesh, field(FieldKind::twist, 50, {Rational(1), Rational(0), Rational(1)}));
  expect_proved(t, mesh, "adaptive twist");
  expect_leaves_agree(m, t);
  // A free ray moved alone: its hanging neighbours follow the edges they hang on.
  Deformation d;
  d.kind = Deformation::Kind::rays;
  d.name = "rays";
  const Vec3 id = rays.ids[static_cast<std::size_t>(a_free)];
  d.rays = {{id, {Rational(id[0]) * Rational(11, 10), Rational(id[1]), Rational(id[2]) + Rational(1, 50)}}};
  const Model r = deform(m, mesh, d);
  expect_proved(r, mesh, "one free ray moved");
  expect_leaves_agree(m, r);
  // A hanging ray cannot be given.
  d.rays = {{rays.ids[static_cast<std::size_t>(a_hanging)], {Rational(1), Rational(1), Rational(1)}}};
  EXPECT_THROW(deform(m, mesh, d), InputError);
}

TEST(Deform, RayFilesAreReadExactlyAndCheckedLineByLine) {
  const TreeRays rays = tree_rays(Tree::uniform(RootKind::cube, {0, 0, 0}, 2));
  const std::string good = test::write_scratch("rays_good.txt", "# id then vector\n1,0,0  1.1, 0.1, 1/3\n1 0.5 0.5 2 1 1\n");
  const auto r = read_ray_file(good, rays);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].second[0], Rational(11, 10));
  EXPECT_EQ(r[0].second[2], Rational(1, 3));
  auto error_of = [&](const std::string& name, const std::string& text) {
    try {
      read_ray_file(test::write_scratch(name, text), rays);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("r1.txt", "1,0,0 1,1\n").find("r1.txt: line 1: 5 numbers"), std::string::npos);
  EXPECT_NE(error_of("r2.txt", "\n1,0.3,0 1,1,1\n").find("r2.txt: line 2: unknown ray id"), std::string::npos);
  EXPECT_NE(error_of("r3.txt", "1,0,0 inf,1,1\n").find("r3.txt: line 1: number 'inf' is not finite"), std::string::npos);
  EXPECT_NE(error_of("r4.txt", "1,0,0 0,0,0\n").find("r4.txt: line 1: zero vector"), std::string::npos);
  EXPECT_NE(error_of("r5.txt", "1,0,0 1,1,1\n1,0,0 1,1,1\n").find("r5.txt: line 2: ray given twice"), std::string::npos);
  EXPECT_NE(error_of("r6.txt", "1,0,0 1,x,1\n").find("r6.txt: line 1: bad number 'x'"), std::string::npos);
}

TEST(Deform, MatrixFilesAreExact) {
  const std::string good = test::write_scratch("m_good.txt", "0 -1 0 0.1\n1 0 0 0\n0 0 1 1/3\n");
  const AffineMap a = read_matrix_file(good);
  EXPECT_EQ(a.t[0], Rational(1, 10));
  EXPECT_EQ(a.det(), Rational(1));
  for (const auto& [name, text, what] : std::vector<std::array<std::string, 3>>{
           {"m1.txt", "1 0 0 0\n0 1 0 0\n", "2 rows"},
           {"m2.txt", "1 0 0\n", "line 1: 3 numbers"},
           {"m3.txt", "-1 0 0 0\n0 1 0 0\n0 0 1 0\n", "a reflection"},
           {"m4.txt", "1 0 0 0\n0 1 0 0\n0 0 nan 0\n", "line 3: number 'nan' is not finite"}}) {
    try {
      read_matrix_file(test::write_scratch(name, text));
      ADD_FAILURE() << name;
    } catch (const InputError& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find(name + ": "), std::string::npos) << w;
      EXPECT_NE(w.find(what), std::string::npos) << w;
    }
  }
}

TEST(Deform, DeformedModelsRoundTripThroughModelFiles) {
  const Mesh mesh = sphere();
  RemeshOptions o;
  o.tree.adaptive = true;
  o.tree.max_triangles = 40;
  o.tree.max_depth = 4;
  const Model m = remesh(mesh, o);
  const Model t = deform(m, mesh, field(FieldKind::bulge, 0.4, {Rational(1), Rational(0), Rational(0)}));
  for (const char* ext : {".ttx", ".ttb"}) {
    const std::string path = test::scratch_dir("deform_io") + "/t" + ext;
    write_model(path, t);
    const Model back = read_model(path);
    ASSERT_TRUE(back.deformed.has_value()) << ext;
    EXPECT_EQ(back.deformed->apex, t.deformed->apex) << ext;
    EXPECT_EQ(back.deformed->rays, t.deformed->rays) << ext;
    EXPECT_EQ(back.exact_points, t.exact_points) << ext;
    EXPECT_EQ(back.points, t.points) << ext;
    expect_proved(back, mesh, std::string("read back from ") + ext);
    // Composition from the file: deformed again, still proved.
    expect_proved(deform(back, mesh, field(FieldKind::twist, 30)), mesh, std::string("composed after ") + ext);
  }
}

TEST(Deform, RefusesAModelOfAnotherMesh) {
  const Mesh mesh = sphere();
  const Model m = run(mesh, Arithmetic::filtered, 1);
  Mesh other = mesh;
  other.points[0][0] += 0.25;
  EXPECT_THROW(deform(m, other, field(FieldKind::twist, 10)), InputError);
}

TEST(Deform, LocatesInTheDeformedTree) {
  const Mesh mesh = sphere();
  const Model m = run(mesh, Arithmetic::filtered, 3);
  const Model t = deform(m, mesh, field(FieldKind::twist, 80));
  std::vector<RVec3> centroids;
  for (std::size_t i = 0; i < t.triangles.size(); i += 7) {
    const Tri& tri = t.triangles[i];
    RVec3 c = kZero;
    for (std::uint32_t v : tri) c = vec::add(c, t.exact_points[v]);
    for (auto& x : c) x /= 3;
    centroids.push_back(c);
  }
  const auto found = locate_deformed(t, centroids);
  for (std::size_t k = 0; k < found.size(); ++k) {
    const NodeKey leaf = t.node[k * 7];
    bool has = false;
    for (const auto& l : found[k]) has = has || l.leaf == leaf;
    EXPECT_TRUE(has) << "triangle " << k * 7 << " centroid not located in its leaf " << key_to_string(leaf);
    if (found[k].size() == 1) {
      EXPECT_EQ(found[k][0].where.where, Location::inside);
    }
  }
  // The apex is in every leaf.
  EXPECT_EQ(locate_deformed(t, {t.deformed->apex})[0].size(), t.tree.leaf_count());
}

TEST(Deform, LimitCaseMeshes) {
  LimitCaseOptions lo;
  lo.triangles = 60;
  lo.depth = 2;
  for (const std::string& name : limit_case_names()) {
    const LimitCase c = limit_case(name, lo);
    const Model m = run(c.mesh, Arithmetic::filtered, 2, c.tree);
    const RVec3 o = to_rational(m.tree.apex());
    const Model r = deform(m, c.mesh, affine(rotation({Rational(2), Rational(1), Rational(-1)}, 123, o)));
    for (std::size_t i = 0; i < m.exact_points.size(); ++i)
      ASSERT_EQ(r.exact_points[i], rotation({Rational(2), Rational(1), Rational(-1)}, 123, o).apply(m.exact_points[i])) << name;
    expect_proved(r, c.mesh, name + " rotated");
    const Model t = deform(m, c.mesh, field(FieldKind::twist, 40, {Rational(1), Rational(2), Rational(3)}));
    expect_proved(t, c.mesh, name + " twisted");
    expect_rounded(t);
  }
}

TEST(Deform, SharedMeshes) {
  for (const std::string& path : test::all_test_meshes()) {
    const Mesh mesh = read_mesh(path);
    if (mesh.triangles.size() > 20000) continue;  // the larger ones: DeformSlow
    const Model m = run(mesh, Arithmetic::filtered, 2);
    const Model t = deform(m, mesh, field(FieldKind::twist, 45));
    expect_proved(t, mesh, path);
    expect_rounded(t);
  }
}

TEST(Deform, CliDeformsVerifiesAndLocates) {
  const std::string dir = test::scratch_dir("deform_cli");
  const std::string mesh = test::repo_mesh_dir() + "/sphere966.off", model = dir + "/s.ttx";
  ASSERT_EQ(test::run_cli({"remesh", mesh, "--depth", "2", "--exact-out", model}).status, 0);
  const auto r = test::run_cli({"deform", model, "--input", mesh, "--twist", "z,45", "--scale", "1.5", "-o", dir + "/t.ply",
                                "--exact-out", dir + "/t.ttx", "--stats", dir + "/t.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("deform: ", 0), 0u) << r.out;
  for (const char* f : {"/t.ply", "/t.ttx", "/t.json"}) EXPECT_TRUE(std::filesystem::exists(dir + f)) << f;
  const auto v = test::run_cli({"verify", dir + "/t.ttx", "--input", mesh});
  EXPECT_EQ(v.status, 0) << v.out;
  EXPECT_NE(v.out.find("leaf_agreement"), std::string::npos) << v.out;
  // Composed from the file, and the rays listed are a valid ray file.
  const auto rays = test::run_cli({"rays", dir + "/t.ttx"});
  ASSERT_EQ(rays.status, 0) << rays.err;
  const std::string ray_file = test::write_scratch("deform_cli_rays.txt", rays.out);
  const auto again = test::run_cli({"deform", dir + "/t.ttx", "--input", mesh, "--rays", ray_file, "--rotate", "x,10",
                                    "--exact-out", dir + "/t2.ttb"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(test::run_cli({"verify", dir + "/t2.ttb", "--input", mesh}).status, 0);
  const auto loc = test::run_cli({"locate", dir + "/t.ttx", "-p", "0.1,0.2,0.3"});
  EXPECT_EQ(loc.status, 0) << loc.err;
  EXPECT_NE(loc.out.find("(deformed)"), std::string::npos) << loc.out;
  // query and render take the deformed model in its own space.
  const auto q = test::run_cli({"query", dir + "/t.ttx", "--inside", "-p", "0,0,0", "-p", "20,0,0", "--format", "csv"});
  ASSERT_EQ(q.status, 0) << q.err;
  EXPECT_NE(q.out.find("0,0,0,0,inside"), std::string::npos) << q.out;
  EXPECT_NE(q.out.find("1,20,0,0,outside"), std::string::npos) << q.out;
  const auto ql = test::run_cli({"query", dir + "/t.ttx", "--layers"});
  ASSERT_EQ(ql.status, 0) << ql.err;
  EXPECT_NE(ql.out.find("star-shaped from the apex: yes"), std::string::npos) << ql.out;
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--color", "layer"}, {"--input", mesh, "--before-after"}}) {
    std::vector<std::string> cmd{"render", dir + "/t.ttx", "--size", "80x60", "-o", dir + "/t.png"};
    cmd.insert(cmd.end(), args.begin(), args.end());
    const auto pic = test::run_cli(cmd);
    EXPECT_EQ(pic.status, 0) << pic.err;
    EXPECT_TRUE(std::filesystem::exists(dir + "/t.png"));
  }
  // The error contract: one line naming the file (and line), exit 1, nothing written.
  const std::string bad = test::write_scratch("deform_cli_bad.txt", "# ok\n1,0,0 1,nan,0\n");
  for (const auto& [args, what] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--rays", bad}, bad + ": line 2: number 'nan' is not finite"},
           {{"--rays", test::write_scratch("deform_cli_unk.txt", "0.3,1,0 1,1,1\n")}, "line 1: unknown ray id"},
           {{"--matrix", test::write_scratch("deform_cli_m.txt", "1 0 0\n")}, "line 1: 3 numbers"},
           {{"--scale", "-1,1,1"}, "a reflection"},
           {{"--twist", "z,4000"}, "deformation: leaf r"}}) {
    std::vector<std::string> cmd{"deform", model, "--input", mesh, "-o", dir + "/x.ply", "--exact-out", dir + "/x.ttx"};
    cmd.insert(cmd.end(), args.begin(), args.end());
    const auto e = test::run_cli(cmd);
    EXPECT_EQ(e.status, 1) << what;
    EXPECT_NE(e.err.find(what), std::string::npos) << e.err;
    EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << e.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/x.ply") || std::filesystem::exists(dir + "/x.ttx")) << what;
  }
  const auto other = test::run_cli({"deform", model, "--input", test::repo_mesh_dir() + "/mesh_with_border.off",
                                    "--twist", "z,5", "-o", dir + "/x.ply"});
  EXPECT_EQ(other.status, 1);
  EXPECT_NE(other.err.find(model + ": made from another mesh"), std::string::npos) << other.err;
}

TEST(DeformSlow, SharedMeshesDepth4) {
  for (const std::string& path : test::all_test_meshes()) {
    const Mesh mesh = read_mesh(path);
    const Model m = run(mesh, Arithmetic::filtered, 4);
    const Model t = deform(m, mesh, field(FieldKind::twist, 45));
    expect_proved(t, mesh, path);
    expect_rounded(t);
  }
}

}  // namespace
}  // namespace tetratree
