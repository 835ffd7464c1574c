// Tests of the tetratree command line, run as a user runs it: `info` and
// `locate` on every test mesh, every bad input for every subcommand that reads
// a mesh (one-line message naming the file, non-zero exit, no output file, no
// temporary left), bad options, and --help.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tetratree/numbers/exact.h"
#include "tetratree/tree/locate.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/tree/tree.h"
#include "test_support.h"
#include "tetratree/io/model_io.h"

namespace fs = std::filesystem;

namespace tetratree {
namespace {

using test::run_cli;
using test::RunResult;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

// The line of `text` starting with `prefix` ("" if none).
std::string line_starting(const std::string& text, const std::string& prefix) {
  for (const auto& l : lines_of(text))
    if (l.rfind(prefix, 0) == 0) return l;
  return "";
}

std::string describe(const RunResult& r) {
  return "status " + std::to_string(r.status) + "\n--- stdout ---\n" + r.out.substr(0, 2000) + "\n--- stderr ---\n" +
         r.err;
}

// Non-zero exit, and stderr exactly one non-empty line, holding `must_hold`.
::testing::AssertionResult fails_with_one_line(const RunResult& r, const std::string& must_hold) {
  if (r.status == 0) return ::testing::AssertionFailure() << "exit status 0\n" << describe(r);
  if (r.status >= 128) return ::testing::AssertionFailure() << "killed by a signal\n" << describe(r);
  if (r.err.empty() || r.err.back() != '\n' || std::count(r.err.begin(), r.err.end(), '\n') != 1 || r.err == "\n")
    return ::testing::AssertionFailure() << "stderr is not exactly one line\n" << describe(r);
  if (r.err.find(must_hold) == std::string::npos)
    return ::testing::AssertionFailure() << "stderr does not contain '" << must_hold << "'\n" << describe(r);
  return ::testing::AssertionSuccess();
}

std::string fmt17(double x) {
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}
std::string point_arg(const Vec3& p) { return fmt17(p[0]) + "," + fmt17(p[1]) + "," + fmt17(p[2]); }

std::vector<std::string> dir_entries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Expected figures of the test meshes (DESIGN §5 inputs); genus from the
// Euler characteristic of those counts.
struct MeshFacts {
  std::size_t triangles, points;
  bool closed;
  int genus;
};
const std::map<std::string, MeshFacts> kFacts = {
    {"elephant.off", {5558, 2775, true, 3}},        {"sphere966.off", {1848, 926, true, 0}},
    {"fandisk.off", {12946, 6475, true, 0}},        {"knot1.off", {6400, 3200, true, 1}},
    {"mesh_with_border.off", {1014, 548, false, 0}}, {"cube-meshed.off", {1728, 866, true, 0}},
    {"camel.off", {19536, 9770, true, 0}},          {"mushroom.off", {4608, 2337, false, 0}},
    {"man.off", {34986, 17495, true, 0}},           {"fandisk_large.off", {31682, 15843, true, 0}},
};

std::string sphere() { return test::repo_mesh_dir() + "/sphere966.off"; }

// ---------------------------------------------------------------------------
// info

TEST(Cli, InfoOnEveryTestMesh) {
  const auto meshes = test::all_test_meshes();
  ASSERT_FALSE(meshes.empty());
  for (const std::string& path : meshes) {
    SCOPED_TRACE(path);
    const RunResult r = run_cli({"info", path});
    ASSERT_EQ(r.status, 0) << describe(r);
    EXPECT_EQ(r.err, "");
    for (const char* key : {"vertices:", "closed:", "manifold:", "genus:", "triangles:", "bounding box:"})
      EXPECT_NE(line_starting(r.out, key), "") << "no line '" << key << "'\n" << r.out;
    const auto it = kFacts.find(fs::path(path).filename().string());
    if (it == kFacts.end()) continue;
    const MeshFacts& f = it->second;
    EXPECT_EQ(line_starting(r.out, "vertices: ").rfind("vertices: " + std::to_string(f.points) + " ", 0), 0u)
        << r.out;
    EXPECT_EQ(line_starting(r.out, "triangles: ").rfind("triangles: " + std::to_string(f.triangles) + " ", 0), 0u)
        << r.out;
    EXPECT_EQ(line_starting(r.out, "closed: ").rfind(f.closed ? "closed: yes" : "closed: no", 0), 0u) << r.out;
    EXPECT_EQ(line_starting(r.out, "manifold: ").rfind("manifold: yes", 0), 0u) << r.out;
    EXPECT_EQ(line_starting(r.out, "genus: "), "genus: " + std::to_string(f.genus)) << r.out;
  }
}

TEST(Cli, InfoSphereIsClosedManifoldGenus0) {
  const RunResult r = run_cli({"info", sphere()});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(line_starting(r.out, "vertices: "), "vertices: 926 (926 used, 0 duplicate)");
  EXPECT_EQ(line_starting(r.out, "closed: "), "closed: yes (0 boundary edges, 0 boundary loops)");
  EXPECT_EQ(line_starting(r.out, "manifold: "), "manifold: yes (0 non-manifold edges, 0 non-manifold vertices)");
  EXPECT_EQ(line_starting(r.out, "genus: "), "genus: 0");
  EXPECT_EQ(line_starting(r.out, "euler characteristic: "), "euler characteristic: 2");
}

// A closed octahedron with a membrane across its equator: no edge of one
// triangle, but four of three, which point in solid (parity) refuses.
TEST(Cli, InfoCountsTheEdgesOfOddParity) {
  const std::string path = test::write_scratch(
      "membrane.off",
      "OFF\n6 10 0\n1 0 0\n0 1 0\n-1 0 0\n0 -1 0\n0 0 1\n0 0 -1\n"
      "3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n3 1 0 5\n3 2 1 5\n3 3 2 5\n3 0 3 5\n3 0 1 2\n3 0 2 3\n");
  RunResult r = run_cli({"info", path});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(line_starting(r.out, "closed: "), "closed: yes (0 boundary edges, 0 boundary loops)");
  EXPECT_EQ(line_starting(r.out, "edges with an odd number of triangles: "),
            "edges with an odd number of triangles: 4 (point in solid needs none)");
  r = run_cli({"info", sphere()});
  EXPECT_EQ(line_starting(r.out, "edges with an odd number of triangles: "),
            "edges with an odd number of triangles: 0 (point in solid needs none)");
  r = run_cli({"query", path, "--holes"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(line_starting(r.out, "1 hole"), "1 hole (boundary loops)") << r.out;
}

// A tetrahedron with two triangles repeating a corner (a removed triangle's
// tombstone, as an edited mesh is written, and (a, a, b)): they have no
// edges and leave the topology alone (before, the mesh read as not closed,
// with 8 edges, 2 odd and 2 non-manifold ones).
TEST(Cli, InfoLeavesTrianglesRepeatingACornerOut) {
  const std::string path = test::write_scratch(
      "tombstones.off", "OFF\n4 6 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 2 0 3\n3 2 2 2\n3 0 0 1\n");
  const RunResult r = run_cli({"info", path});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(line_starting(r.out, "triangles: "), "triangles: 6 (2 of zero area)");
  EXPECT_EQ(line_starting(r.out, "edges: "), "edges: 6");
  EXPECT_EQ(line_starting(r.out, "closed: "), "closed: yes (0 boundary edges, 0 boundary loops)");
  EXPECT_EQ(line_starting(r.out, "edges with an odd number of triangles: "),
            "edges with an odd number of triangles: 0 (point in solid needs none)");
  EXPECT_EQ(line_starting(r.out, "manifold: "), "manifold: yes (0 non-manifold edges, 0 non-manifold vertices)");
  EXPECT_EQ(line_starting(r.out, "components: "), "components: 1");
  EXPECT_EQ(line_starting(r.out, "genus: "), "genus: 0");
}

TEST(Cli, InfoMeshWithBorderIsNotClosed) {
  const RunResult r = run_cli({"info", test::repo_mesh_dir() + "/mesh_with_border.off"});
  ASSERT_EQ(r.status, 0) << describe(r);
  const std::string closed = line_starting(r.out, "closed: ");
  EXPECT_EQ(closed.rfind("closed: no (", 0), 0u) << r.out;
  EXPECT_EQ(closed.find("(0 boundary edges"), std::string::npos) << closed;
}

TEST(Cli, InfoReportsApexes) {
  const RunResult r = run_cli({"info", sphere(), "--apex", "1,2.5,-3"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(line_starting(r.out, "apex (bbox centre): "), "apex (bbox centre): (0, 0, 0)");
  EXPECT_EQ(line_starting(r.out, "apex (given): "), "apex (given): (1, 2.5, -3)");
  EXPECT_NE(line_starting(r.out, "apex (centroid): "), "");
}

// ---------------------------------------------------------------------------
// locate

// On every mesh, at depth 2, with the default apex (the bbox centre) and with
// an explicit dyadic one: the apex is in every leaf, a point on a corner ray
// in six, a point on a root face (z/x = 1/4: not a depth-2 vertex) in two, a
// generic point in one; the output lines are those of the library's locate().
// The ray and face counts need O + d exact in double: checked with rationals,
// and for the bbox apex (an arbitrary double) only asserted when it holds.
TEST(Cli, LocateOnEveryTestMesh) {
  const auto meshes = test::all_test_meshes();
  ASSERT_FALSE(meshes.empty());
  for (const std::string& path : meshes) {
    const Mesh mesh = read_mesh(path);
    for (const std::string apex_arg : {"bbox", "0.5,-0.25,0.125"}) {
      SCOPED_TRACE(path + " --apex " + apex_arg);
      const Vec3 o = apex_arg == "bbox" ? compute_apex(mesh, TreeOptions{}) : Vec3{0.5, -0.25, 0.125};
      const std::vector<Vec3> offsets = {{0, 0, 0}, {1, 1, 1}, {1, 1, 0.25}, {0.7, -0.2, 0.1}};
      const std::vector<std::size_t> expect = {96, 6, 2, 1};
      std::vector<Vec3> pts;
      std::vector<bool> exact;
      for (const Vec3& d : offsets) {
        pts.push_back({o[0] + d[0], o[1] + d[1], o[2] + d[2]});
        bool e = true;
        for (int k = 0; k < 3; ++k) e = e && (Rational(pts.back()[k]) - Rational(o[k]) == Rational(d[k]));
        exact.push_back(e || d[0] == 0.7);  // the generic point needs no exactness
      }
      if (apex_arg != "bbox") { EXPECT_TRUE(exact[1] && exact[2]); }
      std::vector<std::string> args = {"locate", path, "--depth", "2", "--apex", apex_arg};
      for (const Vec3& p : pts) {
        args.push_back("--point");
        args.push_back(point_arg(p));
      }
      const RunResult r = run_cli(args);
      ASSERT_EQ(r.status, 0) << describe(r);
      EXPECT_EQ(r.err, "");
      const std::vector<std::string> out = lines_of(r.out);
      ASSERT_FALSE(out.empty());
      const Tree tree = Tree::uniform(RootKind::cube, o, 2);
      EXPECT_EQ(out[0], "tree: " + tree.describe());
      std::size_t at = 1;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const auto paths = locate(tree, pts[i]);
        if (exact[i]) { EXPECT_EQ(paths.size(), expect[i]) << "point " << i; }
        const std::regex head("point " + std::to_string(i) + " \\(.*\\): " + std::to_string(paths.size()) +
                              " lea(f|ves|fs)");
        ASSERT_LT(at, out.size());
        EXPECT_TRUE(std::regex_match(out[at], head)) << out[at];
        for (std::size_t k = 0; k < paths.size(); ++k) {
          std::string l = "  leaf " + key_to_string(paths[k].back().node) + " (key " +
                          std::to_string(paths[k].back().node) + "):";
          for (const auto& lv : paths[k]) l += " " + key_to_string(lv.node) + "=" + to_string(lv.where);
          ASSERT_LT(at + 1 + k, out.size());
          EXPECT_EQ(out[at + 1 + k], l);
        }
        at += 1 + paths.size();
      }
      EXPECT_EQ(at, out.size()) << "extra output lines";
    }
  }
}

TEST(Cli, LocatePointOutputLines) {
  // sphere966's bbox centre is the origin.
  const RunResult r = run_cli({"locate", sphere(), "--depth", "2", "--point", "0,0,0", "--point", "1,3,5",
                               "-p", "5,5,5", "--point", "4,4,1"});
  ASSERT_EQ(r.status, 0) << describe(r);
  const auto out = lines_of(r.out);
  ASSERT_GE(out.size(), 2u);
  EXPECT_EQ(out[0], "tree: roots=cube apex=0,0,0 depth=2");
  EXPECT_TRUE(std::regex_match(out[1], std::regex("point 0 \\(0, 0, 0\\): 96 lea(f|ves|fs)"))) << out[1];
  // Every apex line: 2 levels, both "apex".
  for (std::size_t i = 2; i < 98 && i < out.size(); ++i)
    EXPECT_TRUE(std::regex_match(out[i], std::regex("  leaf r\\d+\\.\\d \\(key \\d+\\): r\\d+=apex r\\d+\\.\\d=apex")))
        << out[i];
  ASSERT_GE(out.size(), 100u);
  // (1,3,5): inside a +z root and off its internal faces (note (1,2,3) is on one).
  EXPECT_EQ(out[98], "point 1 (1, 3, 5): 1 leaf");
  EXPECT_TRUE(std::regex_match(out[99], std::regex("  leaf (r\\d+\\.\\d) \\(key \\d+\\): r\\d+=inside \\1=inside")))
      << out[99];
  ASSERT_GE(out.size(), 107u);
  EXPECT_TRUE(std::regex_match(out[100], std::regex("point 2 \\(5, 5, 5\\): 6 lea(f|ves|fs)"))) << out[100];
  for (std::size_t i = 101; i < 107; ++i)
    EXPECT_TRUE(std::regex_match(out[i], std::regex("  leaf r\\d+\\.\\d \\(key \\d+\\): r\\d+=ray\\d r\\d+\\.\\d=ray\\d")))
        << out[i];
  ASSERT_GE(out.size(), 108u);
  // (4,4,1): on the plane x = y, inside the roots' shared face; z/x = 1/4 is
  // not a depth-2 vertex of that edge, so still two leaves.
  EXPECT_TRUE(std::regex_match(out[107], std::regex("point 3 \\(4, 4, 1\\): 2 lea(f|ves|fs)"))) << out[107];
  EXPECT_EQ(out.size(), 110u) << r.out;
}

TEST(Cli, LocateReadsPointsFile) {
  const std::string dir = test::scratch_dir("cli_locate_points");
  const std::string pts = dir + "/pts.txt";
  std::ofstream(pts) << "# a comment\n0 0 0\n\n1,2,3   # trailing comment\n";
  const RunResult r = run_cli({"locate", sphere(), "--points", pts});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_NE(line_starting(r.out, "point 0 (0, 0, 0): 24 "), "") << r.out;
  EXPECT_EQ(line_starting(r.out, "point 1 (1, 2, 3): "), "point 1 (1, 2, 3): 1 leaf");
  EXPECT_EQ(line_starting(r.out, "point 2"), "");
  // A bad line: one-line error naming the points file and the line.
  std::ofstream(pts) << "0 0 0\n1 2\n";
  EXPECT_TRUE(fails_with_one_line(run_cli({"locate", sphere(), "--points", pts}), "pts.txt: line 2"));
  EXPECT_TRUE(fails_with_one_line(run_cli({"locate", sphere(), "--points", dir + "/none.txt"}), "none.txt"));
  EXPECT_TRUE(fails_with_one_line(run_cli({"locate", sphere(), "--point", "1,2,nan"}), "1,2,nan"));
}

TEST(Cli, LocateOctahedronRoots) {
  const RunResult r = run_cli({"locate", sphere(), "--roots", "octahedron", "--depth", "3", "--point", "0,0,0",
                               "--point", "0,0,7"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(line_starting(r.out, "tree: "), "tree: roots=octahedron apex=0,0,0 depth=3");
  EXPECT_NE(line_starting(r.out, "point 0 (0, 0, 0): 128 "), "") << r.out;
  EXPECT_NE(line_starting(r.out, "point 1 (0, 0, 7): 4 "), "") << r.out;
}

// ---------------------------------------------------------------------------
// Bad inputs.

struct BadInput {
  std::string name;  // test label
  std::string path;  // the input given on the command line
};

// Every bad input of DESIGN §6, each in its own file under `dir`.
std::vector<BadInput> make_bad_inputs(const std::string& dir) {
  std::vector<BadInput> v;
  auto file = [&](const std::string& label, const std::string& name, const std::string& text) {
    const std::string p = dir + "/" + name;
    std::ofstream(p, std::ios::binary) << text;
    v.push_back({label, p});
  };
  v.push_back({"missing file", dir + "/no_such_mesh.off"});
  fs::create_directory(dir + "/a_directory.off");
  v.push_back({"directory", dir + "/a_directory.off"});
  file("empty file", "empty_mesh.off", "");
  file("truncated OFF", "truncated_mesh.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n");
  file("truncated OFF faces", "truncated_faces.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  file("unknown extension", "mesh_unknown.xyz", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  file("NaN coordinate", "nan_coordinate.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
  file("infinite coordinate", "inf_coordinate.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n");
  file("face index out of range", "index_range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  file("negative face index", "index_negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n");
  file("face with 2 vertices", "two_vertex_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
  file("not OFF", "garbage.off", "hello world\n");
  file("obj index out of range", "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  file("truncated PLY", "truncated.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n");
  return v;
}

TEST(Cli, BadInputsFailWithOneLineNamingTheFile) {
  const std::string dir = test::scratch_dir("cli_bad_inputs");
  const auto bad = make_bad_inputs(dir);
  for (const BadInput& b : bad) {
    SCOPED_TRACE(b.name);
    const std::string name = fs::path(b.path).filename().string();
    EXPECT_TRUE(fails_with_one_line(run_cli({"info", b.path}), name)) << "info";
    EXPECT_TRUE(fails_with_one_line(run_cli({"locate", b.path, "--point", "0,0,0"}), name)) << "locate";
    EXPECT_TRUE(fails_with_one_line(run_cli({"verify", sphere(), "--input", b.path}), name)) << "verify --input";
    EXPECT_TRUE(fails_with_one_line(run_cli({"render", b.path, "-o", dir + "/pic.png"}), name)) << "render";
    EXPECT_TRUE(fails_with_one_line(run_cli({"table", sphere(), b.path, "--depths", "1"}), name)) << "table";
    EXPECT_FALSE(fs::exists(dir + "/pic.png"));
  }
}

TEST(Cli, RemeshOfBadInputWritesNoFile) {
  const std::string dir = test::scratch_dir("cli_bad_remesh");
  const auto bad = make_bad_inputs(dir);
  for (const BadInput& b : bad) {
    SCOPED_TRACE(b.name);
    const std::string out = test::scratch_dir("cli_bad_remesh_out");
    const RunResult r = run_cli({"remesh", b.path, "-o", out + "/out.ply", "--stats", out + "/s.json", "--exact-out",
                                 out + "/m.ttx", "--depth", "2"});
    EXPECT_TRUE(fails_with_one_line(r, fs::path(b.path).filename().string()));
    const auto left = dir_entries(out);
    std::string names;
    for (const auto& n : left) names += n + " ";
    EXPECT_TRUE(left.empty()) << "left in the output directory: " << names;
  }
}

// The same output options on a good mesh do write all three files, and
// nothing else (the test above would pass vacuously otherwise).
TEST(Cli, RemeshOfGoodInputWritesAllOutputsAndNoTemporary) {
  const std::string out = test::scratch_dir("cli_good_remesh_out");
  const RunResult r = run_cli({"remesh", sphere(), "-o", out + "/out.ply", "--stats", out + "/s.json", "--exact-out",
                               out + "/m.ttx", "--depth", "2"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(dir_entries(out), (std::vector<std::string>{"m.ttx", "out.ply", "s.json"}));
  EXPECT_NE(r.out.find("4784 triangles / 2394 points"), std::string::npos) << r.out;  // DESIGN §5, d=2
}

// ---------------------------------------------------------------------------
// Bad options.

TEST(Cli, BadOptionsFailWithOneLine) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--depth", "0"}, "depth"},
      {{"--depth", "99"}, "depth"},
      {{"--apex", "1,2"}, "1,2"},
      {{"--apex", "1,2,3,4"}, "1,2,3,4"},
      {{"--apex", "1,2,inf"}, "1,2,inf"},
      {{"--roots", "foo"}, "foo"},
  };
  const std::string out = test::scratch_dir("cli_bad_options_out");
  for (const auto& [opts, word] : cases) {
    std::string label;
    for (const auto& o : opts) label += o + " ";
    SCOPED_TRACE(label);
    std::vector<std::string> loc = {"locate", sphere(), "--point", "0,0,0"};
    loc.insert(loc.end(), opts.begin(), opts.end());
    EXPECT_TRUE(fails_with_one_line(run_cli(loc), word)) << "locate";
    std::vector<std::string> rm = {"remesh", sphere(), "-o", out + "/out.ply", "--stats", out + "/s.json"};
    rm.insert(rm.end(), opts.begin(), opts.end());
    EXPECT_TRUE(fails_with_one_line(run_cli(rm), word)) << "remesh";
    EXPECT_TRUE(dir_entries(out).empty());
  }
  std::vector<std::string> rm = {"remesh", sphere(), "-o", out + "/out.ply", "--arith", "foo"};
  EXPECT_TRUE(fails_with_one_line(run_cli(rm), "foo")) << "remesh --arith foo";
  EXPECT_TRUE(fails_with_one_line(run_cli({"info", sphere(), "--apex", "1,2"}), "1,2")) << "info --apex 1,2";
  EXPECT_TRUE(fails_with_one_line(run_cli({"remesh", sphere(), "-o", out + "/out.xyz"}), "out.xyz"));
  EXPECT_TRUE(fails_with_one_line(run_cli({"remesh", sphere(), "-o", out + "/no/dir/out.ply"}), "out.ply"));
  EXPECT_TRUE(dir_entries(out).empty());
}

// Option values CLI11 itself rejects (not an integer, an unknown option, a
// missing input) must follow the same rule: non-zero exit, ONE line on stderr.
// CLI BUG (src/cli/main.cpp:129, `return app.exit(e);`): CLI11's handler
// prints two lines ("Could not convert: --depth = x" then "Run with --help for
// more information."), and exits 104/109/106 rather than the status 2 the
// file's header comment promises. This test fails until fixed.
TEST(Cli, OptionParseErrorsFailWithOneLine) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"remesh", sphere(), "--depth", "x"}, "--depth"},
      {{"locate", sphere(), "--depth", "1.5"}, "--depth"},
      {{"locate", sphere(), "--bogus"}, "--bogus"},
      {{"info"}, "input"},
  };
  for (const auto& [args, word] : cases) {
    std::string label;
    for (const auto& a : args) label += a + " ";
    SCOPED_TRACE(label);
    const RunResult r = run_cli(args);
    EXPECT_TRUE(fails_with_one_line(r, word));
    EXPECT_EQ(r.status, 2) << describe(r);
  }
}

TEST(Cli, HelpForEverySubcommandExitsZero) {
  for (const std::string sub : {"info", "locate", "remesh", "verify", "table", "study", "render"}) {
    SCOPED_TRACE(sub);
    const RunResult r = run_cli({sub, "--help"});
    EXPECT_EQ(r.status, 0) << describe(r);
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << describe(r);
    EXPECT_NE(r.out.find(sub), std::string::npos);
  }
  const RunResult top = run_cli({"--help"});
  EXPECT_EQ(top.status, 0) << describe(top);
  for (const std::string sub : {"info", "locate", "remesh", "verify", "table"}) EXPECT_NE(top.out.find(sub), std::string::npos);
}

TEST(Cli, NoSubcommandIsAnError) {
  const RunResult r = run_cli({});
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err, "");
}


// ---------------------------------------------------------------------------
// Safe outputs (issue 9): an input is never overwritten, two outputs are never
// one file, a run's outputs appear all together or not at all, special files
// and symlinks are written through.

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CliOutputs, AnInputIsNeverOverwritten) {
  const std::string dir = test::scratch_dir("cli_outputs_input");
  const std::string in = dir + "/in.off";
  fs::copy_file(sphere(), in);
  fs::create_symlink("in.off", dir + "/link.off");
  const std::string before = file_text(in);
  const std::string model = test::scratch_dir("cli_outputs_input_model") + "/m.ttx";
  ASSERT_EQ(run_cli({"remesh", sphere(), "--exact-out", model}).status, 0);
  const std::string model_before = file_text(model);
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"-o", in}, {"--stats", in}, {"--exact-out", model, "--tree", model},
        {"-o", dir + "/link.off"}, {"-o", dir + "/./in.off"}}) {
    std::vector<std::string> args = {"remesh", in};
    args.insert(args.end(), extra.begin(), extra.end());
    SCOPED_TRACE(extra[0] + " " + extra[1]);
    const RunResult r = run_cli(args);
    EXPECT_TRUE(fails_with_one_line(r, "an input is never overwritten"));
    EXPECT_EQ(r.status, 2);
  }
  EXPECT_EQ(file_text(in), before);
  EXPECT_EQ(file_text(model), model_before);
  EXPECT_EQ(dir_entries(dir), (std::vector<std::string>{"in.off", "link.off"}));
  const RunResult t = run_cli({"table", in, "--depths", "1", "-o", in});
  EXPECT_TRUE(fails_with_one_line(t, "an input is never overwritten"));
  EXPECT_EQ(file_text(in), before);
}

TEST(CliOutputs, TwoOutputsOfOneFileAreRefused) {
  const std::string dir = test::scratch_dir("cli_outputs_twice");
  const RunResult r = run_cli({"remesh", sphere(), "-o", dir + "/a.ply", "--stats", dir + "/./a.ply"});
  EXPECT_TRUE(fails_with_one_line(r, "each output must be its own file"));
  EXPECT_TRUE(dir_entries(dir).empty());
}

// --exact-out onto a directory used to fail after the PLY was committed.
TEST(CliOutputs, AllTogetherOrNotAtAll) {
  const std::string dir = test::scratch_dir("cli_outputs_all");
  fs::create_directory(dir + "/model.ttx");
  const RunResult r = run_cli({"remesh", sphere(), "-o", dir + "/a.ply", "--exact-out", dir + "/model.ttx",
                               "--stats", dir + "/s.json"});
  EXPECT_TRUE(fails_with_one_line(r, "model.ttx"));
  EXPECT_EQ(dir_entries(dir), (std::vector<std::string>{"model.ttx"}));
}

TEST(CliOutputs, SpecialFilesAndSymlinksAreWrittenThrough) {
  const std::string dir = test::scratch_dir("cli_outputs_special");
  // /dev/null stays the device (as root, a rename would have replaced it).
  EXPECT_EQ(run_cli({"table", sphere(), "--depths", "1", "-o", "/dev/null"}).status, 0);
  EXPECT_EQ(run_cli({"remesh", sphere(), "--stats", "/dev/null"}).status, 0);
  struct stat st;
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  // A symlink output: its target is written, the link kept.
  fs::create_symlink("real.ply", dir + "/link.ply");
  ASSERT_EQ(run_cli({"remesh", sphere(), "-o", dir + "/link.ply"}).status, 0);
  EXPECT_TRUE(fs::is_symlink(dir + "/link.ply"));
  EXPECT_EQ(read_ply_model(dir + "/real.ply").triangles.size(), 3072u);
  // A FIFO: its reader receives the whole table.
  const std::string fifo = dir + "/table.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = file_text(fifo); });
  const RunResult t = run_cli({"table", sphere(), "--depths", "1", "-o", fifo});
  reader.join();
  EXPECT_EQ(t.status, 0) << describe(t);
  EXPECT_NE(received.find("| 1 |"), std::string::npos) << received;
  EXPECT_EQ(dir_entries(dir), (std::vector<std::string>{"link.ply", "real.ply", "table.fifo"}));
}

// A special file has no extension to name a format: meshes go as PLY, exact
// models as .ttx (a regular file without an extension stays an error).
TEST(CliOutputs, SpecialFilesWithoutExtensionGetTheDefaultFormat) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"remesh", sphere(), "-o", "/dev/null", "--exact-out", "/dev/null"},
        {"deform", "MODEL", "--input", sphere(), "--twist", "z,10", "-o", "/dev/null", "--exact-out", "/dev/null"},
        {"query", "MODEL", "--layers", "-o", "/dev/null"},
        {"render", "MODEL", "--size", "40x30", "-o", "/dev/null"}}) {
    std::vector<std::string> a = args;
    const std::string model = test::scratch_dir("cli_outputs_dev") + "/m.ttx";
    if (a[1] == "MODEL") {
      ASSERT_EQ(run_cli({"remesh", sphere(), "--exact-out", model}).status, 0);
      a[1] = model;
    }
    const RunResult r = run_cli(a);
    EXPECT_EQ(r.status, 0) << a[0] << ": " << describe(r);
  }
  // Through /dev/stdout: the content is the default format's.
  RunResult r = run_cli({"remesh", sphere(), "--exact-out", "/dev/stdout"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(r.out.rfind("tetratree-model 2\n", 0), 0u) << r.out.substr(0, 80);
  r = run_cli({"remesh", sphere(), "-o", "/dev/stdout"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(r.out.rfind("ply\nformat binary_little_endian", 0), 0u) << r.out.substr(0, 80);
  const std::string dir = test::scratch_dir("cli_outputs_noext");
  EXPECT_EQ(run_cli({"remesh", sphere(), "-o", dir + "/noext"}).status, 2);
  EXPECT_TRUE(dir_entries(dir).empty());
}

TEST(CliOutputs, QueryLayersNeverOverwriteTheirInput) {
  const std::string dir = test::scratch_dir("cli_outputs_query");
  ASSERT_EQ(run_cli({"remesh", sphere(), "-o", dir + "/m.ply"}).status, 0);
  const std::string before = file_text(dir + "/m.ply");
  EXPECT_TRUE(fails_with_one_line(run_cli({"query", dir + "/m.ply", "--layers", "-o", dir + "/m.ply"}), "is the input"));
  EXPECT_EQ(file_text(dir + "/m.ply"), before);
}

TEST(CliOutputs, LongLegalOutputNamesWork) {
  const std::string dir = test::scratch_dir("cli_outputs_long");
  const std::string name = dir + "/" + std::string(251, 'n') + ".ply";  // 255 characters
  const RunResult r = run_cli({"remesh", sphere(), "-o", name, "--stats", dir + "/" + std::string(250, 's') + ".json"});
  EXPECT_EQ(r.status, 0) << describe(r);
  EXPECT_EQ(dir_entries(dir).size(), 2u);
}

// ---------------------------------------------------------------------------
// Guards (issue 9).

TEST(CliGuards, OptionsThatDoNothingAreRefused) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--adaptive", "50", "--depth", "3"}, "--depth does nothing with --adaptive"},
      {{"--max-depth", "3"}, "--max-depth does nothing without --adaptive"},
      {{"--adaptive", "0"}, "--adaptive must be >= 1"},
      {{"--adaptive", "-5"}, "--adaptive must be >= 1"},
      {{"--epsilon", "1e-9"}, "--epsilon does nothing without --arith fast"},
      {{"--epsilon", "1e-9", "--arith", "exact"}, "--epsilon does nothing"},
      {{"--threads", "257"}, "--threads must be in 1..256"},
      {{"--threads", "0"}, "--threads must be in 1..256"},
  };
  const std::string out = test::scratch_dir("cli_guards_out");
  for (const auto& [opts, word] : cases) {
    std::string label;
    for (const auto& o : opts) label += o + " ";
    SCOPED_TRACE(label);
    std::vector<std::string> args = {"remesh", sphere(), "-o", out + "/a.ply"};
    args.insert(args.end(), opts.begin(), opts.end());
    const RunResult r = run_cli(args);
    EXPECT_TRUE(fails_with_one_line(r, word));
    EXPECT_EQ(r.status, 2);
  }
  EXPECT_TRUE(fails_with_one_line(run_cli({"locate", sphere(), "-p", "0,0,0", "--max-depth", "3"}), "--max-depth"));
  EXPECT_TRUE(dir_entries(out).empty());
  EXPECT_EQ(run_cli({"remesh", sphere(), "--arith", "fast", "--epsilon", "1e-9"}).status, 0);
  EXPECT_EQ(run_cli({"remesh", sphere(), "--adaptive", "50", "--max-depth", "3", "--threads", "256"}).status, 0);
}

TEST(CliGuards, RunsBeyondTheLimitsAreRefusedAtOnceUnlessForced) {
  const auto start = std::chrono::steady_clock::now();
  const RunResult r = run_cli({"remesh", sphere(), "--depth", "14"});
  EXPECT_TRUE(fails_with_one_line(r, "sphere966.off"));
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(r.status, 2);
  const RunResult t = run_cli({"table", sphere(), "--depths", "13-14"});
  EXPECT_TRUE(fails_with_one_line(t, "memory"));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST(CliGuards, AskedAndReachedDepthsAreRecordedApart) {
  const std::string dir = test::scratch_dir("cli_guards_depths");
  const RunResult r = run_cli({"remesh", sphere(), "--adaptive", "50", "--max-depth", "4", "-o", dir + "/a.ply",
                               "--stats", dir + "/s.json"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_NE(r.out.find("(depth 3 of max 4)"), std::string::npos) << r.out;
  const std::string stats = file_text(dir + "/s.json");
  EXPECT_NE(stats.find("\"max_depth\": 4"), std::string::npos) << stats;
  EXPECT_NE(stats.find("\"depth\": 3"), std::string::npos) << stats;
  const PlyModel ply = read_ply_model(dir + "/a.ply");
  EXPECT_NE(std::find(ply.comments.begin(), ply.comments.end(), "tetratree-asked max_depth=4 max_triangles=50"),
            ply.comments.end());
}

TEST(CliGuards, FastArithmeticSaysItIsNotVerified) {
  const RunResult fast = run_cli({"remesh", sphere(), "--arith", "fast"});
  EXPECT_NE(fast.out.find("not verified and may be cracked"), std::string::npos) << fast.out;
  const RunResult filtered = run_cli({"remesh", sphere()});
  EXPECT_EQ(filtered.out.find("not verified"), std::string::npos) << filtered.out;
}

// The summary's time is the whole run's: with --cross-check it exceeds the
// remesh's own time by the cross-check's.
TEST(CliGuards, SummaryTimeCoversTheWholeRun) {
  const RunResult r = run_cli({"remesh", sphere(), "--depth", "3", "--cross-check"});
  ASSERT_EQ(r.status, 0) << describe(r);
  const std::smatch m = [&] {
    std::smatch x;
    std::regex_search(r.out, x, std::regex(R"(, ([0-9.]+) s \(remesh ([0-9.]+) s\))"));
    return x;
  }();
  ASSERT_EQ(m.size(), 3u) << r.out;
  EXPECT_GT(std::stod(m[1]), std::stod(m[2]));
}

// Coordinates near the double limit: the bbox-centre apex no longer
// overflows; a centroid that does is an input error naming the file.
TEST(CliGuards, ApexNearTheDoubleLimit) {
  const std::string path = test::write_scratch(
      "near_limit.off", "OFF\n3 1 0\n1.7e308 1.7e308 0\n1.7e308 1.6e308 0\n1.6e308 1.7e308 1\n3 0 1 2\n");
  const RunResult bbox = run_cli({"remesh", path});
  EXPECT_EQ(bbox.status, 0) << describe(bbox);
  const RunResult centroid = run_cli({"remesh", path, "--apex", "centroid"});
  EXPECT_TRUE(fails_with_one_line(centroid, "near_limit.off"));
  EXPECT_EQ(centroid.status, 1);
  const RunResult info = run_cli({"info", path});
  EXPECT_EQ(info.status, 0) << describe(info);
  EXPECT_NE(info.out.find("apex (centroid): not finite"), std::string::npos) << info.out;
}

// ---------------------------------------------------------------------------
// --tree MODEL: another model's exact tree, in remesh, locate and table

TEST(Cli, TreeOfAModelIsReusedExactly) {
  const std::string dir = test::scratch_dir("cli_tree");
  const std::string border = test::repo_mesh_dir() + "/mesh_with_border.off";
  RunResult r = run_cli({"remesh", sphere(), "--adaptive", "40", "--max-depth", "4", "--exact-out", dir + "/a.ttx",
                         "-o", dir + "/a.ply"});
  ASSERT_EQ(r.status, 0) << describe(r);
  const std::string leaves_line = line_starting(r.out, "remesh:");
  // The same mesh in the model's own tree gives the same model, whichever
  // model format holds the tree.
  for (const char* m : {"/a.ttx", "/a.ply"}) {
    r = run_cli({"remesh", sphere(), "--tree", dir + m, "--exact-out", dir + "/b.ttx"});
    ASSERT_EQ(r.status, 0) << describe(r);
    EXPECT_EQ(read_model(dir + "/b.ttx").triangles, read_model(dir + "/a.ttx").triangles) << m;
  }
  // Another mesh in that tree: a valid exact model of it, with the sphere's apex and leaves.
  r = run_cli({"remesh", border, "--tree", dir + "/a.ttx", "--exact-out", dir + "/c.ttx"});
  ASSERT_EQ(r.status, 0) << describe(r);
  const Model c = read_model(dir + "/c.ttx");
  EXPECT_EQ(c.tree.leaves(), read_model(dir + "/a.ttx").tree.leaves());
  EXPECT_EQ(c.tree.apex(), (Vec3{0, 0, 0}));
  r = run_cli({"verify", dir + "/c.ttx", "--input", border});
  EXPECT_EQ(r.status, 0) << describe(r);
  // locate and table take it too; with --tree the tree's shape options are refused.
  r = run_cli({"locate", sphere(), "--tree", dir + "/a.ttx", "-p", "0.1,0.2,0.3"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_NE(r.out.find("adaptive leaves=216"), std::string::npos) << r.out;
  r = run_cli({"table", sphere(), "--tree", dir + "/a.ttx", "--format", "csv"});
  ASSERT_EQ(r.status, 0) << describe(r);
  EXPECT_NE(r.out.find(",7296,3650,"), std::string::npos) << r.out;
  EXPECT_TRUE(fails_with_one_line(run_cli({"remesh", sphere(), "--tree", dir + "/a.ttx", "--depth", "3"}), "--tree"));
  EXPECT_TRUE(fails_with_one_line(run_cli({"table", sphere(), "--tree", dir + "/a.ttx", "--depths", "1-2"}), "--tree"));
  EXPECT_TRUE(fails_with_one_line(run_cli({"remesh", sphere(), "--tree", dir + "/missing.ttx"}), "missing.ttx"));
}

TEST(Cli, TableAndLocateTakeAdaptiveTrees) {
  // Each row of an adaptive table is the adaptive tree of that maximum depth:
  // its last row is the remesh of the same options.
  RunResult t = run_cli({"table", sphere(), "--adaptive", "40", "--depths", "2-4", "--format", "csv"});
  ASSERT_EQ(t.status, 0) << describe(t);
  const auto rows = lines_of(t.out);
  ASSERT_EQ(rows.size(), 4u) << t.out;
  const RunResult r = run_cli({"remesh", sphere(), "--adaptive", "40", "--max-depth", "4"});
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("-> 7296 triangles / 3650 points, 216 leaves"), std::string::npos) << r.out;
  EXPECT_NE(rows[3].find(",7296,3650,"), std::string::npos) << rows[3];
  const RunResult l = run_cli({"locate", sphere(), "--adaptive", "40", "--max-depth", "4", "-p", "0,0,0.5"});
  ASSERT_EQ(l.status, 0) << describe(l);
  EXPECT_NE(l.out.find("adaptive leaves=216"), std::string::npos) << l.out;
}

// deform and update keep the output contract of remesh: an input is never
// overwritten, and -o takes every mesh format, .vtp included.
TEST(Cli, DeformAndUpdateNeverOverwriteAnInputAndWriteVtp) {
  const std::string dir = test::scratch_dir("cli_deform_update_out");
  ASSERT_EQ(run_cli({"remesh", sphere(), "--depth", "2", "--exact-out", dir + "/m.ttx"}).status, 0);
  const auto before = fs::file_size(dir + "/m.ttx");
  EXPECT_TRUE(fails_with_one_line(
      run_cli({"deform", dir + "/m.ttx", "--input", sphere(), "--rotate", "z,30", "--exact-out", dir + "/m.ttx"}), "never overwritten"));
  EXPECT_EQ(fs::file_size(dir + "/m.ttx"), before);
  test::write_scratch("cli_edits.txt", "v 0 0.5 0.5 0.5\n");
  const std::string edits = fs::temp_directory_path().string() + "/tetratree_test_" + std::to_string(::getpid()) + "/cli_edits.txt";
  EXPECT_TRUE(fails_with_one_line(
      run_cli({"update", dir + "/m.ttx", "--input", sphere(), "--edits", edits, "--stats", dir + "/m.ttx"}), "never overwritten"));
  EXPECT_EQ(fs::file_size(dir + "/m.ttx"), before);
  RunResult r = run_cli({"deform", dir + "/m.ttx", "--input", sphere(), "--rotate", "z,30", "-o", dir + "/d.vtp"});
  ASSERT_EQ(r.status, 0) << describe(r);
  r = run_cli({"update", dir + "/m.ttx", "--input", sphere(), "--edits", edits, "-o", dir + "/u.vtp"});
  ASSERT_EQ(r.status, 0) << describe(r);
  for (const char* f : {"/d.vtp", "/u.vtp"}) {
    std::ifstream in(dir + f);
    std::string head(200, '\0');
    in.read(&head[0], 200);
    EXPECT_NE(head.find("<VTKFile"), std::string::npos) << f;
  }
}

}  // namespace
}  // namespace tetratree
