// The filtered instantiation of the remeshing driver.
#include "path_filtered.h"
#include "driver.h"
#include "paths.h"

namespace tetratree::detail {

Model remesh_filtered(const Mesh& mesh, const Tree& tree, const RemeshOptions& options) {
  const Vec3 apex = tree.apex();
  Driver<FilteredPath> driver(mesh, options, [&]() { return FilteredPath(mesh, apex); });
  return driver.run(tree);
}

Tree build_adaptive_tree(const Mesh& mesh, const TreeOptions& options, int threads) {
  const Vec3 apex = compute_apex(mesh, options);
  RemeshOptions ro;
  ro.tree = options;
  ro.threads = threads;
  Driver<FilteredPath> driver(mesh, ro, [&]() { return FilteredPath(mesh, apex); });
  return driver.build_adaptive(apex);
}

}  // namespace tetratree::detail
