// The subcommands of the CLI: each takes its parsed arguments and returns the
// exit status; library errors propagate to main().
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tetratree/mesh/mesh.h"
#include "tetratree/remesh/estimate.h"
#include "tetratree/io/model_io.h"
#include "tetratree/io/output.h"
#include "tetratree/model/model.h"
#include "tetratree/tree/tree.h"

namespace tetratree::cli {

struct TreeArgs {
  int depth = 1;
  std::string roots = "cube";
  std::string apex = "bbox";
  int adaptive_max = 0;
  int max_depth = 6;
  std::string tree_model;  // --tree MODEL: reuse that model's exact tree
  bool shape_given = false;  // any of --depth, --roots, --apex, --adaptive, --max-depth
  // Which options the command line gave (note_tree_options): an option that does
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
  std::string input, output, stats, exact_out, arith = "filtered", face_colors, order = "tree", node_index;
  double epsilon = 0;
  int threads = 1;
  bool ascii = false, cross_check = false, force = false, epsilon_given = false, layers = false;
  TreeArgs tree;
};
struct QueryArgs {
  std::string input, points, rays, node, format = "text", output;
  std::vector<std::string> point_list;
  bool inside = false, ray = false, layers = false, holes = false;
  int threads = 1;
  TreeArgs tree;
};
struct UpdateArgs {
  std::string model, input, edits, new_input, output, exact_out, stats;
  bool ascii = false;
};
struct VerifyArgs {
  std::string model, input;
  int threads = 1;
};
struct TableArgs {
  std::vector<std::string> inputs;
  std::string depths = "1-4", format = "markdown", output, arith = "filtered", plot;
  bool depths_given = false;
  bool force = false;
  TreeArgs tree;
};

struct StudyArgs {
  std::vector<std::string> meshes;
  std::string format = "markdown", output, csv, plot;
  std::uint64_t seed = 1;
  int depth = 3;
  std::size_t size = 200;
  double epsilon = 0;
  bool no_oracle = false;
};

struct RenderArgs {
  std::string input, output, color = "leaf", view = "30,20", size = "800x600", mesh_input, arith = "filtered";
  bool edges = false, before_after = false;
  TreeArgs tree;
};

Vec3 parse_point(const std::string& text);
// Checks an output path before any work: its format (output_format, the
// first of `exts` for an extensionless special file) among `exts` (any if
// empty; UsageError) and its directory existing (OutputError).
void check_output_path(const std::string& path, const std::vector<std::string>& exts, const std::string& what);
TreeOptions tree_options(const TreeArgs& a);
// The tree of --tree MODEL (apex and leaves of that model's tree), or none.
// Throws UsageError when --tree is combined with options it overrides.
std::optional<Tree> given_tree(const TreeArgs& a);
// Writes the model as the mesh output `target` asks for by its extension
// (.ply with the model's properties, .vtp, or plain .off/.obj) to `path`
// (the OutputSet's temporary for it).
// The output mesh format of -o PATH: its extension, .ply for a special file without one.
inline std::string mesh_format(const std::string& path) { return output_format(path, ".ply"); }
void write_output_mesh(const std::string& target, const std::string& path, const Model& m, const ModelWriteOptions& wo,
                       const std::vector<std::int32_t>* layer = nullptr);
// Throws InputError naming `input` if the tree's apex for `mesh` is not finite
// (a centroid of coordinates near the double limit).
void check_apex(const Mesh& mesh, const TreeOptions& o, const std::string& input);
// Throws InputError unless `model` was made from `input` (its fingerprint;
// for version-1 files, which have none, its point count).
void check_model_input(const Model& model, const std::string& model_path, const Mesh& input,
                       const std::string& input_path);
// Shows "WHAT: P% (S s)" on a terminal once a run has lasted two seconds, and
// the final 100% line when it is called with 1 after having shown anything.
std::function<void(double)> progress_reporter(const std::string& what);

struct DeformArgs {
  std::string model, input, output, exact_out, stats;
  std::string rotate, translate, scale, matrix, rays, twist, bend, taper, bulge;
  int threads = 1;
  bool ascii = false;
};
struct RaysArgs {
  std::string model;
};
int run_deform(const DeformArgs& a);
// `locate` in a deformed model's tree: one block per point, as run_locate prints.
void print_deformed_locations(const Model& model, const std::vector<Vec3>& points);
int run_rays(const RaysArgs& a);

// Guards (README "Limits"), from estimate_remesh (remesh/estimate.h) and the
// output's bytes per triangle: about 37 for a binary PLY, 110 for an ASCII
// PLY, OFF or OBJ, 140 for a .ttx.
// Beyond 8 GiB of memory or 4 GiB of output: UsageError naming the input and
// the estimate, unless `force`.
constexpr double kMaxMemoryBytes = 8.0 * (1ull << 30), kMaxOutputBytes = 4.0 * (1ull << 30);
void check_limits(const RemeshEstimate& e, double output_bytes, bool force, const std::string& input);

int run_info(const InfoArgs& a);
int run_locate(const LocateArgs& a);
int run_remesh(const RemeshArgs& a);
int run_query(const QueryArgs& a);
int run_verify(const VerifyArgs& a);
int run_update(const UpdateArgs& a);
int run_table(const TableArgs& a);
int run_study(const StudyArgs& a);
int run_render(const RenderArgs& a);

}  // namespace tetratree::cli
