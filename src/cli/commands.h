// The subcommands of the CLI: each takes its parsed arguments and returns the
// exit status; library errors propagate to main().
#pragma once
#include <functional>
#include <optional>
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
  std::string tree_model;  // --tree MODEL: reuse that model's exact tree
  bool shape_given = false;  // any of --depth, --roots, --apex, --adaptive, --max-depth
};

struct InfoArgs {
  std::string input, apex = "bbox";
};
struct LocateArgs {
  std::string input, points;
  std::vector<std::string> point_list;
  TreeArgs tree;
};
struct RemeshArgs {
  std::string input, output, stats, exact_out, arith = "filtered", order = "tree", node_index;
  double epsilon = 0;
  int threads = 1;
  bool ascii = false, cross_check = false, layers = false;
  TreeArgs tree;
};
struct QueryArgs {
  std::string input, points, rays, node, format = "text", output;
  std::vector<std::string> point_list;
  bool inside = false, ray = false, layers = false, holes = false;
  int threads = 1;
  TreeArgs tree;
};
struct VerifyArgs {
  std::string model, input;
};
struct TableArgs {
  std::string input, depths = "1-4", format = "markdown", output, arith = "filtered";
  bool depths_given = false;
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
// The tree of --tree MODEL (apex and leaves of that model's tree), or none.
// Throws UsageError when --tree is combined with options it overrides.
std::optional<Tree> given_tree(const TreeArgs& a);
std::function<void(double)> progress_reporter(const std::string& what);

int run_info(const InfoArgs& a);
int run_locate(const LocateArgs& a);
int run_remesh(const RemeshArgs& a);
int run_query(const QueryArgs& a);
int run_verify(const VerifyArgs& a);
int run_table(const TableArgs& a);
int run_study(const StudyArgs& a);

}  // namespace tetratree::cli
