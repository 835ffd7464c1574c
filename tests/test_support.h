// Helpers shared by the test files: where the meshes are, scratch files, and
// running the CLI as a user would.
#pragma once
#include <string>
#include <vector>

namespace tetratree::test {

// Directory of the repository's own meshes (data/meshes).
std::string repo_mesh_dir();
// Directory of ../shared/meshes (env TETRATREE_SHARED_MESHES overrides); "" if absent.
std::string shared_mesh_dir();
// Every *.off of shared_mesh_dir() (or of repo_mesh_dir() when shared is absent), sorted.
std::vector<std::string> all_test_meshes();
// A GoogleTest-safe name from a file name or path ("man.off" -> "man_off").
std::string test_name(const std::string& file);
// A fresh scratch directory for one test (removed at exit of the process is not
// guaranteed; it lives under the build's temp dir).
std::string scratch_dir(const std::string& name);
// Writes `text` to scratch file `name` and returns its path.
std::string write_scratch(const std::string& name, const std::string& text);
// The bytes of a file ("" if it cannot be read).
std::string slurp(const std::string& path);

struct RunResult {
  int status = -1;
  std::string out, err;
};
// Runs the tetratree CLI with the given arguments (no shell quoting issues:
// each argument is quoted), capturing stdout and stderr.
RunResult run_cli(const std::vector<std::string>& args);

}  // namespace tetratree::test

#include "tetratree/remesh/remesh.h"
#include "tetratree/verify/verify.h"

namespace tetratree::test {

// Runs the exact verifier on a remeshing result (which must carry exact
// coordinates) and returns its report.
VerifyReport verify_result(const Model& r, const Mesh& input);

// Writes r (double points, node, source, case, tree comments) as a tetratree
// PLY, and reads such a PLY back as an approximate model of `input` (the
// adapter until io/model_io.h's read_model is on main).
void write_model_ply(const std::string& path, const Model& r, bool binary = true);
Model read_approximate_model(const std::string& path, const Mesh& input);

// A mesh from points and triangles (source_face = triangle index).
Mesh make_mesh(std::vector<Vec3> points, std::vector<Tri> triangles);

// Remesh with the given arithmetic and tree options, with exact coordinates.
Model run(const Mesh& m, Arithmetic a, int depth, const TreeOptions& base = TreeOptions());

// Two results are the same exact model: same vertices (exactly), triangles,
// provenance, case codes and new-vertex definitions (support and plane or
// line, sign included). Returns "" or a description of the first difference.
std::string compare_models(const Model& a, const Model& b);

// Every double of `doubles` is the nearest double (rational_to_double) to
// the same vertex of `exact` (which carries exact points). Returns "" or the
// first difference.
std::string doubles_round_exact(const Model& doubles, const Model& exact);

}  // namespace tetratree::test
