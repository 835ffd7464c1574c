#include "model_input.h"

#include <algorithm>

#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/model/exact_model.h"
#include "tetratree/remesh/remesh.h"

namespace tetratree::cli {

namespace {

bool has_tree_comment(const std::vector<std::string>& comments) {
  return std::any_of(comments.begin(), comments.end(), [](const std::string& c) { return c.rfind("tetratree ", 0) == 0; });
}

// A tetratree PLY with its provenance, or nothing (then the file is a mesh).
std::optional<Model> try_ply_model(const std::string& path) {
  PlyModel ply;
  try {
    ply = read_ply_model(path);
  } catch (const InputError&) {
    return std::nullopt;  // not one of ours: read_mesh reports any real problem
  }
  if (ply.faces.node.size() != ply.triangles.size() || ply.faces.source.size() != ply.triangles.size() ||
      !has_tree_comment(ply.comments))
    return std::nullopt;
  Model m;
  m.tree = tree_from_comments(path, ply.comments);
  m.approximate = true;
  m.points = std::move(ply.points);
  m.triangles = std::move(ply.triangles);
  m.node.assign(ply.faces.node.begin(), ply.faces.node.end());
  m.source = std::move(ply.faces.source);
  m.kase = std::move(ply.faces.kase);
  return m;
}

Model exact_file_model(const std::string& path) {
  ExactModel e = read_exact_model(path);
  Model m;
  m.tree = e.tree();
  m.input_points = e.input_points;
  m.points.reserve(e.points.size());
  for (const RVec3& p : e.points) m.points.push_back(to_double(p));
  m.exact_points = std::move(e.points);
  m.triangles = std::move(e.triangles);
  m.node = std::move(e.node);
  m.source = std::move(e.source);
  m.kase = std::move(e.kase);
  return m;
}

void check_leaves(const std::string& path, const Model& m) {
  for (NodeKey k : m.node)
    if (!m.tree.is_leaf(k)) throw InputError(path, "triangle node " + std::to_string(k) + " is not a leaf of its tree");
}

}  // namespace

LoadedModel load_model_or_mesh(const std::string& path, const std::string& input_mesh, const TreeArgs& tree,
                               const std::string& arith, bool need_input) {
  LoadedModel out;
  std::optional<Model> model;
  const std::string ext = lower_ext(path);
  if (ext == ".ttx") model = exact_file_model(path);
  else if (ext == ".ply") model = try_ply_model(path);
  if (!model) {
    // A mesh: its model, made here.
    if (!input_mesh.empty()) throw UsageError("--input is for model files; " + path + " is a mesh");
    out.input = read_mesh(path);
    RemeshOptions o;
    o.tree = tree_options(tree);
    o.arithmetic = arithmetic_from_name(arith);
    o.exact_coordinates = false;
    out.model = remesh(*out.input, o);
    return out;
  }
  check_leaves(path, *model);
  out.model = std::move(*model);
  if (input_mesh.empty()) {
    if (need_input) throw UsageError(path + " is a model: give the mesh it was made from with --input MESH");
    return out;
  }
  out.input = read_mesh(input_mesh);
  const Mesh& in = *out.input;
  const std::size_t max_source =
      out.model.source.empty() ? 0 : *std::max_element(out.model.source.begin(), out.model.source.end());
  if (out.model.points.size() < in.points.size() || (!out.model.source.empty() && max_source >= in.triangles.size()))
    throw InputError(path, "was not made from " + input_mesh + " (" + std::to_string(in.triangles.size()) +
                               " triangles, " + std::to_string(in.points.size()) + " points)");
  return out;
}

}  // namespace tetratree::cli
