// The verifier must catch violations: broken models built from a correct one
// are each rejected with the right check named.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "test_support.h"
#include "tetratree/io/mesh_io.h"

using namespace tetratree;
using namespace tetratree::test;

namespace {

struct Fixture {
  Mesh mesh;
  Model r;
  Fixture() {
    mesh = read_mesh(repo_mesh_dir() + "/mesh_with_border.off");
    r = run(mesh, Arithmetic::filtered, 2);
  }
  VerifyReport check() const { return verify_result(r, mesh); }
  std::uint32_t add_vertex(const RVec3& p) {
    r.exact_points.push_back(p);
    return static_cast<std::uint32_t>(r.exact_points.size() - 1);
  }
  std::uint32_t add_midpoint(std::uint32_t a, std::uint32_t b) {
    RVec3 m;
    for (int k = 0; k < 3; ++k) m[k] = (r.exact_points[a][k] + r.exact_points[b][k]) / Rational(2);
    return add_vertex(m);
  }
  // A triangle with the provenance of output triangle `like`.
  void add_triangle(const Tri& t, std::size_t like) {
    r.triangles.push_back(t);
    r.node.push_back(r.node[like]);
    r.source.push_back(r.source[like]);
    r.kase.push_back(r.kase[like]);
  }
  // An output triangle whose (source, leaf) piece has several triangles.
  std::size_t split_triangle() const {
    for (std::size_t i = 0; i + 1 < r.triangles.size(); ++i)
      if (r.source[i] == r.source[i + 1] && r.node[i] == r.node[i + 1]) return i;
    return 0;
  }
};

}  // namespace

TEST(Verify, AcceptsACorrectModel) {
  Fixture f;
  EXPECT_TRUE(f.check().ok()) << f.check().text();
}

TEST(Verify, NamesATriangleMovedAcrossAFace) {
  Fixture f;
  // Reassign a split triangle to another leaf: it leaves that leaf's cone.
  const std::size_t i = f.split_triangle();
  for (std::size_t j = 0; j < f.r.node.size(); ++j)
    if (f.r.node[j] != f.r.node[i]) {
      f.r.node[i] = f.r.node[j];
      break;
    }
  const VerifyReport rep = f.check();
  EXPECT_GT(rep.failures("in_cone"), 0u) << rep.text();
}

TEST(Verify, NamesAMovedVertex) {
  Fixture f;
  // Push a new vertex slightly off its face: off the cone, a crack.
  const std::size_t v = f.r.input_points + 3;
  f.r.exact_points[v][0] += Rational(1, 1 << 20);
  const VerifyReport rep = f.check();
  EXPECT_FALSE(rep.ok());
  EXPECT_GT(rep.failures("tiling"), 0u) << rep.text();
}

TEST(Verify, NamesATJunction) {
  Fixture f;
  // Merge two triangles of one piece sharing an edge... instead: split one
  // triangle at a new vertex on one of its edges without telling the neighbour.
  const std::size_t i = f.split_triangle();
  const Tri t = f.r.triangles[i];
  const std::uint32_t m = f.add_midpoint(t[0], t[1]);
  f.r.triangles[i] = {t[0], m, t[2]};
  f.add_triangle({m, t[1], t[2]}, i);
  const VerifyReport rep = f.check();
  EXPECT_FALSE(rep.ok());
  EXPECT_GT(rep.failures("tiling") + rep.failures("conforming"), 0u) << rep.text();
  EXPECT_GT(rep.failures("minimal"), 0u) << rep.text();
}

TEST(Verify, NamesAGap) {
  Fixture f;
  const std::size_t i = f.split_triangle();
  f.r.triangles.erase(f.r.triangles.begin() + static_cast<std::ptrdiff_t>(i));
  f.r.node.erase(f.r.node.begin() + static_cast<std::ptrdiff_t>(i));
  f.r.source.erase(f.r.source.begin() + static_cast<std::ptrdiff_t>(i));
  f.r.kase.erase(f.r.kase.begin() + static_cast<std::ptrdiff_t>(i));
  const VerifyReport rep = f.check();
  EXPECT_GT(rep.failures("tiling"), 0u) << rep.text();
}

TEST(Verify, NamesADuplicatedPiece) {
  Fixture f;
  const std::size_t i = f.split_triangle();
  f.add_triangle(f.r.triangles[i], i);
  const VerifyReport rep = f.check();
  EXPECT_GT(rep.failures("tiling"), 0u) << rep.text();
}

TEST(Verify, NamesADegenerateTriangle) {
  Fixture f;
  const std::size_t i = f.split_triangle();
  const Tri t = f.r.triangles[i];
  // Collapse: a new vertex at the midpoint of an edge of the triangle.
  const std::uint32_t m = f.add_midpoint(t[0], t[1]);
  f.add_triangle({t[0], m, t[1]}, i);
  const VerifyReport rep = f.check();
  EXPECT_GT(rep.failures("non_degenerate"), 0u) << rep.text();
}

TEST(Verify, NamesADuplicatedVertex) {
  Fixture f;
  // Give one triangle its own copy of a shared new vertex: a crack.
  std::size_t i = 0;
  int k = -1;
  for (; i < f.r.triangles.size() && k < 0; ++i)
    for (int j = 0; j < 3; ++j)
      if (f.r.triangles[i][j] >= f.r.input_points) k = j;
  --i;
  f.r.triangles[i][k] = f.add_vertex(f.r.exact_points[f.r.triangles[i][k]]);
  const VerifyReport rep = f.check();
  EXPECT_GT(rep.failures("conforming") + rep.failures("tiling"), 0u) << rep.text();
}

TEST(Verify, NamesANonMinimalPiece) {
  Fixture f;
  // Retriangulate a quad piece through an extra Steiner point at its centroid.
  const std::size_t i = f.split_triangle();
  const Tri a = f.r.triangles[i], b = f.r.triangles[i + 1];
  if (!(a[0] == b[0] && a[2] == b[1])) GTEST_SKIP() << "piece is not a fan quad";
  const std::array<std::uint32_t, 4> q = {a[0], a[1], a[2], b[2]};
  RVec3 c{Rational(0), Rational(0), Rational(0)};
  for (auto v : q)
    for (int k = 0; k < 3; ++k) c[k] += f.r.exact_points[v][k] / Rational(4);
  const std::uint32_t m = f.add_vertex(c);
  f.r.triangles[i] = {q[0], q[1], m};
  f.r.triangles[i + 1] = {q[1], q[2], m};
  for (int e = 2; e < 4; ++e) f.add_triangle({q[e], q[(e + 1) % 4], m}, i);
  const VerifyReport rep = f.check();
  EXPECT_GT(rep.failures("minimal"), 0u) << rep.text();
}

TEST(Verify, NamesALostTieBreak) {
  // A triangle in the plane x = y through the apex: its pieces must go to the
  // side of the lexicographically positive inward normal.
  const Mesh m = make_mesh({{1, 1, 0.25}, {-1, -1, 0.5}, {0.5, 0.5, -1}}, {{0, 1, 2}});
  TreeOptions t;
  t.apex_mode = ApexMode::point;
  t.apex_point = {0, 0, 0};
  Model r = run(m, Arithmetic::filtered, 1, t);
  ASSERT_TRUE(verify_result(r, m).ok()) << verify_result(r, m).text();
  // Move every piece to the cone on the other side of its face.
  for (auto& leaf : r.node) {
    const Cone c = r.tree.cone(leaf);
    for (std::size_t k = 0; k < 24; ++k) {
      const Cone o = r.tree.cone(root_key(static_cast<int>(k)));
      bool opposite = false;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (o.plane[j] == neg(c.plane[i]) && !lex_positive(o.plane[j])) opposite = true;
      if (opposite) {
        // Only if the piece is in that cone too.
        Model copy = r;
        copy.node[&leaf - &r.node[0]] = root_key(static_cast<int>(k));
        if (verify_result(copy, m).failures("in_cone") == 0) {
          leaf = root_key(static_cast<int>(k));
          break;
        }
      }
    }
  }
  const VerifyReport rep = verify_result(r, m);
  EXPECT_GT(rep.failures("tie_break"), 0u) << rep.text();
}

TEST(Verify, NamesAWrongCaseCode) {
  Fixture f;
  // Give one whole piece another valid code: only the recomputed case differs.
  const std::size_t i = f.split_triangle();
  const std::int32_t was = f.r.kase[i], other = was == 3 ? 4 : 3;
  for (std::size_t j = 0; j < f.r.triangles.size(); ++j)
    if (f.r.source[j] == f.r.source[i] && f.r.node[j] == f.r.node[i]) f.r.kase[j] = other;
  const VerifyReport rep = f.check();
  EXPECT_EQ(rep.failures("cases"), 1u) << rep.text();
  EXPECT_EQ(rep.failures("structure") + rep.failures("tiling") + rep.failures("minimal"), 0u) << rep.text();
  // One triangle of a piece with another code: the piece mixes codes.
  Fixture g;
  g.r.kase[i] = other;
  EXPECT_GT(g.check().failures("cases"), 0u);
  // An unknown code: structure.
  Fixture h;
  h.r.kase[i] = 19;
  EXPECT_GT(h.check().failures("structure"), 0u);
}

TEST(Verify, NamesAVertexMovedByOneUlp) {
  Fixture f;
  // Every new vertex lies exactly on a plane; one ulp of its double value off
  // it is a violation.
  for (std::size_t v = f.r.input_points; v < f.r.input_points + 6 && v < f.r.exact_points.size(); ++v) {
    Fixture g = f;
    const double x = to_double(g.r.exact_points[v])[0];
    g.r.exact_points[v][0] = Rational(std::nextafter(x, INFINITY));
    const VerifyReport rep = g.check();
    EXPECT_FALSE(rep.ok()) << "vertex " << v;
    EXPECT_GT(rep.failures("tiling") + rep.failures("in_cone") + rep.failures("conforming"), 0u) << rep.text();
  }
}

TEST(Verify, ChecksRecordedSupportsAndDefinitions) {
  Fixture f;
  ASSERT_EQ(f.r.new_vertices.size(), f.r.exact_points.size() - f.r.input_points);
  // A support naming another input triangle or edge.
  NewVertex& nv = f.r.new_vertices[0];
  const NewVertex keep = nv;
  if (nv.support.kind == VertexSupport::face) nv.support.a = nv.support.a == 0 ? 1 : 0;
  else nv.support.b = nv.support.a;
  EXPECT_GT(f.check().failures("conforming"), 0u);
  // A definition vector that does not pass through the vertex.
  nv = keep;
  nv.dir = {nv.dir[0] + 1, nv.dir[1], nv.dir[2] + 3};
  EXPECT_GT(f.check().failures("conforming"), 0u) << f.check().text();
}

// --- approximate models: a PLY read back ------------------------------------

// An exact model rounded to doubles (a PLY) must pass as an approximate model.
static void expect_rounded_model_passes(const std::string& mesh_path) {
  const Mesh mesh = read_mesh(mesh_path);
  const Model r = run(mesh, Arithmetic::filtered, 3);
  const std::string path = scratch_dir("verify_approx") + "/m.ply";
  write_model_ply(path, r);
  const Model a = read_approximate_model(path, mesh);
  VerifyOptions o;
  o.threads = 2;
  const VerifyReport rep = verify(a, mesh, o);
  EXPECT_TRUE(rep.ok()) << mesh_path << "\n" << rep.text();
  EXPECT_TRUE(rep.approximate);
  EXPECT_GT(rep.tolerance, 0);
  EXPECT_LE(rep.max_deviation, rep.tolerance);
}

TEST(VerifyApproximate, TheShippedSphereAsPlyPasses) { expect_rounded_model_passes(repo_mesh_dir() + "/sphere966.off"); }

// Every shared mesh at depth 3 (about a minute: labelled slow).
class VerifyApproximateSlow : public ::testing::TestWithParam<std::string> {};

TEST_P(VerifyApproximateSlow, AnExactModelRoundedToDoublesPasses) { expect_rounded_model_passes(GetParam()); }

INSTANTIATE_TEST_SUITE_P(SharedMeshes, VerifyApproximateSlow, ::testing::ValuesIn(all_test_meshes()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string s = i.param.substr(i.param.find_last_of('/') + 1);
                           s = s.substr(0, s.find('.'));
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

// An off-centre torus, written with 9 decimals as a user's script would: at
// depth 3 some new vertices inside a triangle lie within τ of one of its edges
// (the corners of slivers). By incidence (used by that triangle alone, the
// edge having two) and by their recorded support they are face vertices; the
// approximate verifier must not take them for edge vertices with a T-junction.
static std::string write_off_centre_torus() {
  const std::string path = scratch_dir("verify_approx_torus") + "/torus.obj";
  std::ofstream out(path);
  const int nu = 48, nv = 20;
  const double pi = std::acos(-1.0), R = 1.0, r = 0.35, c[3] = {0.37, -0.21, 0.13};
  char line[128];
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * pi * i / nu, v = 2 * pi * j / nv, w = R + r * std::cos(v);
      std::snprintf(line, sizeof line, "v %.9f %.9f %.9f\n", c[0] + w * std::cos(u), c[1] + w * std::sin(u), c[2] + r * std::sin(v));
      out << line;
    }
  auto id = [&](int i, int j) { return (i % nu) * nv + (j % nv) + 1; };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      out << "f " << id(i, j) << ' ' << id(i + 1, j) << ' ' << id(i + 1, j + 1) << '\n';
      out << "f " << id(i, j) << ' ' << id(i + 1, j + 1) << ' ' << id(i, j + 1) << '\n';
    }
  return path;
}

TEST(VerifyApproximate, FaceVerticesWithinToleranceOfAnEdgePass) { expect_rounded_model_passes(write_off_centre_torus()); }

// A UV sphere without its poles (two border loops), 24 × 11 rings about the
// apex: the vertices at 45° steps lie within an ulp of the roots' planes, so
// new vertices on the border edges round onto or next to input corners (within
// τ of two edges) and a face vertex near an edge is used by one triangle. By
// incidence and recorded support, the PLY of this correct model passes.
static std::string write_open_sphere() {
  const std::string path = scratch_dir("verify_approx_sphere") + "/open_sphere.off";
  std::ofstream out(path);
  const int nu = 24, nv = 12;
  const double pi = std::acos(-1.0);
  out << "OFF\n" << nu * (nv - 1) << ' ' << 2 * nu * (nv - 2) << " 0\n";
  char line[128];
  for (int j = 1; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double t = pi * j / nv, p = 2 * pi * i / nu;
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
      out << line;
    }
  auto id = [&](int j, int i) { return (j - 1) * nu + i % nu; };
  for (int j = 1; j + 1 < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      out << "3 " << id(j, i) << ' ' << id(j + 1, i) << ' ' << id(j + 1, i + 1) << '\n';
      out << "3 " << id(j, i) << ' ' << id(j + 1, i + 1) << ' ' << id(j, i + 1) << '\n';
    }
  return path;
}

TEST(VerifyApproximate, VerticesRoundedNearCornersOfAnOpenMeshPass) { expect_rounded_model_passes(write_open_sphere()); }

// The same torus with a crack along an input edge: one edge vertex split in
// two, each copy used by one of the edge's two triangles. Each copy now looks
// like a face vertex by incidence; its recorded support (the edge) and the
// valences must still name it.
TEST(VerifyApproximateMutations, NamesACrackAlongAnInputEdge) {
  const Mesh mesh = read_mesh(write_off_centre_torus());
  const Model r = run(mesh, Arithmetic::filtered, 3);
  const std::string path = scratch_dir("verify_approx_crack") + "/m.ply";
  write_model_ply(path, r);
  Model a = read_approximate_model(path, mesh);
  ASSERT_TRUE(verify(a, mesh).ok());
  std::size_t i = 0;
  while (i < a.new_vertices.size() && a.new_vertices[i].support.kind != VertexSupport::edge) ++i;
  ASSERT_LT(i, a.new_vertices.size());
  const std::uint32_t v = static_cast<std::uint32_t>(a.input_points + i), copy = static_cast<std::uint32_t>(a.points.size());
  a.points.push_back(a.points[v]);
  a.new_vertices.push_back(a.new_vertices[i]);
  std::uint32_t first = UINT32_MAX;
  std::size_t moved = 0;
  for (std::size_t f = 0; f < a.triangles.size(); ++f)
    for (std::uint32_t& k : a.triangles[f])
      if (k == v) {
        if (first == UINT32_MAX) first = a.source[f];
        if (a.source[f] != first) k = copy, ++moved;
      }
  ASSERT_GT(moved, 0u);
  const VerifyReport rep = verify(a, mesh);
  EXPECT_GT(rep.failures("conforming"), 0u) << rep.text();
}

TEST(VerifyApproximateMutations, NamesAVisiblyMovedVertexAndAWrongCase) {
  Fixture f;
  const std::string path = scratch_dir("verify_approx_mut") + "/m.ply";
  write_model_ply(path, f.r, false);
  const Model a = read_approximate_model(path, f.mesh);
  ASSERT_TRUE(verify(a, f.mesh).ok()) << verify(a, f.mesh).text();
  // A new vertex moved by a visible amount (1e-6 of the model's size).
  Model moved = a;
  moved.points[a.input_points + 3][0] += 1e-6;
  const VerifyReport rep = verify(moved, f.mesh);
  EXPECT_FALSE(rep.ok()) << rep.text();
  EXPECT_GT(rep.failures("tiling") + rep.failures("in_cone") + rep.failures("conforming"), 0u) << rep.text();
  EXPECT_GT(rep.max_deviation, 1e-7);
  // The case codes are proved exactly on an approximate model too.
  Model wrong = a;
  for (auto& k : wrong.kase)
    if (k == 3) k = 4;
  EXPECT_GT(verify(wrong, f.mesh).failures("cases"), 0u);
  // And the combinatorics: a removed triangle is a gap.
  Model gap = a;
  gap.triangles.pop_back();
  gap.node.pop_back();
  gap.source.pop_back();
  gap.kase.pop_back();
  EXPECT_GT(verify(gap, f.mesh).failures("tiling"), 0u);
}

// --- coincident input triangles (issue 9) -----------------------------------
// Two input triangles with the same three vertex indices (repeated, or
// repeated reversed) are each remeshed on their own: they share the vertices
// of their common edges (one per input edge) and keep their own interior
// vertices, so their pieces share the output edges between edge vertices.
// remesh and verify must agree on that, whatever the format and the path.

namespace {

void write_stl(const std::string& path, const Mesh& m) {
  std::ostringstream s;
  s.precision(17);
  s << "solid t\n";
  for (const Tri& t : m.triangles) {
    s << "facet normal 0 0 0\nouter loop\n";
    for (auto v : t) s << "vertex " << m.points[v][0] << " " << m.points[v][1] << " " << m.points[v][2] << "\n";
    s << "endloop\nendfacet\n";
  }
  s << "endsolid t\n";
  write_text_file(path, s.str());
}

Mesh with_coincident_faces(Mesh m, std::size_t face) {
  const Tri t = m.triangles[face];
  m.triangles.push_back(t);                  // repeated
  m.triangles.push_back({t[0], t[2], t[1]});  // repeated reversed
  m.source_face.clear();
  for (std::size_t i = 0; i < m.triangles.size(); ++i) m.source_face.push_back(static_cast<std::uint32_t>(i));
  m.file_faces = m.triangles.size();
  return m;
}

}  // namespace

TEST(VerifyCoincident, CoincidentTrianglesKeepTheirOwnVerticesAndVerifyInEveryFormatAndPath) {
  const Mesh lone = with_coincident_faces(make_mesh({{0.1, 0.2, 0.3}, {1.3, -0.4, 0.2}, {-0.5, 1.1, -0.7}}, {{0, 1, 2}}), 0);
  const Mesh sphere = with_coincident_faces(read_mesh(repo_mesh_dir() + "/sphere966.off"), 100);
  const std::string dir = scratch_dir("verify_coincident");
  int case_index = 0;
  for (const Mesh* base : {&lone, &sphere}) {
    for (const std::string ext : {".off", ".obj", ".ply", ".stl"}) {
      if (base == &sphere && (ext == ".obj" || ext == ".ply")) continue;  // the lone triangles cover those readers
      const std::string path = dir + "/m" + std::to_string(case_index++) + ext;
      if (ext == ".stl") write_stl(path, *base);
      else write_mesh(path, base->points, base->triangles);
      const Mesh m = read_mesh(path);
      ASSERT_EQ(m.triangles.size(), base->triangles.size()) << path;
      Model filtered;
      for (Arithmetic a : {Arithmetic::fast, Arithmetic::filtered, Arithmetic::exact}) {
        const Model r = run(m, a, 2);
        // Every interior (face-support) vertex is used by its own triangle only.
        std::vector<std::vector<std::uint32_t>> users(r.vertex_count());
        for (std::size_t f = 0; f < r.triangles.size(); ++f)
          for (auto v : r.triangles[f]) users[v].push_back(r.source[f]);
        for (std::size_t i = 0; i < r.new_vertices.size(); ++i)
          if (r.new_vertices[i].support.kind == VertexSupport::face) {
            for (auto s : users[r.input_points + i])
              ASSERT_EQ(s, r.new_vertices[i].support.a) << path << " " << arithmetic_name(a) << " vertex " << i;
          }
        if (a == Arithmetic::fast) continue;  // cracked anyway: not verified
        const VerifyReport rep = verify_result(r, m);
        EXPECT_TRUE(rep.ok()) << path << " " << arithmetic_name(a) << "\n" << rep.text();
        if (a == Arithmetic::filtered) {
          filtered = r;
          const std::string ply = path + ".out.ply";
          write_model_ply(ply, r);
          const VerifyReport approx = verify(read_approximate_model(ply, m), m);
          EXPECT_TRUE(approx.ok()) << path << " as PLY\n" << approx.text();
        } else {
          EXPECT_EQ(compare_models(filtered, r), "") << path;
        }
      }
    }
  }
}
