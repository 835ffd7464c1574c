// The exact instantiation of the remeshing driver.
#include "path_exact.h"
#include "driver.h"
#include "paths.h"

namespace tetratree::detail {

Model remesh_exact(const Mesh& mesh, const Tree& tree, const RemeshOptions& options) {
  const Vec3 apex = tree.apex();
  Driver<ExactPath> driver(mesh, options, [&]() { return ExactPath(mesh, apex); });
  return driver.run(tree);
}

}  // namespace tetratree::detail
