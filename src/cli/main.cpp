// The tetratree command line: subcommands over the library. Every library
// error becomes one line "tetratree: FILE: problem" on stderr and exit status
// 1; bad usage exits with status 2 (CLI11's convention kept).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "tetratree/error.h"

namespace tetratree::cli {

Vec3 parse_point(const std::string& text) {
  std::string t = text;
  for (char& c : t)
    if (c == ',') c = ' ';
  std::istringstream s(t);
  Vec3 p;
  if (!(s >> p[0] >> p[1] >> p[2])) throw UsageError("bad point '" + text + "' (expected x,y,z)");
  std::string rest;
  if (s >> rest) throw UsageError("bad point '" + text + "' (expected x,y,z)");
  for (double x : p)
    if (!std::isfinite(x)) throw UsageError("point '" + text + "' is not finite");
  return p;
}

void add_tree_options(CLI::App* app, TreeArgs& a) {
  app->add_option("--depth,-d", a.depth, "uniform TT depth (1 = the roots are the leaves)")->capture_default_str();
  app->add_option("--roots", a.roots, "root cones: cube (24) or octahedron (8)")->capture_default_str();
  app->add_option("--apex", a.apex, "apex: bbox (centre of the bounding box), centroid, or x,y,z")->capture_default_str();
  app->add_option("--adaptive", a.adaptive_max,
                  "adaptive tree: subdivide a node while it holds more than N triangles (0 = uniform)");
  app->add_option("--max-depth", a.max_depth, "adaptive tree: maximum depth")->capture_default_str();
  app->add_option("--tree", a.tree_model, "reuse the exact tree (apex and leaves) of this model (.ttx, .ttb, .ply)");
}

// After parsing: whether the tree's shape was given explicitly (for --tree).
void note_tree_options(CLI::App* app, TreeArgs& a) {
  for (const char* o : {"--depth", "--roots", "--apex", "--adaptive", "--max-depth"})
    if (const CLI::Option* opt = app->get_option_no_throw(o); opt && opt->count() > 0) a.shape_given = true;
}

TreeOptions tree_options(const TreeArgs& a) {
  TreeOptions o;
  o.roots = root_kind_from_name(a.roots);
  if (a.apex == "bbox") {
    o.apex_mode = ApexMode::bbox_centre;
  } else if (a.apex == "centroid") {
    o.apex_mode = ApexMode::centroid;
  } else {
    o.apex_mode = ApexMode::point;
    o.apex_point = parse_point(a.apex);
  }
  o.depth = a.depth;
  if (a.adaptive_max > 0) {
    o.adaptive = true;
    o.max_triangles = static_cast<std::size_t>(a.adaptive_max);
    o.max_depth = a.max_depth;
  }
  validate(o);
  return o;
}

// Shows progress on a terminal once a run has lasted two seconds.
std::function<void(double)> progress_reporter(const std::string& what) {
  if (!::isatty(2)) return {};
  const auto start = std::chrono::steady_clock::now();
  return [start, what](double f) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (s < 2.0) return;
    std::cerr << "\r" << what << ": " << static_cast<int>(100 * f) << "% (" << std::fixed << std::setprecision(1) << s
              << " s)" << (f >= 1.0 ? "\n" : "") << std::flush;
  };
}

}  // namespace tetratree::cli

int main(int argc, char** argv) {
  using namespace tetratree;
  using namespace tetratree::cli;
  CLI::App app{"tetratree: exact hierarchical geometric models of triangle meshes (tetra-trees + exact remeshing)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tetratree 0.1.0");

  InfoArgs info;
  auto* c_info = app.add_subcommand("info", "print a mesh's counts, bounding box, apex, closedness, manifoldness, genus");
  c_info->add_option("input", info.input, "mesh (OFF, OBJ, PLY, STL)")->required();
  c_info->add_option("--apex", info.apex, "apex to report: bbox, centroid or x,y,z")->capture_default_str();

  LocateArgs loc;
  auto* c_loc = app.add_subcommand("locate", "locate points exactly in the tetra-tree of a mesh");
  c_loc->add_option("input", loc.input, "mesh whose tree is used (its apex)")->required();
  c_loc->add_option("--points", loc.points, "file of points, one 'x y z' per line (default: standard input)");
  c_loc->add_option("--point,-p", loc.point_list, "a point x,y,z (repeatable)");
  add_tree_options(c_loc, loc.tree);

  RemeshArgs rm;
  auto* c_rm = app.add_subcommand("remesh", "make the exact model of a mesh: split every triangle at the leaf cones");
  c_rm->add_option("input", rm.input, "mesh (OFF, OBJ, PLY, STL)")->required();
  c_rm->add_option("-o,--output", rm.output, "output mesh: .ply (with per-face node, source, case), .off or .obj");
  c_rm->add_option("--stats", rm.stats, "write statistics as JSON");
  c_rm->add_option("--exact-out", rm.exact_out, "write the exact model (rational coordinates, .ttx)");
  c_rm->add_option("--arith", rm.arith, "arithmetic: fast, filtered or exact")->capture_default_str();
  c_rm->add_option("--epsilon", rm.epsilon, "fast path: relative zero tolerance")->capture_default_str();
  c_rm->add_option("--threads,-j", rm.threads, "worker threads (output identical for any count)")->capture_default_str();
  c_rm->add_flag("--ascii", rm.ascii, "write the PLY in ASCII");
  c_rm->add_flag("--cross-check", rm.cross_check,
                 "also run the fast path and report every disagreement with the exact model (exit 0 even if some)");
  c_rm->add_flag("--layers", rm.layers, "add the face property 'layer' (depth layer seen from the apex) to the PLY");
  c_rm->add_option("--order", rm.order, "triangle order: tree (per source) or curve (leaves along the space-filling curve)")
      ->capture_default_str();
  c_rm->add_option("--node-index", rm.node_index,
                   "with --order curve: write 'node first last' per node here (default OUTPUT.nodes)");
  add_tree_options(c_rm, rm.tree);

  QueryArgs qa;
  auto* c_q = app.add_subcommand("query", "exact queries on a model: point in solid, rays, depth layers, holes, nodes");
  c_q->add_option("input", qa.input, "exact model (.ttx) or mesh (remeshed first with the tree options)")->required();
  c_q->add_flag("--inside", qa.inside, "inside / outside / on_surface of points (--point, --points or standard input)");
  c_q->add_option("--points", qa.points, "file of points, one 'x y z' per line (default: standard input)");
  c_q->add_option("--point,-p", qa.point_list, "a point x,y,z (repeatable)");
  c_q->add_flag("--ray", qa.ray, "every hit of rays 'OX OY OZ DX DY DZ' (--rays FILE or standard input)");
  c_q->add_option("--rays", qa.rays, "file of rays, one per line");
  c_q->add_flag("--layers", qa.layers, "depth layers per leaf and triangle, star-shapedness, concavities seen from the apex");
  c_q->add_flag("--holes", qa.holes, "boundary loops: length and the leaves they pass through");
  c_q->add_option("--node", qa.node, "triangles of a node, by key (e.g. r5.0.3)");
  c_q->add_option("--format", qa.format, "text, json or csv")->capture_default_str();
  c_q->add_option("-o,--output", qa.output, "with --layers: write a PLY with the face property 'layer'");
  c_q->add_option("--threads,-j", qa.threads, "worker threads")->capture_default_str();
  add_tree_options(c_q, qa.tree);

  VerifyArgs vf;
  auto* c_vf = app.add_subcommand("verify", "prove the exact-model properties of a model with exact arithmetic");
  c_vf->add_option("model", vf.model, "model: an exact output (.ttx) or a tetratree PLY")->required();
  c_vf->add_option("--input", vf.input, "the input mesh the model was made from")->required();

  TableArgs tb;
  auto* c_tb = app.add_subcommand("table", "the paper's Figure 4 table: counts and case distribution per depth");
  c_tb->add_option("input", tb.input, "mesh")->required();
  c_tb->add_option("--depths", tb.depths, "depths, e.g. 1-4 or 1,3,5")->capture_default_str();
  c_tb->add_option("--format", tb.format, "markdown, csv or json")->capture_default_str();
  c_tb->add_option("-o,--output", tb.output, "write to a file instead of standard output");
  c_tb->add_option("--arith", tb.arith, "arithmetic: fast, filtered or exact")->capture_default_str();
  c_tb->add_option("--roots", tb.tree.roots, "root cones: cube or octahedron")->capture_default_str();
  c_tb->add_option("--apex", tb.tree.apex, "apex: bbox, centroid or x,y,z")->capture_default_str();
  c_tb->add_option("--adaptive", tb.tree.adaptive_max,
                   "adaptive trees: subdivide while a node holds more than N triangles; each row's depth is the maximum depth");
  c_tb->add_option("--tree", tb.tree.tree_model, "one row: the exact tree (apex and leaves) of this model");

  StudyArgs st;
  auto* c_st = app.add_subcommand("study", "robustness study: where the fast path goes wrong and exact arithmetic does not");
  c_st->add_option("--meshes", st.meshes, "real meshes for the moved families (default: the repository's data/meshes)");
  c_st->add_option("--format", st.format, "markdown or csv")->capture_default_str();
  c_st->add_option("-o,--output", st.output, "write the table to a file");
  c_st->add_option("--csv", st.csv, "also write the table as CSV to this file");
  c_st->add_option("--seed", st.seed, "random seed of the synthetic families")->capture_default_str();
  c_st->add_option("--depth", st.depth, "tree depth")->capture_default_str();
  c_st->add_option("--size", st.size, "triangles per synthetic family")->capture_default_str();
  c_st->add_option("--epsilon", st.epsilon, "fast path: relative zero tolerance")->capture_default_str();
  c_st->add_flag("--no-oracle", st.no_oracle, "skip the exact-path run of each family");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, exit status 2, like every other usage error.
    std::cerr << "tetratree: " << e.what() << " (see --help)\n";
    return 2;
  }
  note_tree_options(c_loc, loc.tree);
  note_tree_options(c_rm, rm.tree);
  note_tree_options(c_tb, tb.tree);
  if (c_tb->count("--depths") > 0) tb.depths_given = true;
  try {
    if (c_info->parsed()) return run_info(info);
    if (c_loc->parsed()) return run_locate(loc);
    if (c_rm->parsed()) return run_remesh(rm);
    if (c_q->parsed()) return run_query(qa);
    if (c_vf->parsed()) return run_verify(vf);
    if (c_tb->parsed()) return run_table(tb);
    if (c_st->parsed()) return run_study(st);
  } catch (const UsageError& e) {
    std::cerr << "tetratree: " << e.what() << "\n";
    return 2;
  } catch (const Error& e) {
    std::cerr << "tetratree: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "tetratree: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "tetratree: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
