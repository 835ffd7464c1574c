#include "tetratree/remesh/remesh.h"

#include <chrono>
#include <optional>

#include "paths.h"
#include "tetratree/error.h"

namespace tetratree {

const char* arithmetic_name(Arithmetic a) {
  switch (a) {
    case Arithmetic::fast: return "fast";
    case Arithmetic::filtered: return "filtered";
    case Arithmetic::exact: return "exact";
  }
  return "?";
}

Arithmetic arithmetic_from_name(const std::string& name) {
  if (name == "fast") return Arithmetic::fast;
  if (name == "filtered") return Arithmetic::filtered;
  if (name == "exact") return Arithmetic::exact;
  throw UsageError("unknown arithmetic '" + name + "' (expected fast, filtered or exact)");
}

Tree build_tree(const Mesh& mesh, const TreeOptions& options, int threads) {
  validate(options);
  if (mesh.points.empty()) throw UsageError("the mesh has no vertices");
  if (options.adaptive) return detail::build_adaptive_tree(mesh, options, threads);
  return Tree::uniform(options.roots, compute_apex(mesh, options), options.depth);
}

Model remesh(const Mesh& mesh, const RemeshOptions& options) {
  if (mesh.points.empty() || mesh.triangles.empty()) throw UsageError("the mesh has no triangles");
  if (options.epsilon < 0) throw UsageError("epsilon must be >= 0");
  if (!options.given_tree && options.tree.adaptive && options.arithmetic == Arithmetic::filtered) {
    validate(options.tree);
    return detail::remesh_filtered_adaptive(mesh, options);
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<Tree> built;
  if (!options.given_tree) built = build_tree(mesh, options.tree, options.threads);
  const Tree& tree = options.given_tree ? *options.given_tree : *built;
  const double seconds_tree = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Model m;
  switch (options.arithmetic) {
    case Arithmetic::fast: m = detail::remesh_fast(mesh, tree, options); break;
    case Arithmetic::exact: m = detail::remesh_exact(mesh, tree, options); break;
    case Arithmetic::filtered: m = detail::remesh_filtered(mesh, tree, options); break;
  }
  m.stats.seconds_tree = seconds_tree;
  m.stats.seconds_total += seconds_tree;
  return m;
}

}  // namespace tetratree
