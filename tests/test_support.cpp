#include "test_support.h"

#include <cctype>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tetratree/io/mesh_io.h"
#include "tetratree/io/model_io.h"
#include "tetratree/error.h"

namespace fs = std::filesystem;

namespace tetratree::test {

std::string repo_mesh_dir() { return std::string(TETRATREE_SOURCE_DIR) + "/data/meshes"; }

std::string shared_mesh_dir() {
  if (const char* env = std::getenv("TETRATREE_SHARED_MESHES"))
    if (fs::is_directory(env)) return env;
  const std::string guess = std::string(TETRATREE_SOURCE_DIR) + "/../shared/meshes";
  return fs::is_directory(guess) ? guess : std::string();
}

std::vector<std::string> all_test_meshes() {
  std::string dir = shared_mesh_dir();
  if (dir.empty()) dir = repo_mesh_dir();
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".off") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string test_name(const std::string& file) {
  std::string s = fs::path(file).filename().string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

std::string scratch_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("tetratree_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string write_scratch(const std::string& name, const std::string& text) {
  fs::path dir = fs::temp_directory_path() / ("tetratree_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

static std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

RunResult run_cli(const std::vector<std::string>& args) {
  static int counter = 0;
  fs::path dir = fs::temp_directory_path() / ("tetratree_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string tag = std::to_string(++counter);
  fs::path out = dir / ("cli_out_" + tag), err = dir / ("cli_err_" + tag);
  std::string cmd = quote(TETRATREE_CLI);
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " </dev/null >" + quote(out.string()) + " 2>" + quote(err.string());
  RunResult r;
  int raw = std::system(cmd.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  r.out = slurp(out.string());
  r.err = slurp(err.string());
  return r;
}

}  // namespace tetratree::test

namespace tetratree::test {

VerifyReport verify_result(const Model& r, const Mesh& input) {
  VerifyOptions o;
  o.threads = 2;
  return verify(r, input, o);
}

void write_model_ply(const std::string& path, const Model& r, bool binary) {
  ModelWriteOptions o;
  o.ascii = !binary;
  write_model(path, r, o);
}

Model read_approximate_model(const std::string& path, const Mesh& input) {
  Model m = read_model(path);
  TETRATREE_CHECK(m.approximate && m.input_points == input.points.size(), "read_approximate_model: not a PLY of this input");
  return m;
}

Mesh make_mesh(std::vector<Vec3> points, std::vector<Tri> triangles) {
  Mesh m;
  m.points = std::move(points);
  m.triangles = std::move(triangles);
  for (std::size_t i = 0; i < m.triangles.size(); ++i) m.source_face.push_back(static_cast<std::uint32_t>(i));
  m.file_faces = m.triangles.size();
  return m;
}

Model run(const Mesh& m, Arithmetic a, int depth, const TreeOptions& base) {
  RemeshOptions o;
  o.tree = base;
  o.tree.depth = depth;
  o.arithmetic = a;
  o.coordinates = true;
  o.exact_coordinates = true;
  return remesh(m, o);
}

std::string compare_models(const Model& a, const Model& b) {
  if (a.exact_points.size() != b.exact_points.size())
    return "vertex counts differ: " + std::to_string(a.exact_points.size()) + " vs " + std::to_string(b.exact_points.size());
  for (std::size_t i = 0; i < a.exact_points.size(); ++i)
    if (!(a.exact_points[i] == b.exact_points[i])) return "vertex " + std::to_string(i) + " differs";
  if (a.triangles.size() != b.triangles.size())
    return "triangle counts differ: " + std::to_string(a.triangles.size()) + " vs " + std::to_string(b.triangles.size());
  for (std::size_t i = 0; i < a.triangles.size(); ++i) {
    if (a.triangles[i] != b.triangles[i]) return "triangle " + std::to_string(i) + " differs";
    if (a.node[i] != b.node[i] || a.source[i] != b.source[i] || a.kase[i] != b.kase[i])
      return "provenance of triangle " + std::to_string(i) + " differs";
  }
  if (a.stats.cases != b.stats.cases) return "case distributions differ";
  if (a.new_vertices.size() != b.new_vertices.size()) return "new-vertex counts differ";
  for (std::size_t i = 0; i < a.new_vertices.size(); ++i)
    if (!(a.new_vertices[i] == b.new_vertices[i])) return "definition of new vertex " + std::to_string(i) + " differs";
  return "";
}

std::string doubles_round_exact(const Model& doubles, const Model& exact) {
  if (doubles.points.size() != exact.exact_points.size())
    return "vertex counts differ: " + std::to_string(doubles.points.size()) + " vs " + std::to_string(exact.exact_points.size());
  for (std::size_t i = 0; i < doubles.points.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (doubles.points[i][k] != rational_to_double(exact.exact_points[i][k]))
        return "vertex " + std::to_string(i) + " coordinate " + std::to_string(k) + " is not the nearest double";
  return "";
}

}  // namespace tetratree::test
