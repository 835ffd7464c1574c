#include "model_input.h"

#include <algorithm>

#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/io/model_io.h"
#include "tetratree/remesh/remesh.h"

namespace tetratree::cli {

LoadedModel load_model_or_mesh(const std::string& path, const std::string& input_mesh, const TreeArgs& tree,
                               const std::string& arith, bool need_input) {
  LoadedModel out;
  std::optional<Model> model;
  const std::string ext = lower_extension(path);
  if (ext == ".ttx" || ext == ".ttb") {
    model = read_model(path);
  } else if (ext == ".ply") {
    // A PLY is a model when it is one of ours (tree comments, support and
    // face properties); any other PLY is a mesh, and read_mesh reports its
    // problems if it is not one either.
    try {
      model = read_model(path);
    } catch (const InputError&) {
    }
  }
  if (!model) {
    if (!input_mesh.empty()) throw UsageError("--input is for model files; " + path + " is a mesh");
    out.input = read_mesh(path);
    RemeshOptions o;
    o.tree = tree_options(tree);
    o.given_tree = given_tree(tree);
    o.arithmetic = arithmetic_from_name(arith);
    o.exact_coordinates = false;
    out.model = remesh(*out.input, o);
    return out;
  }
  out.model = std::move(*model);
  if (out.model.points.size() != out.model.vertex_count())
    throw InputError(path, "the model has no coordinates to draw");
  if (input_mesh.empty()) {
    if (need_input) throw UsageError(path + " is a model: give the mesh it was made from with --input MESH");
    return out;
  }
  out.input = read_mesh(input_mesh);
  check_model_input(out.model, path, *out.input, input_mesh);
  return out;
}

}  // namespace tetratree::cli
