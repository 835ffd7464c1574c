// The tetratree command line: subcommands over the library. Every library
// error becomes one line "tetratree: FILE: problem" on stderr and exit status
// 1; bad usage exits with status 2 (CLI11's convention kept).
#include <malloc.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "tetratree/error.h"
#include "tetratree/system/huge_pages.h"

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
                  "adaptive tree: subdivide a node while it holds more than N >= 1 triangles");
  app->add_option("--max-depth", a.max_depth, "adaptive tree: maximum depth")->capture_default_str();
  app->add_option("--tree", a.tree_model, "reuse the exact tree (apex and leaves) of this model (.ttx, .ttb, .ply)");
}

// After parsing: which tree options were given explicitly (for --tree, and
// to refuse an option that does nothing in the chosen mode).
void note_tree_options(CLI::App* app, TreeArgs& a) {
  auto given = [&](const char* o) {
    const CLI::Option* opt = app->get_option_no_throw(o);
    return opt && opt->count() > 0;
  };
  for (const char* o : {"--depth", "--roots", "--apex", "--adaptive", "--max-depth"})
    if (given(o)) a.shape_given = true;
  a.depth_given = given("--depth");
  a.adaptive_given = given("--adaptive");
  a.max_depth_given = given("--max-depth");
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
  if (a.adaptive_given && a.adaptive_max < 1)
    throw UsageError("--adaptive must be >= 1 (the most triangles a leaf may hold), got " +
                     std::to_string(a.adaptive_max));
  if (a.adaptive_given && a.depth_given)
    throw UsageError("--depth does nothing with --adaptive (an adaptive tree's limit is --max-depth)");
  if (!a.adaptive_given && a.max_depth_given) throw UsageError("--max-depth does nothing without --adaptive");
  o.depth = a.depth;
  if (a.adaptive_given) {
    o.adaptive = true;
    o.max_triangles = static_cast<std::size_t>(a.adaptive_max);
    o.max_depth = a.max_depth;
  }
  validate(o);
  return o;
}

void check_apex(const Mesh& mesh, const TreeOptions& o, const std::string& input) {
  try {
    (void)compute_apex(mesh, o);
  } catch (const UsageError& e) {
    throw InputError(input, std::string(e.what()) + " (coordinates too close to the double limit)");
  }
}

std::function<void(double)> progress_reporter(const std::string& what) {
  if (!::isatty(2)) return {};
  const auto start = std::chrono::steady_clock::now();
  enum State { quiet, showing, done };
  auto state = std::make_shared<State>(quiet);
  return [start, what, state](double f) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (*state == done || (s < 2.0 && !(*state == showing && f >= 1.0))) return;
    *state = f >= 1.0 ? done : showing;
    std::cerr << "\r" << what << ": " << static_cast<int>(100 * std::min(f, 1.0)) << "% (" << std::fixed
              << std::setprecision(1) << s << " s)" << (f >= 1.0 ? "\n" : "") << std::flush;
  };
}

void check_limits(const RemeshEstimate& e, double output_bytes, bool force, const std::string& input) {
  if (force) return;
  auto gib = [](double b) {
    std::ostringstream s;
    s << std::setprecision(3) << b / double(1ull << 30) << " GiB";
    return s.str();
  };
  std::ostringstream what;
  what << std::setprecision(3) << "the run would make about " << e.triangles << " triangles in " << e.leaves
       << " leaves";
  if (e.memory_bytes > kMaxMemoryBytes)
    throw UsageError(input + ": " + what.str() + " and need about " + gib(e.memory_bytes) + " of memory (limit " +
                     gib(kMaxMemoryBytes) + "; --force runs it anyway)");
  if (output_bytes > kMaxOutputBytes)
    throw UsageError(input + ": " + what.str() + " and write about " + gib(output_bytes) + " (limit " +
                     gib(kMaxOutputBytes) + "; --force runs it anyway)");
}


}  // namespace tetratree::cli

int main(int argc, char** argv) {
  using namespace tetratree;
  using namespace tetratree::cli;
  // Started again with malloc on transparent huge pages where the kernel
  // leaves them to the program (system/huge_pages.h: page faults were half
  // of a remesh's time on a virtual machine).
  reexec_with_huge_pages(argv);
  // A short-lived process: large blocks stay in the heap once freed (glibc
  // otherwise maps each one and unmaps it on free, and every phase's arrays
  // fault their pages in again), and the heap grows in 64 MiB steps.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
  CLI::App app{"tetratree: exact hierarchical geometric models of triangle meshes (tetra-trees + exact remeshing)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tetratree 0.1.0");

  InfoArgs info;
  auto* c_info = app.add_subcommand("info", "print a mesh's counts, bounding box, apex, closedness, manifoldness, genus");
  c_info->add_option("input", info.input, "mesh (OFF, OBJ, PLY, STL)")->required();
  c_info->add_option("--apex", info.apex, "apex to report: bbox, centroid or x,y,z")->capture_default_str();

  LocateArgs loc;
  auto* c_loc = app.add_subcommand("locate", "locate points exactly in the tetra-tree of a mesh");
  c_loc->add_option("input", loc.input, "mesh whose tree is built, or a model (.ttx, .ttb) whose tree is used, deformed or not")->required();
  c_loc->add_option("--points", loc.points, "file of points, one 'x y z' per line (default: standard input)");
  c_loc->add_option("--point,-p", loc.point_list, "a point x,y,z (repeatable)");
  add_tree_options(c_loc, loc.tree);

  RemeshArgs rm;
  auto* c_rm = app.add_subcommand("remesh", "make the exact model of a mesh: split every triangle at the leaf cones");
  c_rm->add_option("input", rm.input, "mesh (OFF, OBJ, PLY, STL)")->required();
  c_rm->add_option("-o,--output", rm.output,
                   "output: .ply (per-face node, source, case), .vtp (VTK PolyData: those as cell data, vertex support "
                   "as point data), .off or .obj");
  c_rm->add_option("--face-colors", rm.face_colors,
                   "PLY: also per-face colours (uchar red green blue) by leaf, root, case, shared or layer");
  c_rm->add_option("--stats", rm.stats, "write statistics as JSON");
  c_rm->add_option("--exact-out", rm.exact_out, "write the exact model (rational coordinates, .ttx)");
  c_rm->add_option("--arith", rm.arith, "arithmetic: fast, filtered or exact")->capture_default_str();
  c_rm->add_option("--epsilon", rm.epsilon, "fast path: relative zero tolerance")->capture_default_str();
  c_rm->add_option("--threads,-j", rm.threads, "worker threads, 1.." + std::to_string(kMaxThreads) +
                                                   " (output identical for any count)")->capture_default_str();
  c_rm->add_flag("--force", rm.force, "run even beyond the memory and output-size limits (README \"Limits\")");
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
  UpdateArgs up;
  auto* c_up = app.add_subcommand("update", "edit the mesh, update the model: re-split only the triangles the edits touch");
  c_up->add_option("model", up.model, "the model of the old mesh (.ttx or .ttb, with its new vertex supports)")->required();
  c_up->add_option("--input", up.input, "the old mesh the model was made from")->required();
  auto* o_edits = c_up->add_option("--edits", up.edits, "edit file: 'v I X Y Z', 'a X Y Z', 'f I J K', 'r F' per line");
  auto* o_new = c_up->add_option("--new-input", up.new_input, "the edited mesh (same vertex and face counts, faces by position)");
  o_edits->excludes(o_new);
  c_up->add_option("-o,--output", up.output, "output mesh: .ply (with per-face node, source, case), .off or .obj");
  c_up->add_option("--exact-out", up.exact_out, "write the updated exact model (.ttx or .ttb)");
  c_up->add_option("--stats", up.stats, "write update statistics as JSON");
  c_up->add_flag("--ascii", up.ascii, "write the PLY as ASCII");

  auto* c_vf = app.add_subcommand("verify", "prove the exact-model properties of a model with exact arithmetic");
  c_vf->add_option("model", vf.model, "model: an exact output (.ttx) or a tetratree PLY")->required();
  c_vf->add_option("--input", vf.input, "the input mesh the model was made from")->required();
  c_vf->add_option("--threads,-j", vf.threads, "worker threads (report identical for any count)")->capture_default_str();

  DeformArgs df;
  auto* c_df = app.add_subcommand("deform", "deform a model's tree; the exact model follows (no re-splitting)");
  c_df->add_option("model", df.model, "model (.ttx or .ttb; may be deformed already: deformations compose)")->required();
  c_df->add_option("--input", df.input, "the input mesh the model was made from")->required();
  c_df->add_option("-o,--output", df.output, "deformed mesh (doubles, correctly rounded): .ply (with node, source, case), .off or .obj");
  c_df->add_option("--exact-out", df.exact_out, "the deformed exact model (.ttx or .ttb, with its deformed tree)");
  c_df->add_option("--stats", df.stats, "write statistics as JSON");
  c_df->add_option("--matrix", df.matrix, "a 3x4 matrix file (rows 'm0 m1 m2 t'), exact numbers, det > 0");
  c_df->add_option("--scale", df.scale, "S or SX,SY,SZ about the apex");
  c_df->add_option("--rotate", df.rotate, "AX,AY,AZ,DEGREES or x|y|z,DEGREES about the apex (exactly orthogonal)");
  c_df->add_option("--translate", df.translate, "X,Y,Z");
  c_df->add_option("--rays", df.rays, "new vectors for chosen free rays: lines 'IX,IY,IZ VX,VY,VZ' (see tetratree rays)");
  c_df->add_option("--twist", df.twist, "AXIS,DEGREES: each ray turned about AXIS by DEGREES times its axial cosine");
  c_df->add_option("--bend", df.bend, "AXIS,ALONG,DEGREES: each ray turned about AXIS by DEGREES times its cosine along ALONG");
  c_df->add_option("--taper", df.taper, "AXIS,K: each ray scaled by 1 + K times its axial cosine");
  c_df->add_option("--bulge", df.bulge, "AXIS,K: each ray scaled by 1 + K (1 - cosine^2) (swells the waist)");
  c_df->add_option("--threads,-j", df.threads, "worker threads for the points")->capture_default_str();
  c_df->add_flag("--ascii", df.ascii, "write the PLY in ASCII");

  RaysArgs ry;
  auto* c_ry = app.add_subcommand("rays", "list every ray of a model's tree: its id and its (deformed) vector");
  c_ry->add_option("model", ry.model, "model (.ttx, .ttb or .ply)")->required();

  TableArgs tb;
  auto* c_tb = app.add_subcommand("table", "the paper's Figure 4 table: counts and case distribution per depth");
  c_tb->add_option("input", tb.inputs, "one or more meshes (one table each)")->required();
  c_tb->add_option("--depths", tb.depths, "depths, e.g. 1-4 or 1,3,5")->capture_default_str();
  c_tb->add_option("--format", tb.format, "markdown, csv or json")->capture_default_str();
  c_tb->add_option("-o,--output", tb.output, "write to a file instead of standard output");
  c_tb->add_option("--arith", tb.arith, "arithmetic: fast, filtered or exact")->capture_default_str();
  c_tb->add_option("--plot", tb.plot,
                  "also draw Figure 9 (growth with the depth) to this PNG, the case distribution to <stem>_cases.png, "
                  "with the data as CSV beside them");
  c_tb->add_option("--roots", tb.tree.roots, "root cones: cube or octahedron")->capture_default_str();
  c_tb->add_option("--apex", tb.tree.apex, "apex: bbox, centroid or x,y,z")->capture_default_str();
  c_tb->add_flag("--force", tb.force, "run even beyond the memory limit (README \"Limits\")");
  c_tb->add_option("--adaptive", tb.tree.adaptive_max,
                   "adaptive trees: subdivide while a node holds more than N triangles; each row's depth is the maximum depth");
  c_tb->add_option("--tree", tb.tree.tree_model, "one row: the exact tree (apex and leaves) of this model");

  StudyArgs st;
  auto* c_st = app.add_subcommand("study", "robustness study: where the fast path goes wrong and exact arithmetic does not");
  c_st->add_option("--meshes", st.meshes, "real meshes for the moved families (default: the repository's data/meshes)");
  c_st->add_option("--format", st.format, "markdown or csv")->capture_default_str();
  c_st->add_option("-o,--output", st.output, "write the table to a file");
  c_st->add_option("--csv", st.csv, "also write the table as CSV to this file");
  c_st->add_option("--plot", st.plot, "also plot the fast path's wrong shares per family to this PNG (data in <stem>.csv)");
  c_st->add_option("--seed", st.seed, "random seed of the synthetic families")->capture_default_str();
  c_st->add_option("--depth", st.depth, "tree depth")->capture_default_str();
  c_st->add_option("--size", st.size, "triangles per synthetic family")->capture_default_str();
  c_st->add_option("--epsilon", st.epsilon, "fast path: relative zero tolerance")->capture_default_str();
  c_st->add_flag("--no-oracle", st.no_oracle, "skip the exact-path run of each family");

  RenderArgs rd;
  auto* c_rd = app.add_subcommand("render", "draw a model (or a mesh's model) as a PNG picture, headless");
  c_rd->add_option("input", rd.input, "model (.ttx, tetratree PLY) or mesh (remeshed with the tree options)")->required();
  c_rd->add_option("-o,--output", rd.output, "picture (.png)")->required();
  c_rd->add_option("--color", rd.color, "colour by leaf, root, case, source, layer or shared")->capture_default_str();
  c_rd->add_option("--view", rd.view, "AZIMUTH,ELEVATION in degrees (y up)")->capture_default_str();
  c_rd->add_option("--size", rd.size, "picture size WxH (each panel with --before-after)")->capture_default_str();
  c_rd->add_flag("--edges", rd.edges, "draw the triangles' edges");
  c_rd->add_flag("--before-after", rd.before_after,
                 "the paper's Figure 5: the input with its shared triangles in green, beside the model");
  c_rd->add_option("--input", rd.mesh_input, "the mesh a model file was made from (for --before-after)");
  c_rd->add_option("--arith", rd.arith, "arithmetic when remeshing a mesh: fast, filtered or exact")->capture_default_str();
  add_tree_options(c_rd, rd.tree);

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
  note_tree_options(c_rd, rd.tree);
  if (c_tb->count("--depths") > 0) tb.depths_given = true;
  rm.epsilon_given = c_rm->count("--epsilon") > 0;
  // The input a run works on, for the one message that has no file of its own.
  const std::string input = c_info->parsed()  ? info.input
                            : c_loc->parsed() ? loc.input
                            : c_rm->parsed()  ? rm.input
                            : c_vf->parsed()  ? vf.model
                            : c_tb->parsed()  ? tb.inputs.front()
                                              : std::string("study");
  try {
    if (c_info->parsed()) return run_info(info);
    if (c_loc->parsed()) return run_locate(loc);
    if (c_rm->parsed()) return run_remesh(rm);
    if (c_q->parsed()) return run_query(qa);
    if (c_vf->parsed()) return run_verify(vf);
    if (c_df->parsed()) return run_deform(df);
    if (c_ry->parsed()) return run_rays(ry);
    if (c_up->parsed()) {
      if (up.edits.empty() == up.new_input.empty()) {
        std::cerr << "tetratree: update: give one of --edits and --new-input\n";
        return 2;
      }
      return run_update(up);
    }
    if (c_tb->parsed()) return run_table(tb);
    if (c_st->parsed()) return run_study(st);
    if (c_rd->parsed()) return run_render(rd);
  } catch (const UsageError& e) {
    std::cerr << "tetratree: " << e.what() << "\n";
    return 2;
  } catch (const Error& e) {
    std::cerr << "tetratree: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "tetratree: " << input << ": out of memory (see README \"Limits\")\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "tetratree: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
