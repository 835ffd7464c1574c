// Tests of the pictures (render component), checking what a person would
// see: the picture's size, background and mesh both present, the colour of
// each drawn triangle's leaf at its pixels, green shared triangles where the
// tree split them and none where it did not, leaf colours distinct across
// shared faces (adjacency checked against exact point location), and the same
// PNG bytes on every run.
#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "tetratree/io/mesh_io.h"
#include "tetratree/numbers/exact.h"
#include "tetratree/remesh/remesh.h"
#include "tetratree/render/colors.h"
#include "tetratree/render/image.h"
#include "tetratree/render/raster.h"
#include "tetratree/tree/locate.h"
#include "test_support.h"

namespace tetratree {
namespace {

Mesh sphere() { return read_mesh(test::repo_mesh_dir() + "/sphere966.off"); }

Model sphere_model(int depth) {
  static std::map<int, Model> cache;
  auto it = cache.find(depth);
  if (it == cache.end()) it = cache.emplace(depth, test::run(sphere(), Arithmetic::filtered, depth)).first;
  return it->second;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Shaded green keeps its hue: green well above red and blue (grey has them equal).
bool is_green(Rgb c) { return c[1] > 2 * c[0] && c[1] > 2 * c[2]; }

std::size_t count_green(const Image& im) {
  std::size_t n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) n += is_green(im.at(x, y));
  return n;
}

Rendering draw(const Model& m, ColorBy by, const RenderOptions& o) {
  FaceColorInput in{&m.tree, &m.node, &m.source, &m.kase, nullptr};
  return render(m.points, m.triangles, face_colors(by, in), o);
}

TEST(Render, PictureHasItsSizeTheBackgroundAndTheMesh) {
  const Model m = sphere_model(3);
  ASSERT_TRUE(test::verify_result(m, sphere()).ok());
  RenderOptions o;
  o.width = 320;
  o.height = 200;
  const Rendering r = draw(m, ColorBy::leaf, o);
  EXPECT_EQ(r.image.width, 320);
  EXPECT_EQ(r.image.height, 200);
  ASSERT_EQ(r.image.rgb.size(), 320u * 200 * 3);
  std::size_t background = 0, mesh = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 320; ++x) {
      const bool drawn = r.id_at(x, y) >= 0;
      mesh += drawn;
      if (!drawn) {
        ++background;
        EXPECT_EQ(r.image.at(x, y), o.background);
      }
    }
  // A sphere fitted to the height with a 5% margin covers about
  // pi * 90^2 of the 320 x 200 pixels.
  EXPECT_GT(mesh, 0.8 * 3.14159 * 90 * 90);
  EXPECT_LT(mesh, 1.2 * 3.14159 * 90 * 90);
  EXPECT_GT(background, 320u * 200 / 3);
  EXPECT_GE(r.id_at(160, 100), 0);  // the centre shows the mesh
  EXPECT_EQ(r.id_at(0, 0), -1);     // a corner shows the background
}

// A mesh of any size is drawn: scaled by 2^-1040 (coordinates subnormal) or
// by 2^1000, a tetrahedron of small dyadic coordinates (exact at every scale)
// gives the picture of its unit-size copy, pixel for pixel (it was blank below
// about 1e-300: the spans were clamped there).
TEST(Render, AMeshOfAnySizeGivesThePictureOfItsUnitCopy) {
  const std::vector<Vec3> unit = {{-1, -0.5, -0.25}, {1, -0.5, 0.5}, {0.25, 1, -0.5}, {0, 0.125, 1}};
  const std::vector<Tri> tris = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  const std::vector<Rgb> colors = {{200, 30, 30}, {30, 200, 30}, {30, 30, 200}, {200, 200, 30}};
  RenderOptions o;
  o.width = 120;
  o.height = 90;
  const Rendering want = render(unit, tris, colors, o);
  std::size_t drawn = 0;
  for (std::int64_t id : want.id) drawn += id >= 0;
  EXPECT_GT(drawn, 120u * 90 / 6);
  for (int e : {-1040, -600, 600, 1000}) {
    std::vector<Vec3> pts = unit;
    for (Vec3& p : pts)
      for (double& x : p) x = std::ldexp(x, e);
    const Rendering got = render(pts, tris, colors, o);
    EXPECT_EQ(got.id, want.id) << "2^" << e;
    EXPECT_EQ(got.image.rgb, want.image.rgb) << "2^" << e;
  }
}

TEST(Render, EachPixelShowsTheColourOfTheLeafOfItsTriangle) {
  const Model m = sphere_model(3);
  RenderOptions o;
  o.width = o.height = 300;
  o.azimuth = 40;
  o.elevation = 25;
  const Rendering r = draw(m, ColorBy::leaf, o);
  const Projector pr = make_projector(m.points, m.triangles, o);
  const auto coloring = leaf_coloring(m.tree);
  std::size_t checked = 0;
  for (int y = 0; y < o.height; y += 7)
    for (int x = 0; x < o.width; x += 7) {
      const std::int64_t t = r.id_at(x, y);
      if (t < 0) continue;
      const Tri& tri = m.triangles[t];
      const Rgb want = shade(pr, m.points[tri[0]], m.points[tri[1]], m.points[tri[2]], palette(coloring.at(m.node[t])));
      EXPECT_EQ(r.image.at(x, y), want) << "pixel " << x << "," << y << " triangle " << t;
      ++checked;
    }
  EXPECT_GT(checked, 500u);
  // Re-projected centroids: a large front triangle is drawn at its centroid.
  std::size_t seen = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Tri& tri = m.triangles[t];
    Vec3 c{0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j) c[j] += m.points[tri[k]][j] / 3;
    const auto q = pr.project(c);
    const int x = static_cast<int>(q[0]), y = static_cast<int>(q[1]);
    if (x < 0 || y < 0 || x >= o.width || y >= o.height) continue;
    const std::int64_t drawn = r.id_at(x, y);
    if (drawn < 0 || static_cast<std::size_t>(drawn) != t) continue;
    EXPECT_EQ(coloring.at(m.node[drawn]), coloring.at(m.node[t]));
    ++seen;
  }
  EXPECT_GT(seen, 100u);
}

TEST(Render, SharedTrianglesAreGreenWhereTheTreeSplitThem) {
  const Mesh in = sphere();
  const Model m = sphere_model(3);
  const std::vector<bool> shared = shared_sources(in.triangles.size(), m.source, m.node);
  std::size_t n_shared = 0;
  for (bool s : shared) n_shared += s;
  EXPECT_GT(n_shared, 100u);
  std::vector<Rgb> colors(in.triangles.size());
  for (std::size_t t = 0; t < colors.size(); ++t) colors[t] = shared[t] ? kSharedGreen : kUnsharedGrey;
  RenderOptions o;
  o.width = o.height = 200;
  const Rendering before = render(in.points, in.triangles, colors, o);
  EXPECT_GT(count_green(before.image), 500u);
  // Every green pixel shows a shared input triangle, every other drawn pixel
  // an unshared one.
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x)
      if (before.id_at(x, y) >= 0) {
        EXPECT_EQ(is_green(before.image.at(x, y)), shared[before.id_at(x, y)]);
      }
  EXPECT_GT(count_green(draw(m, ColorBy::shared, o).image), 500u);
}

TEST(Render, NoGreenForAMeshInsideOneLeaf) {
  // A grid patch along +x from the apex with y > |z|: it lies in the root
  // cone (centre +x, corners (1,1,-1), (1,1,1)), which holds it all.
  std::vector<Vec3> pts;
  std::vector<Tri> tris;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j) pts.push_back({10.0, 0.5 + 0.1 * i, -0.2 + 0.1 * j});
  for (std::uint32_t i = 0; i < 4; ++i)
    for (std::uint32_t j = 0; j < 4; ++j) {
      const std::uint32_t a = i * 5 + j;
      tris.push_back({a, a + 5, a + 1});
      tris.push_back({a + 1, a + 5, a + 6});
    }
  const Mesh patch = test::make_mesh(pts, tris);
  TreeOptions to;
  to.apex_mode = ApexMode::point;
  to.apex_point = {0, 0, 0};
  const Model m = test::run(patch, Arithmetic::filtered, 1, to);
  ASSERT_TRUE(test::verify_result(m, patch).ok());
  ASSERT_EQ(std::set<NodeKey>(m.node.begin(), m.node.end()).size(), 1u);
  RenderOptions o;
  o.width = o.height = 120;
  o.azimuth = 90;  // looking down -x, at the patch's face
  o.elevation = 0;
  const Rendering r = draw(m, ColorBy::shared, o);
  std::size_t drawn = 0;
  for (std::int64_t id : r.id) drawn += id >= 0;
  EXPECT_GT(drawn, 5000u);
  EXPECT_EQ(count_green(r.image), 0u);
}

// Independent adjacency: for each face of each leaf, the point O + a + 2b
// (a, b its rays) lies inside that face and on no ray (t = 2/3 is not
// dyadic), so exact location finds exactly the leaves on its two sides.
std::set<std::pair<NodeKey, NodeKey>> adjacency_by_location(const Tree& tree) {
  std::set<std::pair<NodeKey, NodeKey>> out;
  for (NodeKey leaf : tree.leaves()) {
    const Cone c = tree.cone(leaf);
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = c.ray[(k + 1) % 3];
      const Vec3& b = c.ray[(k + 2) % 3];
      const Vec3 p{tree.apex()[0] + a[0] + 2 * b[0], tree.apex()[1] + a[1] + 2 * b[1], tree.apex()[2] + a[2] + 2 * b[2]};
      const auto paths = locate(tree, p);
      EXPECT_EQ(paths.size(), 2u);
      if (paths.size() == 2) {
        const NodeKey u = paths[0].back().node, v = paths[1].back().node;
        out.insert({std::min(u, v), std::max(u, v)});
      }
    }
  }
  return out;
}

void expect_adjacency_and_distinct_colours(const Tree& tree) {
  const std::vector<NodeKey> leaves = tree.leaves();
  std::set<std::pair<NodeKey, NodeKey>> got;
  for (const auto& [i, j] : leaf_adjacency(tree))
    got.insert({std::min(leaves[i], leaves[j]), std::max(leaves[i], leaves[j])});
  EXPECT_EQ(got, adjacency_by_location(tree));
  const auto col = leaf_coloring(tree);
  for (const auto& [u, v] : got) EXPECT_NE(col.at(u), col.at(v)) << key_to_string(u) << " " << key_to_string(v);
  EXPECT_EQ(col, leaf_coloring(tree));  // deterministic
}

TEST(Render, LeavesSharingAFaceGetDistinctColours) {
  for (RootKind roots : {RootKind::cube, RootKind::octahedron})
    for (int d = 1; d <= 3; ++d) {
      const Tree t = Tree::uniform(roots, {0.5, -0.25, 0}, d);
      const auto adj = leaf_adjacency(t);
      EXPECT_EQ(adj.size(), t.leaf_count() * 3 / 2);  // every leaf has three face neighbours
      expect_adjacency_and_distinct_colours(t);
    }
  // An adaptive tree: a leaf's face may border several smaller leaves.
  TreeOptions o;
  o.adaptive = true;
  o.max_triangles = 40;
  o.max_depth = 5;
  const Tree adaptive = build_tree(sphere(), o);
  ASSERT_FALSE(adaptive.is_uniform());
  expect_adjacency_and_distinct_colours(adaptive);
}

TEST(Render, SameBytesEveryRun) {
  const Model m = sphere_model(2);
  RenderOptions o;
  o.width = 160;
  o.height = 120;
  o.edges = true;
  const std::string dir = test::scratch_dir("render_bytes");
  write_png(dir + "/a.png", draw(m, ColorBy::leaf, o).image);
  write_png(dir + "/b.png", draw(sphere_model(2), ColorBy::leaf, o).image);
  const std::string a = file_bytes(dir + "/a.png");
  ASSERT_GT(a.size(), 100u);
  EXPECT_EQ(a, file_bytes(dir + "/b.png"));
  const Image back = read_png(dir + "/a.png");
  EXPECT_EQ(back.rgb, draw(m, ColorBy::leaf, o).image.rgb);
  EXPECT_EQ(a.find("tIME"), std::string::npos);
}

TEST(Render, CommandLine) {
  const std::string dir = test::scratch_dir("render_cli");
  const std::string mesh = test::repo_mesh_dir() + "/sphere966.off";
  auto r = test::run_cli({"render", mesh, "--depth", "2", "--before-after", "--size", "150x100", "-o", dir + "/ba.png"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Image ba = read_png(dir + "/ba.png");
  EXPECT_EQ(ba.width, 300);
  EXPECT_EQ(ba.height, 100);
  EXPECT_GT(count_green(ba), 100u);
  // The same picture from the model file, with its input given.
  ASSERT_EQ(test::run_cli({"remesh", mesh, "--depth", "2", "-o", dir + "/m.ply", "--exact-out", dir + "/m.ttx"}).status, 0);
  for (const std::string& model : {dir + "/m.ttx", dir + "/m.ply"}) {
    r = test::run_cli({"render", model, "--input", mesh, "--before-after", "--size", "150x100", "-o", dir + "/ba2.png"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(read_png(dir + "/ba2.png").rgb, ba.rgb) << model;
  }
  for (const char* by : {"leaf", "root", "case", "source", "shared"}) {
    r = test::run_cli({"render", dir + "/m.ttx", "--color", by, "--edges", "--view", "10,60", "-o", dir + "/c.png"});
    EXPECT_EQ(r.status, 0) << by << ": " << r.err;
  }
  EXPECT_EQ(test::run_cli({"render", mesh, "--size", "0x5", "-o", dir + "/x.png"}).status, 2);
  EXPECT_EQ(test::run_cli({"render", mesh, "--view", "a,b", "-o", dir + "/x.png"}).status, 2);
  EXPECT_EQ(test::run_cli({"render", mesh, "-o", dir + "/x.jpg"}).status, 2);
  EXPECT_EQ(test::run_cli({"render", dir + "/m.ttx", "--before-after", "-o", dir + "/x.png"}).status, 2);
  r = test::run_cli({"render", dir + "/missing.off", "-o", dir + "/x.png"});
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.png"));
  // A mesh whose only triangle has zero area: its model is empty, and a blank
  // picture (written before, exit 0) would pass for a drawing.
  const std::string flat = test::write_scratch("render_flat.off", "OFF\n3 1 0\n0 0 0\n1 1 1\n2 2 2\n3 0 1 2\n");
  r = test::run_cli({"render", flat, "-o", dir + "/x.png"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("nothing to draw: the model has no triangles"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.png"));
}

// `remesh --face-colors leaf` writes the colours render() uses, read back
// with the PLY (binary and ASCII).
TEST(Render, PlyFaceColoursAreTheLeafColours) {
  const std::string dir = test::scratch_dir("ply_colours");
  const std::string mesh = test::repo_mesh_dir() + "/sphere966.off";
  const Model m = sphere_model(2);
  const FaceColorInput in{&m.tree, &m.node, &m.source, &m.kase, nullptr};
  const std::vector<Rgb> want = face_colors(ColorBy::leaf, in);
  for (const bool ascii : {false, true}) {
    std::vector<std::string> args{"remesh", mesh, "--depth", "2", "-o", dir + "/c.ply", "--face-colors", "leaf"};
    if (ascii) args.push_back("--ascii");
    const auto r = test::run_cli(args);
    ASSERT_EQ(r.status, 0) << r.err;
    const PlyModel ply = read_ply_model(dir + "/c.ply");
    ASSERT_EQ(ply.faces.color.size(), m.triangles.size());
    EXPECT_EQ(std::vector<NodeKey>(ply.faces.node.begin(), ply.faces.node.end()), m.node);
    for (std::size_t t = 0; t < want.size(); ++t) ASSERT_EQ(ply.faces.color[t], want[t]) << "triangle " << t;
  }
  EXPECT_EQ(test::run_cli({"remesh", mesh, "-o", dir + "/c.off", "--face-colors", "leaf"}).status, 2);
  EXPECT_EQ(test::run_cli({"remesh", mesh, "-o", dir + "/c.ply", "--face-colors", "bogus"}).status, 2);
}

std::vector<std::string> csv_lines(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

// The plots of `table` and `study` (gnuplot): the PNGs and their CSV data.
TEST(Plots, TableDrawsGrowthAndCasesForSeveralMeshes) {
  const std::string dir = test::scratch_dir("plot_table");
  const std::string a = test::repo_mesh_dir() + "/sphere966.off", b = test::repo_mesh_dir() + "/mesh_with_border.off";
  const auto r = test::run_cli({"table", a, b, "--depths", "1-3", "--format", "csv", "--plot", dir + "/growth.png"});
  ASSERT_EQ(r.status, 0) << r.err;
  // The table itself: one header, three rows per mesh; DESIGN §5's figures.
  const auto lines = csv_lines(dir + "/growth.csv");
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(lines[0], "mesh,depth,tt_generated,final_triangles,final_points");
  EXPECT_EQ(lines[3], "sphere966.off,3,504,8576,4290");
  EXPECT_EQ(lines[6], "mesh_with_border.off,3,504,3950,2044");
  EXPECT_NE(r.out.find("mesh_with_border.off,2,120,2400,1255"), std::string::npos) << r.out;
  const auto cases = csv_lines(dir + "/growth_cases.csv");
  ASSERT_EQ(cases.size(), 7u);
  EXPECT_EQ(cases[0].rfind("mesh,depth,pairs,percent_whole", 0), 0u) << cases[0];
  for (const char* png : {"/growth.png", "/growth_cases.png"}) {
    const Image im = read_png(dir + png);
    EXPECT_GT(im.width, 400) << png;
    EXPECT_GT(im.height, 300) << png;
  }
  EXPECT_EQ(test::run_cli({"table", a, "--plot", dir + "/growth.svg"}).status, 2);
  // The table and its four plot files are one run's outputs: all or nothing.
  const std::string bad = test::scratch_dir("plot_table_bad");
  std::filesystem::create_directory(bad + "/g_cases.png");
  const auto f = test::run_cli({"table", a, "--depths", "1", "-o", bad + "/t.md", "--plot", bad + "/g.png"});
  EXPECT_EQ(f.status, 1) << f.err;
  EXPECT_NE(f.err.find("g_cases.png"), std::string::npos) << f.err;
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(bad)) entries += e.path().filename() != "g_cases.png";
  EXPECT_EQ(entries, 0u);
}

TEST(Plots, StudyDrawsTheFastPathsWrongShares) {
  const std::string dir = test::scratch_dir("plot_study");
  const auto r = test::run_cli({"study", "--size", "20", "--depth", "2", "--no-oracle", "--meshes",
                                test::repo_mesh_dir() + "/mesh_with_border.off", "--plot", dir + "/study.png"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto lines = csv_lines(dir + "/study.csv");
  ASSERT_GE(lines.size(), 13u);
  EXPECT_EQ(lines[0], "family,input_vertices,wrongly_located,percent_vertices,pairs,classified_differently,percent_pairs");
  EXPECT_EQ(lines[1].rfind("vertices_on_faces,60,", 0), 0u) << lines[1];
  const Image im = read_png(dir + "/study.png");
  EXPECT_EQ(im.width, 1000);
  EXPECT_EQ(im.height, 600);
}

}  // namespace
}  // namespace tetratree
