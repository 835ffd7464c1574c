#include "commands.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <map>
#include <sstream>

#include "tetratree/remesh/cross_check.h"
#include "tetratree/error.h"
#include "tetratree/numbers/exact.h"
#include "tetratree/io/model_io.h"
#include "tetratree/tree/locate.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/io/text_lines.h"
#include "tetratree/io/vtp.h"
#include "tetratree/render/colors.h"
#include "tetratree/remesh/remesh.h"
#include "plot.h"
#include "stats_json.h"
#include "tetratree/study/study.h"
#include "tetratree/mesh/topology.h"
#include "tetratree/update/update.h"
#include "tetratree/verify/verify.h"
#include "tetratree/deform/deform.h"
#include "tetratree/query/curve.h"
#include "tetratree/query/holes.h"
#include "tetratree/query/layers.h"
#include "tetratree/query/rays.h"
#include "tetratree/query/solid.h"

namespace tetratree::cli {

void check_output_path(const std::string& path, const std::vector<std::string>& exts, const std::string& what) {
  if (path.empty()) return;
  const std::string e = exts.empty() ? lower_extension(path) : output_format(path, exts.front());
  if (!exts.empty() && std::find(exts.begin(), exts.end(), e) == exts.end()) {
    std::string list;
    for (const auto& x : exts) list += (list.empty() ? "" : ", ") + x;
    throw UsageError(path + ": unsupported " + what + " extension '" + e + "' (expected " + list + ")");
  }
  const auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw OutputError(path, "directory '" + dir.string() + "' does not exist");
}

void write_output_mesh(const std::string& target, const std::string& path, const Model& m, const ModelWriteOptions& wo,
                       const std::vector<std::int32_t>* layer) {
  const std::string ext = mesh_format(target);
  if (ext == ".ply") write_model(path, m, wo);
  else if (ext == ".vtp") write_vtp(path, m, layer);
  else write_mesh(path, m.points, m.triangles);
}

std::optional<Tree> given_tree(const TreeArgs& a) {
  if (a.tree_model.empty()) return std::nullopt;
  if (a.shape_given)
    throw UsageError("--tree gives the whole tree: --depth, --roots, --apex, --adaptive and --max-depth cannot be used with it");
  return read_model(a.tree_model).tree;
}

// A model names the mesh it was made from by its fingerprint (model.h);
// version-1 files carry none, so only their point count is compared.
void check_model_input(const Model& m, const std::string& model_path, const Mesh& input, const std::string& input_path) {
  if (m.input.points == 0 && m.input.triangles == 0) {
    if (m.input_points != input.points.size())
      throw InputError(model_path, "made from a mesh with " + std::to_string(m.input_points) + " points, but " +
                                       input_path + " has " + std::to_string(input.points.size()));
    return;
  }
  const Fingerprint f = fingerprint(input);
  if (f != m.input)
    throw InputError(model_path, "made from another mesh than " + input_path + " (fingerprint " +
                                     std::to_string(m.input.points) + " points, " + std::to_string(m.input.triangles) +
                                     " triangles, " + fingerprint_hex(m.input.hash) + "; the file has " +
                                     std::to_string(f.points) + ", " + std::to_string(f.triangles) + ", " +
                                     fingerprint_hex(f.hash) + ")");
}

namespace {

std::size_t count_degenerate(const Mesh& m) {
  std::size_t n = 0;
  for (const Tri& t : m.triangles) n += zero_area(m.points[t[0]], m.points[t[1]], m.points[t[2]]);
  return n;
}

std::string fmt(const Vec3& p) {
  std::ostringstream s;
  s << std::setprecision(17) << p[0] << ", " << p[1] << ", " << p[2];
  return s.str();
}

}  // namespace

int run_info(const InfoArgs& a) {
  const bool given_apex = a.apex != "bbox" && a.apex != "centroid";
  const Vec3 given = given_apex ? parse_point(a.apex) : Vec3{0, 0, 0};
  const Mesh mesh = read_mesh(a.input);
  const Topology t = topology(mesh.points, mesh.triangles);
  const auto box = bounding_box(mesh);
  TreeOptions bb, cen;
  cen.apex_mode = ApexMode::centroid;
  auto apex = [&](const TreeOptions& o) {  // coordinates near the double limit may have no finite centroid
    try {
      return "(" + fmt(compute_apex(mesh, o)) + ")";
    } catch (const UsageError&) {
      return std::string("not finite (coordinates too close to the double limit)");
    }
  };
  std::cout << "file: " << a.input << "\n"
            << "vertices: " << t.vertices << " (" << t.used_vertices << " used, " << t.duplicate_vertices << " duplicate)\n"
            << "faces in file: " << mesh.file_faces << "\n"
            << "triangles: " << t.triangles << " (" << count_degenerate(mesh) << " of zero area)\n"
            << "edges: " << t.edges << "\n"
            << "bounding box: (" << fmt(box[0]) << ") - (" << fmt(box[1]) << ")\n"
            << "apex (bbox centre): " << apex(bb) << "\n"
            << "apex (centroid): " << apex(cen) << "\n";
  if (given_apex) std::cout << "apex (given): (" << fmt(given) << ")\n";
  std::cout << "closed: " << (t.closed() ? "yes" : "no") << " (" << t.boundary_edges << " boundary edges, "
            << t.boundary_loops << " boundary loops)\n"
            << "edges with an odd number of triangles: " << odd_edges(mesh.triangles) << " (point in solid needs none)\n"
            << "manifold: " << (t.manifold() ? "yes" : "no") << " (" << t.non_manifold_edges << " non-manifold edges, "
            << t.non_manifold_vertices << " non-manifold vertices)\n"
            << "consistently oriented: " << (t.oriented() ? "yes" : "no") << "\n"
            << "components: " << t.components << "\n"
            << "euler characteristic: " << t.euler << "\n";
  if (t.genus() >= 0) std::cout << "genus: " << t.genus() << "\n";
  else std::cout << "genus: undefined (not an oriented manifold)\n";
  return 0;
}

// Points as `locate` takes them: --point x,y,z (repeated), --points FILE, or
// standard input when neither is given.
std::vector<Vec3> read_points(const std::vector<std::string>& list, const std::string& file) {
  std::vector<Vec3> pts;
  for (const auto& p : list) pts.push_back(parse_point(p));
  if (!file.empty() || list.empty()) for_each_data_line(file, [&](const std::string& line, std::size_t) { pts.push_back(parse_point(line)); });
  return pts;
}

int run_locate(const LocateArgs& a) {
  // The input is a mesh (its tree is built) or a model (.ttx, .ttb: its tree,
  // deformed or not); --tree MODEL gives a model's tree too.
  std::optional<Model> model;
  const std::string ext = lower_extension(a.input);
  if (ext == ".ttx" || ext == ".ttb") {
    if (a.tree.shape_given || !a.tree.tree_model.empty())
      throw UsageError("a model given to locate has its tree: tree options cannot be used with it");
    model = read_model(a.input);
  } else if (!a.tree.tree_model.empty()) {
    model = read_model(a.tree.tree_model);
  }
  std::optional<Tree> tree_of;
  if (!model) {
    const Mesh mesh = read_mesh(a.input);
    const TreeOptions to = tree_options(a.tree);
    const std::optional<Tree> given = given_tree(a.tree);
    tree_of = given ? *given : build_tree(mesh, to);
  } else {
    if (a.tree.shape_given)
      throw UsageError("--tree gives the whole tree: --depth, --roots, --apex, --adaptive and --max-depth cannot be used with it");
    tree_of = model->tree;
  }
  const Tree& tree = *tree_of;
  const std::vector<Vec3> pts = read_points(a.point_list, a.points);
  if (model && model->deformed) {
    print_deformed_locations(*model, pts);
    return 0;
  }
  std::cout << "tree: " << tree.describe() << "\n";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto paths = locate(tree, pts[i]);
    std::cout << "point " << i << " (" << fmt(pts[i]) << "): " << paths.size() << (paths.size() == 1 ? " leaf" : " leaves")
              << "\n";
    for (const auto& path : paths) {
      std::cout << "  leaf " << key_to_string(path.back().node) << " (key " << path.back().node << "):";
      for (const auto& l : path) std::cout << " " << key_to_string(l.node) << "=" << to_string(l.where);
      std::cout << "\n";
    }
  }
  return 0;
}

int run_remesh(const RemeshArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  check_output_path(a.output, {".ply", ".vtp", ".off", ".obj"}, "output mesh");
  std::optional<ColorBy> face_colors_by;
  if (!a.face_colors.empty()) {
    face_colors_by = color_by_from_name(a.face_colors);
    if (*face_colors_by == ColorBy::source)
      throw UsageError("--face-colors takes leaf, root, case, shared or layer");
    if (mesh_format(a.output) != ".ply") throw UsageError("--face-colors needs a .ply output (-o OUT.ply)");
  }
  check_output_path(a.exact_out, {".ttx", ".ttb"}, "exact model");
  check_output_path(a.stats, {}, "stats");
  if (a.threads < 1 || a.threads > kMaxThreads)
    throw UsageError("--threads must be in 1.." + std::to_string(kMaxThreads) + ", got " + std::to_string(a.threads));
  const Arithmetic arithmetic = arithmetic_from_name(a.arith);
  if (a.epsilon_given && arithmetic != Arithmetic::fast)
    throw UsageError("--epsilon does nothing without --arith fast (the exact paths need no tolerance)");
  const TreeOptions tree = tree_options(a.tree);
  OutputSet outputs;  // every output registered, and checked against the inputs, before any work
  outputs.add_input(a.input);
  outputs.add_input(a.tree.tree_model);
  outputs.add_output(a.output, ".ply");
  outputs.add_output(a.exact_out, ".ttx");
  outputs.add_output(a.stats);
  if (a.order != "tree" && a.order != "curve") throw UsageError("--order must be tree or curve");
  if (a.order != "curve" && !a.node_index.empty()) throw UsageError("--node-index needs --order curve");
  if (a.layers && mesh_format(a.output) != ".ply") throw UsageError("--layers needs a .ply output (-o OUT.ply)");
  const std::string node_index =
      a.order != "curve" ? "" : !a.node_index.empty() ? a.node_index : !a.output.empty() ? a.output + ".nodes" : "";
  outputs.add_output(node_index);

  const Mesh mesh = read_mesh(a.input);
  check_apex(mesh, tree, a.input);
  RemeshOptions o;
  o.tree = tree;
  o.arithmetic = arithmetic;
  o.epsilon = a.epsilon;
  o.threads = a.threads;
  o.coordinates = !a.output.empty() || !a.exact_out.empty();
  o.exact_coordinates = !a.exact_out.empty() || a.layers;
  // The input's fingerprint (a serial hash of every byte, about 1 ms per
  // 800 KB) only for the outputs that record it: a PLY model, an exact model.
  o.fingerprint = !a.exact_out.empty() || (!a.output.empty() && mesh_format(a.output) == ".ply");
  o.given_tree = given_tree(a.tree);
  const bool binary_ply = !a.output.empty() && mesh_format(a.output) == ".ply" && !a.ascii;
  const RemeshEstimate estimate =
      o.given_tree ? estimate_remesh(mesh, static_cast<double>(o.given_tree->leaf_count()), o.exact_coordinates)
                   : estimate_remesh(mesh, tree, o.exact_coordinates);
  const double bytes_per_triangle =
      (a.output.empty() ? 0.0 : binary_ply ? 37.0 : 110.0) + (a.exact_out.empty() ? 0.0 : 140.0);
  check_limits(estimate, bytes_per_triangle * estimate.triangles, a.force, a.input);
  o.progress = progress_reporter("remesh");
  Model r = remesh(mesh, o);
  if (o.progress) o.progress(1.0);
  if (a.order == "curve") {
    // Triangles along the space-filling curve; the index lists every node's run.
    const auto runs = order_along_curve(r);
    std::string idx = "# tetratree node index: node first last (triangles in curve order, inclusive)\n";
    for (const NodeRun& n : runs) idx += key_to_string(n.node) + ' ' + std::to_string(n.first) + ' ' + std::to_string(n.last) + '\n';
    if (!node_index.empty()) write_text_file(outputs.path(node_index), idx);
  }

  if (!a.output.empty()) {
    const std::string& path = outputs.path(a.output);
    ModelWriteOptions wo;
    if (mesh_format(a.output) == ".ply") {
      wo.ascii = a.ascii;
      wo.comments.push_back("tetratree-arithmetic " + std::string(arithmetic_name(o.arithmetic)));
      if (tree.adaptive && !o.given_tree)  // what was asked; the tree line says what was reached
        wo.comments.push_back("tetratree-asked max_depth=" + std::to_string(tree.max_depth) +
                              " max_triangles=" + std::to_string(tree.max_triangles));
      if (a.layers || face_colors_by == ColorBy::layer) {
        build_exact_points(r, mesh, a.threads);  // layers are exact
        wo.layer = triangle_layers(r, a.threads);
      }
      if (face_colors_by) {
        const FaceColorInput in{&r.tree, &r.node, &r.source, &r.kase, &wo.layer};
        for (const Rgb& c : face_colors(*face_colors_by, in)) wo.face_colors.push_back(c);
      }
    }
    write_output_mesh(a.output, path, r, wo, wo.layer.empty() ? nullptr : &wo.layer);
  }
  if (!a.exact_out.empty()) write_model(outputs.path(a.exact_out), r);
  nlohmann::json cc_json;
  if (a.cross_check) {
    const CrossCheckReport cc = cross_check(mesh, o);
    std::cout << cc.text();
    cc_json = cross_check_to_json(cc);
  }
  if (!a.stats.empty()) {
    auto j = stats_to_json(r);
    j["input"] = a.input;
    if (tree.adaptive) j["max_depth"] = tree.max_depth;  // asked; "depth" is the deepest leaf reached
    if (a.cross_check) j["cross_check"] = cc_json;
    j["memory"] = memory_json();
    write_json(outputs.path(a.stats), j);
  }
  outputs.commit();
  const RemeshStats& s = r.stats;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "remesh: " << s.input_triangles << " triangles / " << s.input_points << " points -> " << s.final_triangles
            << " triangles / " << s.final_points << " points, " << s.leaves << " leaves (depth " << s.depth;
  if (tree.adaptive) std::cout << " of max " << tree.max_depth;
  std::cout << "), " << arithmetic_name(s.arithmetic) << ", " << std::fixed << std::setprecision(3) << seconds
            << " s (remesh " << s.seconds_total << " s)";
  if (s.degenerate_input_triangles) std::cout << ", " << s.degenerate_input_triangles << " zero-area input triangles dropped";
  if (s.arithmetic == Arithmetic::fast)
    std::cout << "; fast arithmetic: the output is not verified and may be cracked";
  std::cout << "\n";
  return 0;
}

int run_update(const UpdateArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  check_output_path(a.output, {".ply", ".vtp", ".off", ".obj"}, "output mesh");
  check_output_path(a.exact_out, {".ttx", ".ttb"}, "exact model");
  check_output_path(a.stats, {}, "stats");
  OutputSet outputs;  // every output registered, and checked against the inputs, before any work
  for (const std::string* in : {&a.model, &a.input, &a.edits, &a.new_input}) outputs.add_input(*in);
  outputs.add_output(a.output, ".ply");
  outputs.add_output(a.exact_out, ".ttx");
  outputs.add_output(a.stats);
  const Mesh old_mesh = read_mesh(a.input);
  Model r = read_model(a.model);
  check_model_input(r, a.model, old_mesh, a.input);
  const Edits edits = a.edits.empty() ? diff_meshes(old_mesh, read_mesh(a.new_input), a.new_input) : read_edits(a.edits);
  UpdateStats st;
  try {
    update_in_place(r, old_mesh, edits, &st);
  } catch (const UsageError& e) {
    throw InputError(a.model, e.what());  // a model that cannot be updated is a bad input
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (!a.output.empty()) {
    ModelWriteOptions wo;
    wo.ascii = a.ascii;
    write_output_mesh(a.output, outputs.path(a.output), r, wo);
  }
  if (!a.exact_out.empty()) write_model(outputs.path(a.exact_out), r);
  const double cli_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!a.stats.empty()) {
    nlohmann::json j = update_stats_to_json(st);
    j["model"] = a.model;
    j["input"] = a.input;
    j["edits"] = edits.file;
    j["edit_count"] = edits.list.size();
    j["memory"] = memory_json();
    j["final_triangles"] = r.triangles.size();
    j["final_points"] = r.vertex_count();
    j["seconds"]["read_and_update"] = std::chrono::duration<double>(t1 - t0).count();
    j["seconds"]["cli"] = cli_seconds;
    write_json(outputs.path(a.stats), j);
  }
  outputs.commit();
  std::cout << "update: " << edits.list.size() << " edit(s); " << st.resplit_triangles << " input triangles re-split, "
            << st.kept_triangles << " kept; " << st.kept_output_triangles << " output triangles kept, "
            << st.new_output_triangles << " made -> " << r.triangles.size() << " triangles / " << r.vertex_count()
            << " points, " << std::fixed << std::setprecision(3) << st.seconds_total << " s\n";
  return 0;
}

int run_verify(const VerifyArgs& a) {
  if (a.threads < 1) throw UsageError("--threads must be at least 1");
  const Mesh input = read_mesh(a.input);
  const Model model = read_model(a.model);
  check_model_input(model, a.model, input, a.input);
  VerifyOptions vo;
  vo.threads = a.threads;
  vo.progress = progress_reporter("verify");
  // A deformed model is proved through its pull-back (deform/deform.h).
  const VerifyReport rep = model.deformed ? verify_deformed(model, input, vo) : verify(model, input, vo);
  std::cout << rep.text();
  return rep.ok() ? 0 : 1;
}

namespace {
std::vector<int> parse_depths(const std::string& text) {
  std::vector<int> out;
  std::stringstream s(text);
  for (std::string part; std::getline(s, part, ',');) {
    const auto dash = part.find('-');
    try {
      std::size_t used = 0;
      if (dash == std::string::npos) {
        out.push_back(std::stoi(part, &used));
        if (used != part.size()) throw std::invalid_argument("x");
      } else {
        const int lo = std::stoi(part.substr(0, dash)), hi = std::stoi(part.substr(dash + 1));
        for (int d = lo; d <= hi; ++d) out.push_back(d);
      }
    } catch (const std::exception&) {
      throw UsageError("bad --depths '" + text + "' (expected e.g. 1-4 or 1,3,5)");
    }
  }
  for (int d : out)
    if (d < 1 || d > kMaxDepth) throw UsageError("depth " + std::to_string(d) + " out of range 1.." + std::to_string(kMaxDepth));
  if (out.empty()) throw UsageError("no depth given");
  return out;
}
}  // namespace

int run_table(const TableArgs& a) {
  const std::vector<int> depths = parse_depths(a.depths);
  if (a.format != "markdown" && a.format != "csv" && a.format != "json")
    throw UsageError("--format must be markdown, csv or json");
  check_output_path(a.output, {}, "table");
  check_output_path(a.plot, {".png"}, "plot");
  const Arithmetic arithmetic = arithmetic_from_name(a.arith);
  const std::optional<Tree> given = given_tree(a.tree);
  if (given && a.depths_given) throw UsageError("--tree gives the tree: --depths cannot be used with it");
  OutputSet outputs;
  for (const std::string& input : a.inputs) outputs.add_input(input);
  outputs.add_input(a.tree.tree_model);
  outputs.add_output(a.output);
  if (!a.plot.empty())
    for (const std::string& f : table_plot_files(a.plot)) outputs.add_output(f);
  std::vector<Mesh> meshes;
  for (const std::string& input : a.inputs) meshes.push_back(read_mesh(input));
  // One row per tree and mesh: the given tree, or per depth (uniform: depth d;
  // adaptive: maximum depth d).
  struct Row {
    std::size_t mesh;
    int depth;
    TreeOptions options;
    RemeshEstimate estimate;
  };
  std::vector<Row> trees;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    if (given) {
      trees.push_back({m, given->max_depth(), {}, estimate_remesh(meshes[m], static_cast<double>(given->leaf_count()), false)});
      continue;
    }
    for (int d : depths) {
      TreeArgs t = a.tree;
      t.depth = d;
      t.max_depth = d;
      t.depth_given = t.max_depth_given = false;  // set here, not by the user
      const TreeOptions o = tree_options(t);
      check_apex(meshes[m], o, a.inputs[m]);
      trees.push_back({m, d, o, estimate_remesh(meshes[m], o, false)});
    }
  }
  for (const Row& t : trees) check_limits(t.estimate, 0.0, a.force, a.inputs[t.mesh]);
  // Progress by row, each weighted by its estimated output.
  const auto progress = progress_reporter("table");
  double total = 0, done = 0;
  for (const Row& t : trees) total += t.estimate.triangles;
  std::vector<MeshTable> tables;
  for (std::size_t m = 0; m < meshes.size(); ++m) tables.push_back({std::filesystem::path(a.inputs[m]).filename().string(), {}});
  for (const Row& t : trees) {
    RemeshOptions o;
    o.tree = t.options;
    o.given_tree = given;
    o.arithmetic = arithmetic;
    o.coordinates = false;
    const double weight = t.estimate.triangles / total;
    if (progress) o.progress = [&](double f) { progress(std::min(0.999, done + weight * f)); };
    const Model r = remesh(meshes[t.mesh], o);
    done += weight;
    tables[t.mesh].rows.push_back({t.depth, r.stats.nodes, r.stats.final_triangles, r.stats.final_points, r.stats.cases});
  }
  if (progress) progress(1.0);
  std::string text;
  nlohmann::json all = nlohmann::json::array();
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const MeshTable& t = tables[m];
    const Mesh& mesh = meshes[m];
    if (a.format == "markdown") text += (text.empty() ? "" : "\n") + table_markdown(t.name, mesh.triangles.size(), mesh.points.size(), t.rows);
    else if (a.format == "csv") text += table_csv(t.name, t.rows, text.empty());
    else all.push_back(table_json(t.name, mesh.triangles.size(), mesh.points.size(), t.rows));
  }
  // One mesh: one JSON object, as before; several: an array of them.
  if (a.format == "json") text = (all.size() == 1 ? all[0] : all).dump(2) + "\n";
  if (!a.output.empty()) write_text_file(outputs.path(a.output), text);
  // The plots (PNG and CSV beside them) with the table: all or nothing.
  if (!a.plot.empty()) plot_table(a.plot, tables, outputs);
  outputs.commit();
  if (a.output.empty()) std::cout << text;
  if (!a.plot.empty())
    for (const std::string& f : table_plot_files(a.plot)) std::cerr << "table: wrote " << f << "\n";
  return 0;
}


int run_study(const StudyArgs& a) {
  if (a.format != "markdown" && a.format != "csv") throw UsageError("--format must be markdown or csv");
  if (a.depth < 1 || a.depth > 6) throw UsageError("--depth must be in 1..6 for the study");
  if (a.size < 1 || a.size > 100000) throw UsageError("--size must be in 1..100000");
  check_output_path(a.output, {}, "table");
  check_output_path(a.csv, {}, "csv");
  OutputSet outputs;
  for (const auto& m : a.meshes) outputs.add_input(m);
  outputs.add_output(a.output);
  outputs.add_output(a.csv);
  check_output_path(a.plot, {".png"}, "plot");
  if (!a.plot.empty())
    for (const std::string& f : study_plot_files(a.plot)) outputs.add_output(f);
  StudyOptions o;
  o.seed = a.seed;
  o.depth = a.depth;
  o.size = a.size;
  o.epsilon = a.epsilon;
  o.exact_oracle = !a.no_oracle;
  o.meshes = a.meshes;
  if (o.meshes.empty()) {
    const std::filesystem::path data = std::filesystem::path(TETRATREE_DATA_DIR);
    for (const char* m : {"sphere966.off", "mesh_with_border.off"})
      if (std::filesystem::exists(data / m)) o.meshes.push_back((data / m).string());
  }
  for (const auto& m : o.meshes) (void)read_mesh(m);  // fail early on a bad mesh
  if (::isatty(2)) o.progress = [](const std::string& f) { std::cerr << "study: " << f << "\n"; };
  const auto rows = tetratree::run_study(o);
  const std::string text = a.format == "csv" ? study_csv(rows) : study_markdown(rows);
  if (a.output.empty()) std::cout << text;
  else write_text_file(outputs.path(a.output), text);
  if (!a.csv.empty()) write_text_file(outputs.path(a.csv), study_csv(rows));
  if (!a.plot.empty()) plot_study(a.plot, rows, outputs);
  outputs.commit();
  if (!a.plot.empty())
    for (const std::string& f : study_plot_files(a.plot)) std::cerr << "study: wrote " << f << "\n";
  std::size_t bad = 0;
  for (const auto& r : rows) bad += r.filtered_violations + r.exact_violations;
  if (bad) std::cerr << "tetratree: study: the exact paths have " << bad << " violation(s)\n";
  return bad ? 1 : 0;
}

}  // namespace tetratree::cli

namespace tetratree::cli {

namespace {

// A model to query: an exact model file (.ttx, .ttb) as it is, or a mesh
// remeshed with the tree options (exact coordinates kept). A PLY is a mesh
// here: a PLY model holds only doubles, and every answer must be exact.
Model query_model(const QueryArgs& a) {
  const std::string e = lower_extension(a.input);
  if (e == ".ttx" || e == ".ttb") {
    Model m = read_model(a.input);
    if (m.approximate) throw InputError(a.input, "an approximate model (doubles only): queries need the exact model");
    return m;
  }
  const Mesh mesh = read_mesh(a.input);
  RemeshOptions o;
  o.tree = tree_options(a.tree);
  o.given_tree = given_tree(a.tree);
  o.threads = a.threads;
  o.progress = progress_reporter("remesh");
  return remesh(mesh, o);
}

std::array<double, 6> parse_ray(const std::string& text) {
  std::string t = text;
  for (char& c : t)
    if (c == ',') c = ' ';
  std::istringstream s(t);
  std::array<double, 6> r;
  for (double& x : r)
    if (!(s >> x) || !std::isfinite(x)) throw UsageError("bad ray '" + text + "' (expected OX OY OZ DX DY DZ)");
  std::string rest;
  if (s >> rest) throw UsageError("bad ray '" + text + "' (expected OX OY OZ DX DY DZ)");
  if (r[3] == 0 && r[4] == 0 && r[5] == 0) throw UsageError("ray '" + text + "' has a zero direction");
  return r;
}

std::string num(double x) {
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}

nlohmann::json box_json(const std::array<Vec3, 2>& b) {
  return {{"min", {b[0][0], b[0][1], b[0][2]}}, {"max", {b[1][0], b[1][1], b[1][2]}}};
}

void emit(const QueryArgs& a, const std::string& text, const std::string& csv, const nlohmann::json& j) {
  const std::string out = a.format == "json" ? j.dump(2) + "\n" : a.format == "csv" ? csv : text;
  std::cout << out;
}

}  // namespace

int run_query(const QueryArgs& a) {
  const int modes = a.inside + a.ray + a.layers + a.holes + !a.node.empty();
  if (modes != 1) throw UsageError("query needs exactly one of --inside, --ray, --layers, --holes, --node");
  if (a.format != "text" && a.format != "json" && a.format != "csv") throw UsageError("--format must be text, json or csv");
  if (a.threads < 1) throw UsageError("--threads must be >= 1");
  if (!a.output.empty() && !a.layers) throw UsageError("-o is for --layers (a PLY with the face property layer)");
  check_output_path(a.output, {".ply"}, "layers mesh");
  OutputSet outputs;
  outputs.add_input(a.input);
  outputs.add_input(a.points);
  outputs.add_input(a.rays);
  outputs.add_input(a.tree.tree_model);
  outputs.add_output(a.output, ".ply");
  const NodeKey node = a.node.empty() ? 0 : key_from_string(a.node);
  // Read every query first: a malformed line fails before any work.
  std::vector<Vec3> pts;
  std::vector<std::array<double, 6>> rays;
  if (a.inside) pts = read_points(a.point_list, a.points);
  if (a.ray) for_each_data_line(a.rays, [&](const std::string& line, std::size_t) { rays.push_back(parse_ray(line)); });
  Model m = query_model(a);
  std::ostringstream text, csv;
  nlohmann::json j;
  j["model"] = a.input;
  j["tree"] = m.tree.describe();
  if (a.holes) {
    const auto loops = holes(m);
    text << loops.size() << (loops.size() == 1 ? " hole" : " holes") << " (boundary loops)\n";
    csv << "loop,edges,length,leaves\n";
    j["holes"] = nlohmann::json::array();
    for (std::size_t i = 0; i < loops.size(); ++i) {
      const auto& l = loops[i];
      std::string leaves;
      nlohmann::json jl = nlohmann::json::array();
      for (NodeKey k : l.leaves) {
        leaves += (leaves.empty() ? "" : " ") + key_to_string(k);
        jl.push_back(key_to_string(k));
      }
      text << "loop " << i << ": " << l.vertices.size() << " edges, length " << num(l.length) << ", " << l.leaves.size()
           << " leaves: " << leaves << "\n";
      csv << i << ',' << l.vertices.size() << ',' << num(l.length) << ',' << leaves << "\n";
      j["holes"].push_back({{"edges", l.vertices.size()}, {"length", l.length}, {"vertices", l.vertices}, {"leaves", jl}});
    }
    emit(a, text.str(), csv.str(), j);
    return 0;
  }
  if (!a.node.empty()) {
    const auto tris = node_triangles(m, node);
    text << "node " << key_to_string(node) << " (key " << node << "): " << tris.size() << " triangles\n";
    csv << "triangle,source,leaf,a,b,c\n";
    j["node"] = key_to_string(node);
    j["triangles"] = nlohmann::json::array();
    for (std::uint32_t t : tris) {
      const Tri& tr = m.triangles[t];
      text << "  triangle " << t << " source " << m.source[t] << " leaf " << key_to_string(m.node[t]) << " vertices " << tr[0]
           << ' ' << tr[1] << ' ' << tr[2] << "\n";
      csv << t << ',' << m.source[t] << ',' << key_to_string(m.node[t]) << ',' << tr[0] << ',' << tr[1] << ',' << tr[2] << "\n";
      j["triangles"].push_back({{"triangle", t}, {"source", m.source[t]}, {"leaf", key_to_string(m.node[t])}, {"vertices", tr}});
    }
    emit(a, text.str(), csv.str(), j);
    return 0;
  }
  const QueryIndex index(m);
  if (a.inside) {
    const SolidQuery solid(index);
    const auto sides = solid.sides(pts, a.threads);
    text << "apex: " << side_name(solid.apex_side()) << "\n";
    csv << "point,x,y,z,side\n";
    j["apex_side"] = side_name(solid.apex_side());
    j["points"] = nlohmann::json::array();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      text << "point " << i << " (" << fmt(pts[i]) << "): " << side_name(sides[i]) << "\n";
      csv << i << ',' << num(pts[i][0]) << ',' << num(pts[i][1]) << ',' << num(pts[i][2]) << ',' << side_name(sides[i]) << "\n";
      j["points"].push_back({{"point", {pts[i][0], pts[i][1], pts[i][2]}}, {"side", side_name(sides[i])}});
    }
  } else if (a.ray) {
    csv << "ray,hit,triangle,source,t,t_double,kind\n";
    j["rays"] = nlohmann::json::array();
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const auto& r = rays[i];
      const auto hits = ray_hits(index, {r[0], r[1], r[2]}, {r[3], r[4], r[5]});
      text << "ray " << i << " (" << fmt({r[0], r[1], r[2]}) << ") + t (" << fmt({r[3], r[4], r[5]}) << "): " << hits.size()
           << (hits.size() == 1 ? " hit" : " hits") << "\n";
      nlohmann::json jh = nlohmann::json::array();
      for (std::size_t h = 0; h < hits.size(); ++h) {
        const RayHit& x = hits[h];
        text << (h == 0 ? "  first " : "        ") << "t = " << rational_to_string(x.t) << " (" << num(x.t_double)
             << ") triangle " << x.triangle << " source " << x.source << " " << hit_kind_name(x.kind) << "\n";
        csv << i << ',' << h << ',' << x.triangle << ',' << x.source << ',' << rational_to_string(x.t) << ','
            << num(x.t_double) << ',' << hit_kind_name(x.kind) << "\n";
        jh.push_back({{"triangle", x.triangle}, {"source", x.source}, {"t", rational_to_string(x.t)}, {"t_double", x.t_double},
                      {"kind", hit_kind_name(x.kind)}});
      }
      j["rays"].push_back({{"origin", {r[0], r[1], r[2]}}, {"direction", {r[3], r[4], r[5]}}, {"hits", jh}});
    }
  } else {
    const LayerReport rep = layers(index, a.threads);
    std::map<int, std::size_t> leaf_hist, tri_hist;
    for (const auto& [k, l] : rep.leaf_layers) ++leaf_hist[l];
    for (int l : rep.triangle_layer) ++tri_hist[l];
    text << "star-shaped from the apex: " << (rep.star_shaped ? "yes" : "no") << "\nlargest layer count of a leaf: "
         << rep.max_layers << "\nleaves by layers:";
    for (const auto& [l, n] : leaf_hist) text << " " << l << ":" << n;
    text << "\ntriangles by layer:";
    for (const auto& [l, n] : tri_hist) text << " " << l << ":" << n;
    text << "\n" << rep.concavities.size() << (rep.concavities.size() == 1 ? " concavity" : " concavities")
         << " (leaves with more than one layer)\n";
    csv << "leaf,layers,overlapping_triangles,min_x,min_y,min_z,max_x,max_y,max_z\n";
    j["star_shaped"] = rep.star_shaped;
    j["max_layers"] = rep.max_layers;
    j["leaf_layers"] = nlohmann::json::object();
    for (const auto& [k, l] : rep.leaf_layers) j["leaf_layers"][key_to_string(k)] = l;
    j["triangle_layers"] = rep.triangle_layer;
    j["concavities"] = nlohmann::json::array();
    for (const Concavity& c : rep.concavities) {
      text << "  leaf " << key_to_string(c.leaf) << ": " << c.layers << " layers, " << c.triangles
           << " overlapping triangles in (" << fmt(c.box[0]) << ") - (" << fmt(c.box[1]) << ")\n";
      csv << key_to_string(c.leaf) << ',' << c.layers << ',' << c.triangles;
      for (const Vec3& p : c.box)
        for (double x : p) csv << ',' << num(x);
      csv << "\n";
      j["concavities"].push_back({{"leaf", key_to_string(c.leaf)}, {"layers", c.layers}, {"triangles", c.triangles}, {"box", box_json(c.box)}});
    }
    if (!a.output.empty()) {
      ModelWriteOptions wo;
      wo.layer = rep.triangle_layer;
      write_model(outputs.path(a.output), m, wo);
    }
  }
  outputs.commit();
  emit(a, text.str(), csv.str(), j);
  return 0;
}

}  // namespace tetratree::cli
