#include "test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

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

static std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

static std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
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
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace tetratree::test
