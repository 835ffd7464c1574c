// Tests of mesh_io.h: round trips through every format, polygon fanning, STL,
// every bad input as its own named test, atomic writing, and agreement with
// CGAL's readers on the test meshes.
#include "tetratree/io/mesh_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Simple_cartesian.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "tetratree/error.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace tetratree {
namespace {

using CgalPoint = CGAL::Simple_cartesian<double>::Point_3;

// ---------------------------------------------------------------------------
// Helpers.

std::string scratch(const std::string& name, const std::string& content) {
  return test::write_scratch("mesh_io_" + name, content);
}

using test::slurp;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

::testing::AssertionResult same_points(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << a.size() << " vs " << b.size() << " points";
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!same_bits(a[i][k], b[i][k]))
        return ::testing::AssertionFailure() << "point " << i << " coordinate " << k << ": " << a[i][k] << " vs "
                                             << b[i][k];
  return ::testing::AssertionSuccess();
}

// `read(path)` must throw InputError whose message names the file and holds
// `word`, and nothing may be printed on stderr.
::testing::AssertionResult fails_with(const std::function<void(const std::string&)>& read, const std::string& path,
                                      const std::string& word) {
  testing::internal::CaptureStderr();
  std::string message;
  bool input_error = false;
  try {
    read(path);
  } catch (const InputError& e) {
    message = e.what();
    input_error = true;
  } catch (const std::exception& e) {
    message = std::string("other exception: ") + e.what();
  }
  const std::string err = testing::internal::GetCapturedStderr();
  if (!input_error) return ::testing::AssertionFailure() << (message.empty() ? "no exception" : message);
  if (message.find(fs::path(path).filename().string()) == std::string::npos)
    return ::testing::AssertionFailure() << "message does not name the file: " << message;
  if (message.find(word) == std::string::npos)
    return ::testing::AssertionFailure() << "message lacks '" << word << "': " << message;
  if (!err.empty()) return ::testing::AssertionFailure() << "printed on stderr: " << err;
  return ::testing::AssertionSuccess() << message;
}

void read_mesh_only(const std::string& path) { (void)read_mesh(path); }
void read_model_only(const std::string& path) { (void)read_ply_model(path); }

#define EXPECT_READ_FAILS(path, word) EXPECT_TRUE(fails_with(read_mesh_only, (path), (word)))
#define EXPECT_MODEL_FAILS(path, word) EXPECT_TRUE(fails_with(read_model_only, (path), (word)))

// Points that only a 17-digit, correctly rounded text path keeps exactly:
// -0, a subnormal, the largest double, 1/3, neighbours of 1. The last point
// duplicates the first (duplicates must stay).
std::vector<Vec3> tricky_points() {
  return {{0.1, -0.0, 1.0 / 3.0},
          {1e-300, 4.9406564584124654e-324, 1.7976931348623157e308},
          {3.141592653589793, -2.5, 123456789.123456789},
          {std::nextafter(1.0, 2.0), -1e-17, 6.02214076e23},
          {0.1, -0.0, 1.0 / 3.0}};
}
std::vector<Tri> tricky_triangles() { return {{0, 1, 2}, {0, 2, 3}, {1, 3, 4}, {4, 2, 1}}; }

FaceProperties sample_properties() {
  return {{7, 0, 4294967295u, 12}, {3, 2, 1, 0}, {0, -1, 11, -2147483647 - 1}, {}, {}};
}

void expect_mesh_is_sample(const Mesh& m) {
  EXPECT_TRUE(same_points(m.points, tricky_points()));
  EXPECT_EQ(m.triangles, tricky_triangles());
  EXPECT_EQ(m.source_face, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(m.file_faces, 4u);
}

// Binary STL from triangles given as three corners each.
std::string binary_stl(const std::vector<std::array<std::array<float, 3>, 3>>& tris,
                       const std::string& header = "binary stl written by mesh_io_test") {
  std::string s = header;
  s.resize(80, ' ');
  auto put32 = [&](std::uint32_t u) {
    for (int i = 0; i < 4; ++i) s += static_cast<char>((u >> (8 * i)) & 0xff);
  };
  auto putf = [&](float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    put32(u);
  };
  put32(static_cast<std::uint32_t>(tris.size()));
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) putf(0.0f);  // normal
    for (const auto& c : t)
      for (float x : c) putf(x);
    s += std::string(2, '\0');  // attribute byte count
  }
  return s;
}

// ---------------------------------------------------------------------------
// Formats by extension.

TEST(FormatFromPath, KnownExtensionsAnyCase) {
  EXPECT_EQ(format_from_path("a.off"), MeshFormat::off);
  EXPECT_EQ(format_from_path("dir.x/a.OBJ"), MeshFormat::obj);
  EXPECT_EQ(format_from_path("a.Ply"), MeshFormat::ply);
  EXPECT_EQ(format_from_path("a.stl"), MeshFormat::stl);
}

TEST(FormatFromPath, UnknownExtensionThrows) {
  EXPECT_THROW(format_from_path("a.xyz"), InputError);
  EXPECT_THROW(format_from_path("noext"), InputError);
}

// ---------------------------------------------------------------------------
// Round trips.

TEST(RoundTrip, Off) {
  const std::string path = test::scratch_dir("rt_off") + "/m.off";
  write_off(path, tricky_points(), tricky_triangles());
  expect_mesh_is_sample(read_mesh(path));
}

TEST(RoundTrip, Obj) {
  const std::string path = test::scratch_dir("rt_obj") + "/m.obj";
  write_obj(path, tricky_points(), tricky_triangles());
  expect_mesh_is_sample(read_mesh(path));
}

void check_ply_round_trip(bool binary) {
  const std::string path = test::scratch_dir(binary ? "rt_ply_bin" : "rt_ply_ascii") + "/m.ply";
  const std::vector<std::string> comments = {"tetratree remesh", "apex 0.5 0.5 0.5", "", "  indented"};
  write_ply(path, tricky_points(), tricky_triangles(), sample_properties(), comments, binary);
  EXPECT_EQ(slurp(path).find(binary ? "format binary_little_endian 1.0\n" : "format ascii 1.0\n"), 4u);

  const PlyModel model = read_ply_model(path);
  EXPECT_TRUE(same_points(model.points, tricky_points()));
  EXPECT_EQ(model.triangles, tricky_triangles());
  EXPECT_EQ(model.faces.node, sample_properties().node);
  EXPECT_EQ(model.faces.source, sample_properties().source);
  EXPECT_EQ(model.faces.kase, sample_properties().kase);
  EXPECT_EQ(model.comments, comments);

  expect_mesh_is_sample(read_mesh(path));
}

TEST(RoundTrip, PlyBinary) { check_ply_round_trip(true); }
TEST(RoundTrip, PlyAscii) { check_ply_round_trip(false); }

TEST(RoundTrip, PlySomePropertiesOnly) {
  const std::string path = test::scratch_dir("rt_ply_some") + "/m.ply";
  FaceProperties props = sample_properties();
  props.node.clear();
  write_ply(path, tricky_points(), tricky_triangles(), props, {}, true);
  const std::string text = slurp(path);
  EXPECT_EQ(text.find("property uint node"), std::string::npos);
  const PlyModel model = read_ply_model(path);
  EXPECT_TRUE(model.faces.node.empty());
  EXPECT_EQ(model.faces.source, props.source);
  EXPECT_EQ(model.faces.kase, props.kase);
  EXPECT_TRUE(model.comments.empty());
}

TEST(RoundTrip, PlyWithoutTrianglesReadsAsModel) {
  const std::string path = test::scratch_dir("rt_ply_empty") + "/m.ply";
  write_ply(path, {}, {}, {}, {"empty"}, true);
  const PlyModel model = read_ply_model(path);
  EXPECT_TRUE(model.points.empty());
  EXPECT_TRUE(model.triangles.empty());
  EXPECT_READ_FAILS(path, "no faces");  // but it is no input mesh
}

TEST(RoundTrip, PlyWrittenHeaderIsExactlyTheDocumentedOne) {
  const std::string path = test::scratch_dir("rt_ply_header") + "/m.ply";
  write_ply(path, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}, {{5}, {6}, {-7}, {}, {}}, {"c"}, false);
  EXPECT_EQ(slurp(path),
            "ply\nformat ascii 1.0\ncomment c\nelement vertex 3\nproperty double x\nproperty double y\n"
            "property double z\nelement face 1\nproperty list uchar uint vertex_indices\nproperty uint node\n"
            "property uint source\nproperty int case\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 5 6 -7\n");
}

TEST(RoundTrip, WriteMeshByExtension) {
  const std::string dir = test::scratch_dir("rt_write_mesh");
  for (const std::string name : {"m.ply", "m.off", "m.obj", "M.PLY"}) {
    write_mesh(dir + "/" + name, tricky_points(), tricky_triangles());
    expect_mesh_is_sample(read_mesh(dir + "/" + name));
  }
  EXPECT_EQ(read_ply_model(dir + "/m.ply").faces.node.size(), 0u);
}

TEST(RoundTrip, WriteMeshUnknownExtensionThrows) {
  const std::string dir = test::scratch_dir("rt_write_unknown");
  EXPECT_THROW(write_mesh(dir + "/m.stl", tricky_points(), tricky_triangles()), OutputError);
  EXPECT_THROW(write_mesh(dir + "/m", tricky_points(), tricky_triangles()), OutputError);
  EXPECT_TRUE(fs::is_empty(dir));
}

// Our files must be readable by other tools: CGAL's reader is the witness.
TEST(RoundTrip, CgalReadsOurFiles) {
  const std::string dir = test::scratch_dir("rt_cgal");
  write_off(dir + "/m.off", tricky_points(), tricky_triangles());
  write_obj(dir + "/m.obj", tricky_points(), tricky_triangles());
  write_ply(dir + "/b.ply", tricky_points(), tricky_triangles(), sample_properties(), {"x"}, true);
  write_ply(dir + "/a.ply", tricky_points(), tricky_triangles(), sample_properties(), {"x"}, false);
  for (const std::string name : {"m.off", "m.obj", "b.ply", "a.ply"}) {
    SCOPED_TRACE(name);
    std::vector<CgalPoint> pts;
    std::vector<std::vector<std::size_t>> polys;
    ASSERT_TRUE(CGAL::IO::read_polygon_soup(dir + "/" + name, pts, polys));
    std::vector<Vec3> points;
    for (const auto& p : pts) points.push_back({p.x(), p.y(), p.z()});
    EXPECT_TRUE(same_points(points, tricky_points()));
    const std::vector<Tri> tris = tricky_triangles();
    ASSERT_EQ(polys.size(), tris.size());
    for (std::size_t f = 0; f < polys.size(); ++f)
      EXPECT_EQ(polys[f], (std::vector<std::size_t>(tris[f].begin(), tris[f].end())));
  }
}

// ---------------------------------------------------------------------------
// Polygons, duplicates, format variants.

TEST(Polygons, OffQuadAndPentagonAreFanned) {
  const std::string path = scratch("fan.off",
                                   "OFF\n8 3 0\n"
                                   "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n3 1 0\n2 2 0\n1.5 3 0\n"
                                   "4 0 1 2 3\n5 4 5 6 7 2\n3 1 4 2\n");
  const Mesh m = read_mesh(path);
  EXPECT_EQ(m.file_faces, 3u);
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}, {4, 7, 2}, {1, 4, 2}}));
  EXPECT_EQ(m.source_face, (std::vector<std::uint32_t>{0, 0, 1, 1, 1, 2}));
}

TEST(Polygons, ObjQuadAndPentagonAreFanned) {
  // Corners as v, v/vt, v//vn, v/vt/vn, negative (relative) indices and tabs.
  const std::string path = scratch("fan.obj",
                                   "# a quad and a pentagon\no thing\n"
                                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                   "vt 0 0\nvn 0 0 1\n"
                                   "f 1/1 2/1/1 3//1 4\n"
                                   "v 2 0 0\nv 3 1 0\nv 2 2 0\nv 1.5 3 0\n"
                                   "g pentagon\nusemtl red\ns off\n"
                                   "f\t-4\t-3\t-2\t-1\t3\n"
                                   "f 2 5 3 # a triangle\n");
  const Mesh m = read_mesh(path);
  EXPECT_EQ(m.file_faces, 3u);
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}, {4, 7, 2}, {1, 4, 2}}));
  EXPECT_EQ(m.source_face, (std::vector<std::uint32_t>{0, 0, 1, 1, 1, 2}));
}

TEST(Polygons, DuplicateVerticesAreKept) {
  const std::string off = scratch("dup.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 0 0\n3 0 1 2\n3 0 2 3\n");
  const std::string obj = scratch("dup.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nf 1 2 3\nf 1 3 4\n");
  for (const std::string& path : {off, obj}) {
    const Mesh m = read_mesh(path);
    EXPECT_EQ(m.points.size(), 4u);
    EXPECT_EQ(m.points[1], m.points[3]);
    EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}}));
  }
}

TEST(OffVariants, CountsOnTheKeywordLine) {
  const Mesh m = read_mesh(scratch("oneline.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  EXPECT_EQ(m.points.size(), 3u);
  EXPECT_EQ(m.triangles.size(), 1u);
}

TEST(OffVariants, ColoursNormalsCommentsAndCrlf) {
  const Mesh c = read_mesh(scratch("c.off",
                                   "# leading comment\r\nCOFF\r\n# counts next\r\n3 1 3\r\n"
                                   "0 0 0 255 0 0 255\r\n1 0 0 0.5 0.5 0.5 1 # vertex 1\r\n\r\n"
                                   "0 +1 0 0 0 255 255\r\n3 0 1 2 255 0 0\r\n# trailing comment\r\n"));
  EXPECT_TRUE(same_points(c.points, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  const Mesh n = read_mesh(scratch("n.off", "NOFF\n3 1\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 2 1 0\n"));
  EXPECT_EQ(n.triangles, (std::vector<Tri>{{2, 1, 0}}));
}

TEST(OffVariants, Utf8ByteOrderMark) {
  const std::string bom = "\xEF\xBB\xBF";
  EXPECT_EQ(read_mesh(scratch("bom.off", bom + "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")).triangles.size(), 1u);
  EXPECT_EQ(read_mesh(scratch("bom.obj", bom + "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).triangles.size(), 1u);
}

TEST(GenericPly, ExtraPropertiesElementsAndTypes) {
  // float coordinates, normals and colours, an int list, an element we skip.
  const std::string path = scratch("generic.ply",
                                   "ply\nformat ascii 1.0\ncomment made by hand\nobj_info none\n"
                                   "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                                   "property float nx\nproperty uchar red\n"
                                   "element face 1\nproperty uchar flags\nproperty list uchar int vertex_indices\n"
                                   "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
                                   "0 0 0 1 255\n1 0 0 1 255\n1 1 0 1 0\n0.1 1 0 1 0\n"
                                   "7 4 0 1 2 3\n0 1\n");
  const Mesh m = read_mesh(path);
  EXPECT_TRUE(same_points(m.points, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {double(0.1f), 1, 0}}));
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}}));
}

TEST(GenericPly, BinaryBigEndian) {
  std::string s = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                  "property double z\nelement face 1\nproperty list uchar ushort vertex_index\nend_header\n";
  auto put_be = [&](std::uint64_t bits, int bytes) {
    for (int i = bytes - 1; i >= 0; --i) s += static_cast<char>((bits >> (8 * i)) & 0xff);
  };
  const std::vector<Vec3> pts = {{0.5, -0.0, 3}, {1, 2, 3}, {-1e300, 0.1, 7}};
  for (const Vec3& p : pts)
    for (double c : p) {
      std::uint64_t bits;
      std::memcpy(&bits, &c, 8);
      put_be(bits, 8);
    }
  put_be(3, 1);
  for (int v : {2, 0, 1}) put_be(v, 2);
  const Mesh m = read_mesh(scratch("be.ply", s));
  EXPECT_TRUE(same_points(m.points, pts));
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{2, 0, 1}}));
  EXPECT_MODEL_FAILS(scratch("be.ply", s), "not a tetratree PLY");
}

TEST(PlyModel, FloatCoordinatesAndVertexIndexName) {
  const std::string path = scratch("model_float.ply",
                                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                   "property float y\nproperty float z\nelement face 1\n"
                                   "property list uchar uint vertex_index\nproperty int case\nend_header\n"
                                   "0.1 0 0\n1 0 0\n0 1 0\n3 0 1 2 -3\n");
  const PlyModel model = read_ply_model(path);
  EXPECT_EQ(model.points[0][0], double(0.1f));
  EXPECT_EQ(model.faces.kase, (std::vector<std::int32_t>{-3}));
  EXPECT_TRUE(model.faces.node.empty());
}

// read_ply_model reads tetratree's family only.
TEST(PlyModel, RejectsOtherPlyFiles) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
                           "property double z\n";
  const std::string verts = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  const std::string quad = head + "element face 1\nproperty list uchar uint vertex_indices\nend_header\n" + verts +
                           "4 0 1 2 3\n";
  EXPECT_MODEL_FAILS(scratch("model_quad.ply", quad), "triangles only");
  const std::string int_list =
      head + "element face 1\nproperty list uchar int vertex_indices\nend_header\n" + verts + "3 0 1 2\n";
  EXPECT_MODEL_FAILS(scratch("model_int_list.ply", int_list), "list uchar uint");
  const std::string float_node = head +
                                 "element face 1\nproperty list uchar uint vertex_indices\nproperty float node\n"
                                 "end_header\n" +
                                 verts + "3 0 1 2 1.5\n";
  EXPECT_MODEL_FAILS(scratch("model_float_node.ply", float_node), "'node' must be uint");
  const std::string other = head +
                            "element face 1\nproperty list uchar uint vertex_indices\nproperty uint colour\n"
                            "end_header\n" +
                            verts + "3 0 1 2 1\n";
  EXPECT_MODEL_FAILS(scratch("model_other_prop.ply", other), "unexpected face property 'colour'");
  EXPECT_MODEL_FAILS(scratch("model_no_face.ply", head + "end_header\n" + verts), "not a tetratree PLY");
  EXPECT_MODEL_FAILS(scratch("model.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "not a PLY");
  // The generic reader takes the quad and the int list.
  EXPECT_EQ(read_mesh(scratch("model_quad.ply", quad)).triangles.size(), 2u);
  EXPECT_EQ(read_mesh(scratch("model_int_list.ply", int_list)).triangles.size(), 1u);
}

TEST(PlyModel, TruncatedBinaryModel) {
  const std::string dir = test::scratch_dir("model_trunc");
  write_ply(dir + "/m.ply", tricky_points(), tricky_triangles(), sample_properties(), {}, true);
  const std::string full = slurp(dir + "/m.ply");
  EXPECT_MODEL_FAILS(scratch("model_trunc.ply", full.substr(0, full.size() - 3)), "truncated");
}

// ---------------------------------------------------------------------------
// STL.

TEST(Stl, BinaryCornersMergedInOrderOfAppearance) {
  const std::string path = scratch("b.stl", binary_stl({{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                                                        {{{1, 0, 0}, {1, 1, 0}, {0, 1, 0}}}}));
  const Mesh m = read_mesh(path);
  EXPECT_TRUE(same_points(m.points, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}));
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {1, 3, 2}}));
  EXPECT_EQ(m.source_face, (std::vector<std::uint32_t>{0, 1}));
}

TEST(Stl, BinaryWhoseHeaderStartsWithSolid) {
  const std::string path =
      scratch("bsolid.stl", binary_stl({{{{0, 0, 0}, {0.1f, 0, 0}, {0, 1, 0}}}}, "solid exported by some CAD"));
  const Mesh m = read_mesh(path);
  EXPECT_TRUE(same_points(m.points, {{0, 0, 0}, {double(0.1f), 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(m.triangles.size(), 1u);
}

TEST(Stl, Ascii) {
  const std::string path = scratch("a.stl",
                                   "solid square\n"
                                   "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n"
                                   "      vertex 1 0 0\n      vertex 0 1 0\n    endloop\n  endfacet\n"
                                   "  facet normal 0 0 1\n    outer loop\n      vertex 1 0 0\n"
                                   "      vertex 1 1 0\n      vertex 0 1 0\n    endloop\n  endfacet\n"
                                   "endsolid square\n");
  const Mesh m = read_mesh(path);
  EXPECT_TRUE(same_points(m.points, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}));
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {1, 3, 2}}));
}

// ---------------------------------------------------------------------------
// Bad inputs: each gives an InputError naming the file and the problem.

TEST(BadInput, MissingFile) {
  EXPECT_READ_FAILS(test::scratch_dir("bad_missing") + "/nothing.off", "does not exist");
  EXPECT_MODEL_FAILS(test::scratch_dir("bad_missing") + "/nothing.ply", "does not exist");
}

TEST(BadInput, Directory) {
  const std::string dir = test::scratch_dir("bad_dir.off");
  EXPECT_READ_FAILS(dir, "directory");
  EXPECT_MODEL_FAILS(dir, "directory");
}

TEST(BadInput, Unreadable) {
  const std::string path = scratch("unreadable.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  fs::permissions(path, fs::perms::none);
  if (::access(path.c_str(), R_OK) == 0) {
    fs::permissions(path, fs::perms::owner_all);
    GTEST_SKIP() << "running with privileges that read any file (root)";
  }
  EXPECT_READ_FAILS(path, "cannot open");
  fs::permissions(path, fs::perms::owner_all);
}

TEST(BadInput, EmptyFile) {
  EXPECT_READ_FAILS(scratch("empty.off", ""), "empty");
  EXPECT_READ_FAILS(scratch("empty.stl", ""), "empty");
  EXPECT_MODEL_FAILS(scratch("empty.ply", ""), "empty");
}

TEST(BadInput, UnknownExtension) {
  EXPECT_READ_FAILS(scratch("mesh.xyz", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "unknown mesh format");
  EXPECT_READ_FAILS(scratch("mesh_without_extension", "OFF\n"), "no file extension");
}

TEST(BadInput, OffTruncatedInVertices) {
  EXPECT_READ_FAILS(scratch("trunc_v.off", "OFF\n10 1 0\n0 0 0\n1 0 0\n0 1 0\n"), "truncated");
  EXPECT_READ_FAILS(scratch("trunc_v.off", "OFF\n10 1 0\n0 0 0\n1 0 0\n0 1 0\n"), "10 vertices");
}

TEST(BadInput, OffTruncatedInFaces) {
  EXPECT_READ_FAILS(scratch("trunc_f.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "truncated");
  EXPECT_READ_FAILS(scratch("trunc_count.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n"), "lists 2");
}

TEST(BadInput, OffWithoutCounts) {
  EXPECT_READ_FAILS(scratch("no_counts.off", "OFF\n# nothing\n"), "truncated");
  EXPECT_READ_FAILS(scratch("bad_counts.off", "OFF\n3 x 0\n"), "bad OFF counts");
}

TEST(BadInput, OffMoreDataThanAnnounced) {
  EXPECT_READ_FAILS(scratch("extra.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 2 1 0\n"),
                    "unexpected data");
}

TEST(BadInput, NotAnOffFile) {
  EXPECT_READ_FAILS(scratch("garbage.off", "hello world\n1 2 3\n"), "not an OFF file");
  EXPECT_READ_FAILS(scratch("binary.off", "OFF BINARY\n"), "binary OFF");
  EXPECT_READ_FAILS(scratch("4off.off", "4OFF\n"), "not supported");
}

TEST(BadInput, UnparsableCoordinate) {
  EXPECT_READ_FAILS(scratch("bad_coord.off", "OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n"), "line 4");
  EXPECT_READ_FAILS(scratch("bad_coord.obj", "v 0 0 0\nv 1 0,5 0\nv 0 1 0\nf 1 2 3\n"), "bad coordinate");
  EXPECT_READ_FAILS(scratch("short_v.obj", "v 0 0\n"), "fewer than 3 coordinates");
}

TEST(BadInput, NanCoordinate) {
  EXPECT_READ_FAILS(scratch("nan.off", "OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n"), "vertex 1 ");
  EXPECT_READ_FAILS(scratch("nan.off", "OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n"), "non-finite");
}

TEST(BadInput, InfiniteCoordinate) {
  // OBJ counts vertices from 1, and so does the message.
  EXPECT_READ_FAILS(scratch("inf.obj", "v 0 0 0\nv 1 0 0\nv -inf 1 0\nf 1 2 3\n"), "vertex 3 has a non-finite");
  EXPECT_READ_FAILS(scratch("overflow.off", "OFF\n3 1 0\n0 0 0\n1e999 0 0\n0 1 0\n3 0 1 2\n"), "non-finite");
}

TEST(BadInput, FaceIndexOutOfRange) {
  EXPECT_READ_FAILS(scratch("range.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 7\n"),
                    "face 1: vertex index 7 is out of range");
  EXPECT_READ_FAILS(scratch("negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"), "out of range");
}

TEST(BadInput, ObjIndexOnePastTheEnd) {
  // CGAL 5.5's read_OBJ accepts this one (its check is off by one).
  EXPECT_READ_FAILS(scratch("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
                    "face 0: vertex index 4 is out of range");
}

TEST(BadInput, ObjIndexZeroOrBeforeTheFirstVertex) {
  EXPECT_READ_FAILS(scratch("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "index 0 is invalid");
  EXPECT_READ_FAILS(scratch("relative.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n"), "out of range");
  EXPECT_READ_FAILS(scratch("bad_ref.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"), "bad vertex reference");
}

TEST(BadInput, FaceWithFewerThanThreeVertices) {
  EXPECT_READ_FAILS(scratch("two.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n"),
                    "face 1 has 2 vertices");
  EXPECT_READ_FAILS(scratch("two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"), "at least 3");
  EXPECT_READ_FAILS(scratch("none.obj", "v 0 0 0\nf\n"), "face 0 has 0 vertices");
}

TEST(BadInput, NoFaces) {
  EXPECT_READ_FAILS(scratch("points.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "no faces");
  EXPECT_READ_FAILS(scratch("nothing.off", "OFF\n0 0 0\n"), "no faces");
  EXPECT_READ_FAILS(scratch("points.obj", "v 0 0 0\nv 1 0 0\n"), "no faces");
  EXPECT_READ_FAILS(scratch("comments.obj", "# only a comment\n"), "no faces");
  EXPECT_READ_FAILS(scratch("empty_solid.stl", "solid nothing\nendsolid nothing\n"), "no faces");
}

TEST(BadInput, StlBinaryTruncated) {
  const std::string full = binary_stl({{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}, {{{1, 0, 0}, {1, 1, 0}, {0, 1, 0}}}});
  EXPECT_READ_FAILS(scratch("trunc_b.stl", full.substr(0, full.size() - 10)), "truncated binary STL");
  EXPECT_READ_FAILS(scratch("extra_b.stl", full + "xx"), "extra data");
  // A damaged binary file whose header starts with "solid" is still told binary.
  const std::string solid = binary_stl({{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}}, "solid binary");
  EXPECT_READ_FAILS(scratch("trunc_bsolid.stl", solid.substr(0, solid.size() - 1)), "truncated binary STL");
}

TEST(BadInput, StlBinaryNonFinite) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // The NaN corner follows an ordinary one: a map-based merge could swallow it.
  EXPECT_READ_FAILS(scratch("nan_b.stl", binary_stl({{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                                                     {{{1, 0, 0}, {nan, 1, 0}, {0, 1, 0}}}})),
                    "facet 1, corner 1 has a non-finite coordinate");
}

TEST(BadInput, StlAsciiTruncated) {
  EXPECT_READ_FAILS(scratch("trunc_a.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0"),
                    "truncated");
  EXPECT_READ_FAILS(scratch("noend_a.stl", "solid s\n"), "truncated");
  EXPECT_READ_FAILS(scratch("bad_a.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n"),
                    "bad vertex coordinate");
}

TEST(BadInput, NotAnStlFile) { EXPECT_READ_FAILS(scratch("short.stl", "hello"), "not an STL file"); }

TEST(BadInput, PlyTruncated) {
  const std::string dir = test::scratch_dir("bad_ply_trunc");
  write_ply(dir + "/b.ply", tricky_points(), tricky_triangles(), {}, {}, true);
  write_ply(dir + "/a.ply", tricky_points(), tricky_triangles(), {}, {}, false);
  const std::string b = slurp(dir + "/b.ply"), a = slurp(dir + "/a.ply");
  EXPECT_READ_FAILS(scratch("trunc_b.ply", b.substr(0, b.size() - 1)), "truncated file: the data ends in face 3");
  EXPECT_READ_FAILS(scratch("trunc_v_b.ply", b.substr(0, b.find("end_header\n") + 11 + 30)), "ends in vertex 1");
  EXPECT_READ_FAILS(scratch("trunc_a.ply", a.substr(0, a.size() - 4)), "truncated");
  EXPECT_READ_FAILS(scratch("trunc_h.ply", b.substr(0, b.find("end_header"))), "no 'end_header'");
}

TEST(BadInput, PlyHugeListLength) {
  // A corrupt list length must not make the reader allocate for it.
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 1\n"
                  "property list uint uint vertex_indices\nend_header\n";
  s += std::string("\xff\xff\xff\xf0", 4) + std::string(8, '\0');
  EXPECT_READ_FAILS(scratch("huge_list.ply", s), "truncated");
}

TEST(BadInput, PlyBadHeader) {
  EXPECT_READ_FAILS(scratch("prop_first.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n"),
                    "'property' before any 'element'");
  EXPECT_READ_FAILS(scratch("bad_type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\n"),
                    "unknown property type");
  EXPECT_READ_FAILS(scratch("no_format.ply", "ply\nelement vertex 0\nend_header\n"), "no 'format'");
  EXPECT_READ_FAILS(scratch("not_ply.ply", "OFF\n"), "not a PLY file");
  EXPECT_READ_FAILS(scratch("no_z.ply",
                            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                            "end_header\n0 0\n"),
                    "no property 'z'");
}

TEST(BadInput, PlyNonFiniteCoordinate) {
  const std::string dir = test::scratch_dir("bad_ply_nan");
  std::vector<Vec3> pts = tricky_points();
  write_ply(dir + "/b.ply", pts, tricky_triangles(), {}, {}, true);
  std::string b = slurp(dir + "/b.ply");
  // Overwrite vertex 2's y (bytes 8..15 of that vertex) with a NaN.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(&b[b.find("end_header\n") + 11 + 2 * 24 + 8], &nan, 8);
  EXPECT_READ_FAILS(scratch("nan_b.ply", b), "vertex 2 has a non-finite coordinate (nan)");
  EXPECT_MODEL_FAILS(scratch("nan_b.ply", b), "vertex 2 has a non-finite");
  const std::string a = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                        "0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n";
  EXPECT_READ_FAILS(scratch("inf_a.ply", a), "vertex 2 has a non-finite coordinate (inf)");
}

TEST(BadInput, PlyFaceIndexOutOfRange) {
  const std::string a = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                        "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n";
  EXPECT_READ_FAILS(scratch("range.ply", a), "face 0: vertex index 9 is out of range");
}

TEST(BadInput, PlyBadValueOrExtraData) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_READ_FAILS(scratch("bad_value.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n"), "line 13: bad value");
  EXPECT_READ_FAILS(scratch("bad_count.ply", head + "0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n"), "bad value '300'");
  EXPECT_READ_FAILS(scratch("extra.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n"), "unexpected data");
}

// Every prefix and random corruptions of valid files in each format: either a
// mesh or an InputError, never another exception or a crash.
TEST(BadInput, EveryTruncationAndCorruptionIsAnInputError) {
  const std::string dir = test::scratch_dir("bad_fuzz");
  write_off(dir + "/m.off", tricky_points(), tricky_triangles());
  write_obj(dir + "/m.obj", tricky_points(), tricky_triangles());
  write_ply(dir + "/b.ply", tricky_points(), tricky_triangles(), sample_properties(), {"c"}, true);
  write_ply(dir + "/a.ply", tricky_points(), tricky_triangles(), sample_properties(), {"c"}, false);
  const std::vector<std::pair<std::string, std::string>> files = {
      {"m.off", slurp(dir + "/m.off")},
      {"m.obj", slurp(dir + "/m.obj")},
      {"b.ply", slurp(dir + "/b.ply")},
      {"a.ply", slurp(dir + "/a.ply")},
      {"b.stl", binary_stl({{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}, {{{1, 0, 0}, {1, 1, 0}, {0, 1, 0}}}})},
      {"a.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                "endloop\nendfacet\nendsolid s\n"}};
  unsigned seed = 12345;
  auto random = [&] { return seed = seed * 1103515245u + 12345u, (seed >> 16) & 0x7fff; };
  auto survives = [&](const std::string& path) {
    try {
      (void)read_mesh(path);
      if (path.find(".ply") != std::string::npos) (void)read_ply_model(path);
    } catch (const InputError&) {
    }
  };
  for (const auto& [name, content] : files) {
    SCOPED_TRACE(name);
    const std::string path = dir + "/fuzz_" + name;
    for (std::size_t n = 0; n < content.size(); ++n) {
      std::ofstream(path, std::ios::binary | std::ios::trunc) << content.substr(0, n);
      EXPECT_NO_THROW(survives(path)) << "prefix of " << n << " bytes";
    }
    const char replacements[] = {'\0', '\xff', ' ', '\n', '-', '9', '.', 'e', '#', '/'};
    for (int round = 0; round < 300; ++round) {
      std::string bad = content;
      for (int k = 0; k < 3; ++k) bad[random() % bad.size()] = replacements[random() % sizeof replacements];
      std::ofstream(path, std::ios::binary | std::ios::trunc) << bad;
      EXPECT_NO_THROW(survives(path)) << "corruption round " << round;
    }
  }
}

// ---------------------------------------------------------------------------
// Atomic writing.

TEST(AtomicFile, UncommittedLeavesNothing) {
  const std::string dir = test::scratch_dir("atomic_uncommitted");
  {
    AtomicFile file(dir + "/out.ply");
    std::ofstream(file.temp_path()) << "partial";
    EXPECT_TRUE(fs::exists(file.temp_path()));
    EXPECT_EQ(fs::path(file.temp_path()).parent_path(), fs::path(dir));
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(AtomicFile, CommitReplacesTheTarget) {
  const std::string dir = test::scratch_dir("atomic_commit");
  const std::string target = dir + "/out.txt";
  std::ofstream(target) << "old";
  {
    AtomicFile a(target), b(target);
    EXPECT_NE(a.temp_path(), b.temp_path());
    std::ofstream(a.temp_path()) << "new";
    EXPECT_EQ(slurp(target), "old");
    a.commit();
  }
  EXPECT_EQ(slurp(target), "new");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicFile, WriterIntoMissingDirectoryThrows) {
  const std::string path = test::scratch_dir("atomic_missing") + "/no/such/dir/out";
  const std::vector<std::function<void()>> writers = {
      [&] { write_ply(path + ".ply", tricky_points(), tricky_triangles(), {}, {}, true); },
      [&] { write_off(path + ".off", tricky_points(), tricky_triangles()); },
      [&] { write_obj(path + ".obj", tricky_points(), tricky_triangles()); },
      [&] { write_mesh(path + ".ply", tricky_points(), tricky_triangles()); },
      [&] { AtomicFile file(path); }};
  for (const auto& write : writers) {
    try {
      write();
      ADD_FAILURE() << "no exception";
    } catch (const OutputError& e) {
      EXPECT_NE(std::string(e.what()).find("cannot create file"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("/no/such/dir/out"), std::string::npos) << e.what();
    }
  }
}

TEST(AtomicFile, FailedWriteLeavesTargetUntouched) {
  // The target is a non-empty directory: the final rename fails.
  const std::string dir = test::scratch_dir("atomic_failed");
  const std::string target = dir + "/out.ply";
  fs::create_directory(target);
  std::ofstream(target + "/keep") << "kept";
  EXPECT_THROW(write_ply(target, tricky_points(), tricky_triangles(), {}, {}, true), OutputError);
  EXPECT_EQ(slurp(target + "/keep"), "kept");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // no temporary left
}

// ---------------------------------------------------------------------------
// The test meshes.

TEST(TestMeshes, ReadsEveryTestMeshLikeCgal) {
  const std::vector<std::string> meshes = test::all_test_meshes();
  ASSERT_FALSE(meshes.empty());
  for (const std::string& path : meshes) {
    SCOPED_TRACE(path);
    const Mesh m = read_mesh(path);
    EXPECT_GT(m.points.size(), 0u);
    EXPECT_GT(m.triangles.size(), 0u);
    EXPECT_EQ(m.source_face.size(), m.triangles.size());
    // Same points (bit for bit) and faces as CGAL's reader.
    std::vector<CgalPoint> pts;
    std::vector<std::vector<std::size_t>> polys;
    ASSERT_TRUE(CGAL::IO::read_polygon_soup(path, pts, polys));
    ASSERT_EQ(pts.size(), m.points.size());
    for (std::size_t i = 0; i < pts.size(); ++i)
      ASSERT_TRUE(same_bits(pts[i].x(), m.points[i][0]) && same_bits(pts[i].y(), m.points[i][1]) &&
                  same_bits(pts[i].z(), m.points[i][2]))
          << "point " << i;
    ASSERT_EQ(polys.size(), m.file_faces);
    if (m.triangles.size() == polys.size()) {  // all triangles: the faces are the triangles
      for (std::size_t f = 0; f < polys.size(); ++f)
        ASSERT_EQ(polys[f], (std::vector<std::size_t>(m.triangles[f].begin(), m.triangles[f].end())));
    }
  }
}

TEST(TestMeshes, Sphere966) {
  const Mesh m = read_mesh(std::string(TETRATREE_SOURCE_DIR) + "/data/meshes/sphere966.off");
  EXPECT_EQ(m.points.size(), 926u);
  EXPECT_EQ(m.triangles.size(), 1848u);
  EXPECT_EQ(m.file_faces, 1848u);
  const auto box = bounding_box(m);
  for (int k = 0; k < 3; ++k) EXPECT_LT(box[0][k], box[1][k]);
}

TEST(Mesh, BoundingBox) {
  Mesh m;
  m.points = {{1, -2, 3}, {-1, 5, 0}, {0, 0, 7}};
  const auto box = bounding_box(m);
  EXPECT_EQ(box[0], (Vec3{-1, -2, 0}));
  EXPECT_EQ(box[1], (Vec3{1, 5, 7}));
  EXPECT_THROW(bounding_box(Mesh{}), InternalError);
}


// ---------------------------------------------------------------------------
// Hostile inputs (issue 9): each fails fast, with one short line naming the file.

// Runs `read` on `path` and returns the InputError's message ("" if none),
// failing the test if it takes longer than `seconds`.
std::string message_within(const std::string& path, double seconds) {
  const auto start = std::chrono::steady_clock::now();
  std::string message;
  try {
    (void)read_mesh(path);
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), seconds) << path;
  return message;
}

TEST(Hostile, PlyElementWithoutPropertiesAndHugeCountDoesNotSpin) {
  const std::string tail =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string ascii =
      scratch("empty_element_a.ply", "ply\nformat ascii 1.0\nelement junk 9000000000000000000\n" + tail +
                                         "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  std::string body;
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) body.append(reinterpret_cast<const char*>(&v), 4);
  body += '\3';
  for (std::int32_t i : {0, 1, 2}) body.append(reinterpret_cast<const char*>(&i), 4);
  const std::string binary = scratch(
      "empty_element_b.ply", "ply\nformat binary_little_endian 1.0\nelement junk 9000000000000000000\n" + tail + body);
  for (const std::string& path : {ascii, binary}) {
    const auto start = std::chrono::steady_clock::now();
    const Mesh m = read_mesh(path);
    EXPECT_EQ(m.triangles.size(), 1u);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  }
}

// A header announcing 4294967295 vertices in a file larger than the reader's
// first read fails on the header's claim, before the rest is read.
TEST(Hostile, HeaderClaimBeyondTheFileSizeFailsBeforeReading) {
  std::string vertices;
  while (vertices.size() < (1 << 17)) vertices += "0.125 0.25 0.5\n";
  const std::string off = scratch("claim.off", "OFF\n4294967295 1 0\n" + vertices);
  EXPECT_NE(message_within(off, 1.0).find("the header announces 4294967295 vertices and 1 faces"), std::string::npos);
  const std::string ply = scratch("claim.ply",
                                  "ply\nformat ascii 1.0\nelement vertex 4294967295\nproperty float x\n"
                                  "property float y\nproperty float z\nend_header\n" + vertices);
  EXPECT_NE(message_within(ply, 1.0).find("the header announces 4294967295 vertex"), std::string::npos);
}

// A sparse 2 GB file (all zeros) is rejected from its first bytes, whatever
// its extension, without reading (or allocating) 2 GB.
TEST(Hostile, SparseTwoGigabyteFileFailsFast) {
  const std::string dir = test::scratch_dir("hostile_sparse");
  for (const std::string ext : {".off", ".obj", ".ply", ".stl"}) {
    const std::string path = dir + "/sparse" + ext;
    { std::ofstream(path, std::ios::binary); }
    fs::resize_file(path, std::uintmax_t(2) << 30);
    const std::string m = message_within(path, 2.0);
    EXPECT_NE(m.find("sparse" + ext), std::string::npos) << m;
    EXPECT_LT(m.size(), 300u) << m;
    fs::remove(path);
  }
}

// Messages quote at most 32 characters of a token, unprintable bytes as '?'.
TEST(Hostile, MessagesNeverEchoWholeTokens) {
  const std::string junk = std::string(100000, 'x') + std::string("\0\1", 2) + "y";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"long_kw.off", junk + "\n3 1 0\n"},
      {"long_coord.off", "OFF\n3 1 0\n" + junk + " 0 0\n"},
      {"long_ref.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 " + junk + "\n"},
      {"long_element.ply", "ply\nformat ascii 1.0\nelement " + junk + " 1\nelement " + junk + " 1\nend_header\n"},
      {"long_prop.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float " + junk + "\nproperty float " +
                            junk + "\nend_header\n"},
      {"long_type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty " + junk + " x\nend_header\n"},
      {"long_solid.stl", "solid a\n" + junk + "\n"},
  };
  for (const auto& [name, content] : files) {
    SCOPED_TRACE(name);
    const std::string m = message_within(scratch(name, content), 2.0);
    EXPECT_FALSE(m.empty());
    EXPECT_LT(m.size(), 400u) << m.substr(0, 400);
    EXPECT_EQ(m.find('\0'), std::string::npos);
  }
}

// The OFF fast path reads the same doubles as the general one: values that
// take every branch (a '+', out of range, subnormal, 17 digits, exponent).
TEST(Hostile, OffFastAndGeneralPathsAgree) {
  const std::string path = scratch("paths.off",
                                   "OFF\n6 2 0\n+1 2 3\n1e-320 -0 4.9406564584124654e-324\n"
                                   "0.30000000000000004 1e400 -1e-400\n1.7976931348623157e308 2 3 # c\n"
                                   "\t7 8 9 1 1 1 1\n1E2 2e+1 .5\n3 0 1 2\n+3 3 4 5 1 2 3\n");
  // 1e400 is infinite: the mesh check reports it with its vertex.
  EXPECT_READ_FAILS(path, "vertex 2 has a non-finite coordinate");
  const std::string finite = scratch("paths_finite.off",
                                     "OFF\n5 2 0\n+1 2 3\n1e-320 -0 4.9406564584124654e-324\n"
                                     "0.30000000000000004 1 -1e-400\n1.7976931348623157e308 2 3 # c\n"
                                     "\t7 8 9 1 1 1 1\n3 0 1 2\n+3 3 4 1 1 2 3\n");
  const Mesh f = read_mesh(finite);
  EXPECT_TRUE(same_points(f.points, {{1, 2, 3},
                                     {1e-320, -0.0, 4.9406564584124654e-324},
                                     {0.30000000000000004, 1, -0.0},
                                     {1.7976931348623157e308, 2, 3},
                                     {7, 8, 9}}));
  EXPECT_EQ(f.triangles, (std::vector<Tri>{{0, 1, 2}, {3, 4, 1}}));
}

// Face records: the digit loop reads what from_chars reads (18 digits at
// most; a '+', 19 digits, an overflow or a letter go to the general path).
TEST(Hostile, OffFaceIndicesFastAndGeneralPathsAgree) {
  const Mesh m = read_mesh(scratch("ints.off",
                                   "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n"
                                   "3 000000000000000003 +1 0000000000000000002\n 3\t-0 3 1 7 7 7\n"));
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {3, 1, 2}, {0, 3, 1}}));
  EXPECT_READ_FAILS(scratch("big.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99999999999999999999\n"),
                    "face 0: bad vertex index '99999999999999999999'");
  EXPECT_READ_FAILS(scratch("neg.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -000000000000000002\n"),
                    "face 0: vertex index -2 is out of range");
  EXPECT_READ_FAILS(scratch("letter.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2x\n"),
                    "face 0: bad vertex index '2x'");
}

}  // namespace
}  // namespace tetratree
