// What the commands that take "a model or a mesh" read: a model file (.ttx,
// or a PLY written by `tetratree remesh`, recognised by its tree comments and
// per-face node), or any other mesh, remeshed with the tree options given.
#pragma once
#include <optional>
#include <string>

#include "commands.h"
#include "tetratree/model/model.h"

namespace tetratree::cli {

struct LoadedModel {
  Model model;               // tree, points (double), triangles, node, source, kase
  std::optional<Mesh> input; // the input mesh, when known (a mesh given, or --input)
};

// `input_mesh` (may be empty) is the mesh a model file was made from; with
// `need_input` it is required for a model file. Throws InputError for bad
// files or a model that does not match `input_mesh`.
LoadedModel load_model_or_mesh(const std::string& path, const std::string& input_mesh, const TreeArgs& tree,
                               const std::string& arith, bool need_input);

}  // namespace tetratree::cli
