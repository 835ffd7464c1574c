// The filtered instantiation of the remeshing driver.
#include "path_filtered.h"
#include "driver.h"
#include "paths.h"

namespace tetratree::detail {

Model remesh_filtered(const Mesh& mesh, const RemeshOptions& options) {
  const Vec3 apex = compute_apex(mesh, options.tree);
  Driver<FilteredPath> driver(mesh, options, [&]() { return FilteredPath(mesh, apex); });
  return driver.run();
}

}  // namespace tetratree::detail
