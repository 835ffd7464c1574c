// The fast instantiation of the remeshing driver.
#include "path_fast.h"
#include "driver.h"
#include "paths.h"

namespace tetratree::detail {

Model remesh_fast(const Mesh& mesh, const Tree& tree, const RemeshOptions& options) {
  const Vec3 apex = tree.apex();
  Driver<FastPath> driver(mesh, options, [&]() { return FastPath(mesh, apex, options.epsilon); });
  return driver.run(tree);
}

}  // namespace tetratree::detail
