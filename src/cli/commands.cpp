#include "commands.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "tetratree/remesh/cross_check.h"
#include "tetratree/error.h"
#include "tetratree/numbers/exact.h"
#include "tetratree/io/model_io.h"
#include "tetratree/tree/locate.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/remesh/remesh.h"
#include "stats_json.h"
#include "tetratree/study/study.h"
#include "tetratree/mesh/topology.h"
#include "tetratree/update/update.h"
#include "tetratree/verify/verify.h"

namespace tetratree::cli {

namespace {

std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

void check_output_path(const std::string& path, const std::vector<std::string>& exts, const std::string& what) {
  if (path.empty()) return;
  const std::string e = lower_ext(path);
  if (!exts.empty() && std::find(exts.begin(), exts.end(), e) == exts.end()) {
    std::string list;
    for (const auto& x : exts) list += (list.empty() ? "" : ", ") + x;
    throw UsageError(path + ": unsupported " + what + " extension '" + e + "' (expected " + list + ")");
  }
  const auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw OutputError(path, "directory '" + dir.string() + "' does not exist");
}

}  // namespace

std::optional<Tree> given_tree(const TreeArgs& a) {
  if (a.tree_model.empty()) return std::nullopt;
  if (a.shape_given)
    throw UsageError("--tree gives the whole tree: --depth, --roots, --apex, --adaptive and --max-depth cannot be used with it");
  return read_model(a.tree_model).tree;
}

namespace {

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
  std::cout << "file: " << a.input << "\n"
            << "vertices: " << t.vertices << " (" << t.used_vertices << " used, " << t.duplicate_vertices << " duplicate)\n"
            << "faces in file: " << mesh.file_faces << "\n"
            << "triangles: " << t.triangles << " (" << count_degenerate(mesh) << " of zero area)\n"
            << "edges: " << t.edges << "\n"
            << "bounding box: (" << fmt(box[0]) << ") - (" << fmt(box[1]) << ")\n"
            << "apex (bbox centre): (" << fmt(compute_apex(mesh, bb)) << ")\n"
            << "apex (centroid): (" << fmt(compute_apex(mesh, cen)) << ")\n";
  if (given_apex) std::cout << "apex (given): (" << fmt(given) << ")\n";
  std::cout << "closed: " << (t.closed() ? "yes" : "no") << " (" << t.boundary_edges << " boundary edges, "
            << t.boundary_loops << " boundary loops)\n"
            << "manifold: " << (t.manifold() ? "yes" : "no") << " (" << t.non_manifold_edges << " non-manifold edges, "
            << t.non_manifold_vertices << " non-manifold vertices)\n"
            << "consistently oriented: " << (t.oriented() ? "yes" : "no") << "\n"
            << "components: " << t.components << "\n"
            << "euler characteristic: " << t.euler << "\n";
  if (t.genus() >= 0) std::cout << "genus: " << t.genus() << "\n";
  else std::cout << "genus: undefined (not an oriented manifold)\n";
  return 0;
}

int run_locate(const LocateArgs& a) {
  const Mesh mesh = read_mesh(a.input);
  const TreeOptions to = tree_options(a.tree);
  const std::optional<Tree> given = given_tree(a.tree);
  const Tree tree = given ? *given : build_tree(mesh, to);
  std::vector<Vec3> pts;
  for (const auto& p : a.point_list) pts.push_back(parse_point(p));
  auto read_stream = [&](std::istream& in, const std::string& name) {
    std::string line;
    std::size_t no = 0;
    while (std::getline(in, line)) {
      ++no;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      if (line.find_first_not_of(" \t\r,") == std::string::npos) continue;
      try {
        pts.push_back(parse_point(line));
      } catch (const UsageError& e) {
        throw InputError(name, "line " + std::to_string(no) + ": " + e.what());
      }
    }
  };
  if (!a.points.empty()) {
    if (std::filesystem::is_directory(a.points)) throw InputError(a.points, "is a directory");
    std::ifstream in(a.points);
    if (!in) throw InputError(a.points, "cannot open file");
    read_stream(in, a.points);
  } else if (a.point_list.empty()) {
    read_stream(std::cin, "<stdin>");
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
  check_output_path(a.output, {".ply", ".off", ".obj"}, "output mesh");
  check_output_path(a.exact_out, {}, "exact model");
  check_output_path(a.stats, {}, "stats");
  if (a.threads < 1) throw UsageError("--threads must be >= 1");
  const Mesh mesh = read_mesh(a.input);
  RemeshOptions o;
  o.tree = tree_options(a.tree);
  o.arithmetic = arithmetic_from_name(a.arith);
  o.epsilon = a.epsilon;
  o.threads = a.threads;
  o.coordinates = !a.output.empty() || !a.exact_out.empty();
  o.exact_coordinates = !a.exact_out.empty();
  o.given_tree = given_tree(a.tree);
  o.progress = progress_reporter("remesh");
  const Model r = remesh(mesh, o);

  if (!a.output.empty()) {
    if (lower_ext(a.output) == ".ply") {
      ModelWriteOptions wo;
      wo.ascii = a.ascii;
      wo.comments.push_back("tetratree-arithmetic " + std::string(arithmetic_name(o.arithmetic)));
      write_model(a.output, r, wo);
    } else {
      write_mesh(a.output, r.points, r.triangles);
    }
  }
  if (!a.exact_out.empty()) write_model(a.exact_out, r);
  nlohmann::json cc_json;
  if (a.cross_check) {
    const CrossCheckReport cc = cross_check(mesh, o);
    std::cout << cc.text();
    cc_json = cross_check_to_json(cc);
  }
  if (!a.stats.empty()) {
    auto j = stats_to_json(r);
    j["input"] = a.input;
    if (a.cross_check) j["cross_check"] = cc_json;
    write_json(a.stats, j);
  }
  const RemeshStats& s = r.stats;
  std::cout << "remesh: " << s.input_triangles << " triangles / " << s.input_points << " points -> " << s.final_triangles
            << " triangles / " << s.final_points << " points, " << s.leaves << " leaves (depth " << s.depth << "), "
            << arithmetic_name(s.arithmetic) << ", " << std::fixed << std::setprecision(3) << s.seconds_total << " s";
  if (s.degenerate_input_triangles) std::cout << ", " << s.degenerate_input_triangles << " zero-area input triangles dropped";
  std::cout << "\n";
  return 0;
}

int run_update(const UpdateArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  check_output_path(a.output, {".ply", ".off", ".obj"}, "output mesh");
  check_output_path(a.exact_out, {".ttx", ".ttb"}, "exact model");
  check_output_path(a.stats, {}, "stats");
  const Mesh old_mesh = read_mesh(a.input);
  const Model model = read_model(a.model);
  check_model_input(model, a.model, old_mesh, a.input);
  const Edits edits = a.edits.empty() ? diff_meshes(old_mesh, read_mesh(a.new_input), a.new_input) : read_edits(a.edits);
  UpdateStats st;
  Model r;
  try {
    r = update(model, old_mesh, edits, &st);
  } catch (const UsageError& e) {
    throw InputError(a.model, e.what());  // a model that cannot be updated is a bad input
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (!a.output.empty()) {
    if (lower_ext(a.output) == ".ply") {
      ModelWriteOptions wo;
      wo.ascii = a.ascii;
      write_model(a.output, r, wo);
    } else {
      write_mesh(a.output, r.points, r.triangles);
    }
  }
  if (!a.exact_out.empty()) write_model(a.exact_out, r);
  const double cli_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!a.stats.empty()) {
    nlohmann::json j = update_stats_to_json(st);
    j["model"] = a.model;
    j["input"] = a.input;
    j["edits"] = edits.file;
    j["edit_count"] = edits.list.size();
    j["final_triangles"] = r.triangles.size();
    j["final_points"] = r.vertex_count();
    j["seconds"]["read_and_update"] = std::chrono::duration<double>(t1 - t0).count();
    j["seconds"]["cli"] = cli_seconds;
    write_json(a.stats, j);
  }
  std::cout << "update: " << edits.list.size() << " edit(s); " << st.resplit_triangles << " input triangles re-split, "
            << st.kept_triangles << " kept; " << st.kept_output_triangles << " output triangles kept, "
            << st.new_output_triangles << " made -> " << r.triangles.size() << " triangles / " << r.vertex_count()
            << " points, " << std::fixed << std::setprecision(3) << st.seconds_total << " s\n";
  return 0;
}

int run_verify(const VerifyArgs& a) {
  const Mesh input = read_mesh(a.input);
  const Model m = read_model(a.model);
  check_model_input(m, a.model, input, a.input);
  ModelView v{&m.exact_points, &m.triangles, &m.node, &m.source, &m.kase};
  const VerifyReport rep = verify_model(v, m.tree, input, m.approximate);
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
  const std::optional<Tree> given = given_tree(a.tree);
  if (given && a.depths_given) throw UsageError("--tree gives the tree: --depths cannot be used with it");
  const Mesh mesh = read_mesh(a.input);
  std::vector<TableRow> rows;
  auto row = [&](int depth, const TreeOptions& t, const std::optional<Tree>& tree) {
    RemeshOptions o;
    o.tree = t;
    o.given_tree = tree;
    o.arithmetic = arithmetic_from_name(a.arith);
    o.coordinates = false;
    const Model r = remesh(mesh, o);
    rows.push_back({depth, r.stats.nodes, r.stats.final_triangles, r.stats.final_points, r.stats.cases});
  };
  if (given) {
    row(given->max_depth(), {}, given);
  } else {
    for (int d : depths) {
      // Uniform: depth d; adaptive: maximum depth d.
      TreeArgs t = a.tree;
      t.depth = d;
      t.max_depth = d;
      row(d, tree_options(t), std::nullopt);
    }
  }
  const std::string name = std::filesystem::path(a.input).filename().string();
  std::string text;
  if (a.format == "markdown") text = table_markdown(name, mesh.triangles.size(), mesh.points.size(), rows);
  else if (a.format == "csv") text = table_csv(name, rows);
  else text = table_json(name, mesh.triangles.size(), mesh.points.size(), rows).dump(2) + "\n";
  if (a.output.empty()) std::cout << text;
  else write_text_file(a.output, text);
  return 0;
}


int run_study(const StudyArgs& a) {
  if (a.format != "markdown" && a.format != "csv") throw UsageError("--format must be markdown or csv");
  if (a.depth < 1 || a.depth > 6) throw UsageError("--depth must be in 1..6 for the study");
  if (a.size < 1 || a.size > 100000) throw UsageError("--size must be in 1..100000");
  check_output_path(a.output, {}, "table");
  check_output_path(a.csv, {}, "csv");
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
  else write_text_file(a.output, text);
  if (!a.csv.empty()) write_text_file(a.csv, study_csv(rows));
  std::size_t bad = 0;
  for (const auto& r : rows) bad += r.filtered_violations + r.exact_violations;
  if (bad) std::cerr << "tetratree: study: the exact paths have " << bad << " violation(s)\n";
  return bad ? 1 : 0;
}

}  // namespace tetratree::cli
