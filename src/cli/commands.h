// The subcommands of the CLI: each takes its parsed arguments and returns the
// exit status; library errors propagate to main().
#pragma once
#include <string>
#include <vector>

#include "tetratree/mesh/mesh.h"
#include "tetratree/tree/tree.h"

namespace tetratree::cli {

struct TreeArgs {
  int depth = 1;
  std::string roots = "cube";
  std::string apex = "bbox";
  int adaptive_max = 0;
  int max_depth = 6;
  // Which options the command line gave (note_given): an option that does
  // nothing in the chosen mode is refused, not ignored.
  bool depth_given = false, adaptive_given = false, max_depth_given = false;
};

// The most worker threads a run may ask for.
constexpr int kMaxThreads = 256;

struct InfoArgs {
  std::string input, apex = "bbox";
};
struct LocateArgs {
  std::string input, points;
  std::vector<std::string> point_list;
  TreeArgs tree;
};
struct RemeshArgs {
  std::string input, output, stats, exact_out, arith = "filtered";
  double epsilon = 0;
  int threads = 1;
  bool ascii = false, cross_check = false, force = false, epsilon_given = false;
  TreeArgs tree;
};
struct VerifyArgs {
  std::string model, input;
};
struct TableArgs {
  std::string input, depths = "1-4", format = "markdown", output, arith = "filtered";
  bool force = false;
  TreeArgs tree;
};

struct StudyArgs {
  std::vector<std::string> meshes;
  std::string format = "markdown", output, csv;
  std::uint64_t seed = 1;
  int depth = 3;
  std::size_t size = 200;
  double epsilon = 0;
  bool no_oracle = false;
};

Vec3 parse_point(const std::string& text);
TreeOptions tree_options(const TreeArgs& a);
// Throws InputError naming `input` if the tree's apex for `mesh` is not finite
// (a centroid of coordinates near the double limit).
void check_apex(const Mesh& mesh, const TreeOptions& o, const std::string& input);
// Shows "WHAT: P% (S s)" on a terminal once a run has lasted two seconds, and
// the final 100% line when it is called with 1 after having shown anything.
std::function<void(double)> progress_reporter(const std::string& what);

// Guards: what a run will produce and need, estimated before it starts from
// the number of leaves L and of input triangles T (README "Limits"):
// output triangles ~ T + 8 sqrt(L T) + 1.2 L; memory ~ 500 bytes per output
// triangle (1000 with exact coordinates) + 64 per leaf; output files ~ 37
// bytes per triangle (binary PLY), 110 (ASCII PLY, OFF, OBJ), 140 (.ttx).
struct RunEstimate {
  double leaves = 0, triangles = 0, memory_bytes = 0, output_bytes = 0;
};
RunEstimate estimate_run(const Mesh& mesh, const TreeOptions& tree, bool exact_coordinates,
                         double output_bytes_per_triangle);
// Beyond 8 GiB of memory or 4 GiB of output: UsageError naming the input and
// the estimate, unless `force`.
constexpr double kMaxMemoryBytes = 8.0 * (1ull << 30), kMaxOutputBytes = 4.0 * (1ull << 30);
void check_limits(const RunEstimate& e, bool force, const std::string& input);

int run_info(const InfoArgs& a);
int run_locate(const LocateArgs& a);
int run_remesh(const RemeshArgs& a);
int run_verify(const VerifyArgs& a);
int run_table(const TableArgs& a);
int run_study(const StudyArgs& a);

}  // namespace tetratree::cli
